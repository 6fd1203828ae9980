// codec/sequence: an encoded series — metadata plus frames — with random access to f(t, x)
// (paper Eq. 2: the sum of the frames from the I-frame T_I(t) up to t). Knows nothing of files.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "funcvol/codec/frame.h"
#include "funcvol/core/domain.h"
#include "funcvol/core/encoding.h"
#include "funcvol/core/gaussian.h"
#include "funcvol/core/quantiser.h"
#include "funcvol/core/size_limits.h"
#include "funcvol/data/samples.h"

namespace funcvol {

// β by basis when the user gives none. The oriented basis's steps come from tighter bounds
// (docs/FORMAT.md "Version 8": quantising a random function moves it by at most 0.52·b, the axis
// basis's 0.72·b), so at one β it rounds finer than it may; at 0.8 its files are smaller (the
// tornado, turbulence and moving Gaussians: bench/README, "The oriented basis's β").
inline constexpr double kDefaultQuantBudget = 0.5;
inline constexpr double kDefaultOrientedQuantBudget = 0.8;

// What produced the file; stored in the container's metadata.
struct EncoderSettings {
  // e_th: the bound on every point relative to the step's value scale (paper §3.1); 0: none,
  // where abs_error alone bounds the error.
  double e_th = 0.05;
  // > 0: also |f̂ − f| ≤ abs_error in the data's units on every point (zfp's and SZ's bound).
  double abs_error = 0;
  Normalize normalize = Normalize::Range;
  Norm norm = Norm::H1;  // LM cost of I-frame fits (modes 2, 3)
  // LM cost of mode-1 residual fits. L2 by default: r(t) is dominated by the moved jumps of the
  // data, whose finite-difference gradients H1 would chase (tornado 32³ × 100: P-frames need 39
  // functions on average with L2, 68 with H1).
  Norm pframe_norm = Norm::L2;
  double alpha = 0.6;
  int gof = 16;
  Temporal temporal = Temporal::DE;  // DE: modes 1–3 (paper); IE: every step mode 3
  double cutoff = kDefaultCutoff;
  std::uint32_t max_functions = 0;
  int coarse_levels = 0;      // I-frames fitted coarse to fine over this many levels (0: off)
  Basis basis = Basis::Axis;  // Oriented: the encoder may rotate ellipsoids
  // β: the fraction of e_th that quantising one function may cost in e_max (core/quantiser.h);
  // > 0 writes format version 3 (quantised, range-coded functions), 0 the float32 layouts of
  // versions 1 (axis) and 2 (oriented). Measured in bench/rate_distortion.sh.
  double quant_budget = kDefaultQuantBudget;
  Modes modes = Modes::Rate;  // DE's mode decision (stored in META when rate)
  // The container layout: 0 the newest that holds these settings (4 when quantised, else 1 or
  // 2 by the basis); 3 writes version 3 (no update frames). Not in META: the file's header says
  // it, and the reader sets it from there.
  std::uint32_t format_version = 0;

  // The relative bound a step whose value scale is `scale` must meet: e_th, tightened to
  // abs_error / scale where an absolute bound is given (e_th = 0: that alone); at most 0.5.
  double e_th_for(double scale) const;
  // The bound in words, for messages: "e_th 0.05", "|error| ≤ 0.5", "e_th 0.05 and |error| ≤ 0.5".
  std::string bound_text() const;
};

struct SequenceInfo {
  Domain domain;
  Box3 world_bounds;
  EncoderSettings settings;
  std::string source;                 // description of the input
  std::string field;                  // name of the scalar field
  std::uint64_t input_bytes = 0;      // Σ_t N_t · 4 (float32 values of the input)
  std::uint64_t points_per_step = 0;  // N of the first step
  std::vector<Grid> grids;            // the input's grid, if it had one (0 or 1 entries)
  std::string program_version;
};

// A lattice over `world` with `longest` nodes along the side that is longest in the unit frame
// (the box weighted by domain.axis_scale) and proportionally fewer, at least 2, along the others:
// export's, slice's and the P-frame cache's grid when the input had none, and the viewer's
// histogram grid. Throws Error for an empty box.
Grid proportional_grid(const Box3& world, const Domain& domain, int longest);

// f at world points for one step: offset + scale · Σ φ_j(unit_from_world(x)) over `functions` in
// order (truncated, paper Eq. 1–2). The one decoding path: Sequence, the encoder's own error
// measurement and verify all call it. Threads; deterministic.
std::vector<double> decode_points(std::span<const Gaussian> functions, double offset, double scale,
                                  const Domain& domain, double cutoff, std::span<const Vec3> world);

class Sequence {
 public:
  SequenceInfo info;
  std::vector<Frame> frames;

  std::size_t size() const { return frames.size(); }
  // Index of the I-frame T_I(t) that step t builds on.
  std::size_t iframe_of(std::size_t t) const;
  // L(t): the functions step t is evaluated from, in evaluation order (codec/function_list.h;
  // the I-frame's first). Throws Error when a frame's changes do not apply.
  std::vector<Gaussian> functions_for(std::size_t t) const;
  // The basis and quantisation rules of info.settings (its format version's).
  QuantRules quant_rules() const;
  // f(t, x) in the data's units at a world point (paper Eq. 2). Throws Error on bad t.
  double evaluate(std::size_t t, Vec3 world) const;
  // Values of step t at many world points (threads; deterministic).
  std::vector<double> evaluate(std::size_t t, std::span<const Vec3> world) const;
  // Values on a grid (world coordinates), x fastest; cost ∝ Σ points inside each support.
  // Refuses (Error) a grid whose values would need more than `budget` before allocating.
  std::vector<double> evaluate_grid(std::size_t t, const Grid& grid,
                                    const MemoryBudget& budget = {}) const;
  std::uint64_t total_functions() const;
};

}  // namespace funcvol
