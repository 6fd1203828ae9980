// fit/fit_options: what a Fitter is asked to do. FitOptions holds the settings a file stores
// (EncoderSettings in codec/ maps onto them one for one: e_th, norm, cutoff, max_functions,
// coarse_levels, basis) and a FitTuning with everything else — window, LM and joint-refinement
// knobs that change how a fit runs but are not recorded in a container. The defaults and the
// measurements behind them are documented at each field. validate() throws OptionError naming the
// field. Knows nothing of codec/'s settings.
#pragma once
#include <cstdint>
#include <optional>

#include "funcvol/core/encoding.h"
#include "funcvol/core/gaussian.h"
#include "funcvol/core/quantiser.h"

namespace funcvol {

// How a fit runs (not stored in a file).
struct FitTuning {
  double window_scale = 1.5;  // fit window = window_scale × the initial support
  int lm_iterations = 50;
  // LM stops when a step changes Σ residual² by less than this fraction of the window's cost
  // with no function, ½ Σ r² (TinySolver's rule, with a relative threshold) (TinySolver's
  // absolute 1e-6 made ~22 iterations per fit where ~12 do: turbulence 64³, 1,107 → 1,115
  // functions, single-function LM 4.9 → 2.2 s; tornado t = 0, 415 → 412).
  double lm_relative_tolerance = 1e-4;
  // LM sees at most this many points of a window (evenly thinned; 0 = all). Bounds the cost of
  // fitting a large function; every point of its support is still updated and checked.
  std::uint32_t max_fit_points = 8192;
  // The same for the joint refinement's window (the union of the set's supports); 0 = as above.
  std::uint32_t joint_fit_points = 0;
  // H1 derivatives are taken per this length (0 = the points' spacing h, so the cost does not
  // change with the grid's resolution; 1 = per unit-cube edge).
  double gradient_length = 0;
  // Joint refinement: after each insertion, LM on the new function together with this many
  // existing functions whose supports overlap it most (by ∫φ_new·φ_j), over the union of their
  // supports, against the residual plus their own contributions. 0 = new functions only (frozen).
  int joint_neighbours = 8;
  int joint_iterations = 5;
  // Neighbours whose support box is more than this many times the new one's (by volume) stay
  // fixed, so that one refinement never touches much more than the new function's neighbourhood.
  double joint_size_ratio = 4;
  // Neighbours whose overlap with the new function, as a cosine ∫φφ_j/√(∫φ²∫φ_j²), is below
  // this stay fixed: refitting them changes little and costs a pass over their whole support.
  double joint_min_cosine = 0;
  // After convergence, try to remove each function (weakest first); it stays out only where
  // e_max < e_th still holds on every point it touched.
  bool prune = true;
  bool prune_refit = false;  // refit the neighbours jointly when pruning (slow, rarely pays)
  // Throws OptionError naming the field when a value is absurd.
  void validate() const;
};

struct FitOptions {
  double e_th = 0.05;               // stop when every |residual| < e_th (normalised units)
  Norm norm = Norm::H1;             // LM cost: H1 (paper Eq. 8) or L2
  double cutoff = kDefaultCutoff;   // support of a function: |φ| ≥ cutoff
  std::uint32_t max_functions = 0;  // cap per fit; 0 = number of points. Hitting it is reported.
  // Coarse to fine: first fit the points of a grid subsampled by 2^coarse_levels per axis
  // (scattered points: every 8^coarse_levels-th in bucket order), recursively, then add those
  // functions here and go on inserting until every point is under e_th. 0 = off (the paper's
  // greedy on all points). Smooth fields come out faster and smaller (turbulence 128³: 1,235
  // functions in 17.5 s → 1,094 in 6.1 s with 2 levels); fields with jumps faster but larger
  // (tornado 128³: 5,929 → 6,223). Levels stop where a level would hold under 16 points per axis.
  int coarse_levels = 0;
  // Basis::Oriented: each new function is fitted with a rotation too (10 parameters,
  // fit/oriented_cost.h, starting axis-aligned); joint refinement keeps rotations.
  // Basis::Axis: the paper's axis-aligned ellipsoids (7 parameters, fit/lm7.h).
  Basis basis = Basis::Axis;
  // β > 0: every function is quantised (core/quantiser.h, budget b = β·e_th) before it touches
  // the residual, so e_max is measured on what a decoder of format version 3 reconstructs and
  // later functions correct what quantising cost (a video encoder's reconstruction loop).
  // 0: functions stay float32 (format versions 1 and 2).
  double quant_budget = 0;
  // The format version's rules for rotated functions' steps (core/quantiser.h).
  RotatedSteps rotated_steps = RotatedSteps::Principal;
  FitTuning tuning;
  // The quantiser of quant_budget, or none when it is 0.
  std::optional<Quantiser> quantiser() const {
    if (!(quant_budget > 0)) return std::nullopt;
    return Quantiser(quant_budget * e_th, {basis == Basis::Oriented, rotated_steps});
  }
  // Throws OptionError naming the field when a value is absurd (the settings, then the tuning).
  void validate() const;
};

}  // namespace funcvol
