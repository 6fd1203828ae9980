// fit/fitter: encodes one field as a sum of ellipsoidal Gaussians (paper §3.3). Greedy: insert a
// function at the point of largest |residual|, λ from the residual there and σ from its local
// half-widths, then Levenberg–Marquardt on the 7 parameters with the H1 cost (Eq. 8) over the
// points of a fit window; then a joint LM of the new function with the (≤ joint_neighbours)
// existing functions it overlaps most, over the union of their supports; repeat until
// e_max^curr (Eq. 6) < e_th on every point, then drop functions whose removal keeps it so. The
// residual is updated only where a changed function reaches (old and new support). Works in unit coordinates and normalised values;
// knows nothing of files, frames or time (codec/ does that).
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "funcvol/core/encoding.h"
#include "funcvol/core/gaussian.h"
#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/max_tracker.h"
#include "funcvol/fit/lm7.h"
#include "funcvol/fit/point_index.h"
#include "funcvol/fit/support_grid.h"
#include "funcvol/fit/term_eval.h"

namespace funcvol {

struct FitOptions {
  double e_th = 0.05;              // stop when every |residual| < e_th (normalised units)
  Norm norm = Norm::H1;            // LM cost: H1 (paper Eq. 8) or L2
  double cutoff = kDefaultCutoff;  // support of a function: |φ| ≥ cutoff
  std::uint32_t max_functions = 0; // cap per fit; 0 = number of points. Hitting it is reported.
  double window_scale = 1.5;       // fit window = window_scale × the initial support
  int lm_iterations = 50;
  // LM stops when a step changes Σ residual² by less than this fraction of the window's cost
  // with no function, ½ Σ r² (TinySolver's rule, with a relative threshold) (TinySolver's absolute 1e-6 made ~22 iterations per fit where ~12 do: turbulence
  // 64³, 1,107 → 1,115 functions, single-function LM 4.9 → 2.2 s; tornado t = 0, 415 → 412).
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
  // Coarse to fine: first fit the points of a grid subsampled by 2^coarse_levels per axis
  // (scattered points: every 8^coarse_levels-th in bucket order), recursively, then add those
  // functions here and go on inserting until every point is under e_th. 0 = off (the paper's
  // greedy on all points). Smooth fields come out faster and smaller (turbulence 128³: 1,235
  // functions in 17.5 s → 1,094 in 6.1 s with 2 levels); fields with jumps faster but larger
  // (tornado 128³: 5,929 → 6,223). Levels stop where a level would hold under 16 points per axis.
  int coarse_levels = 0;
  // After convergence, try to remove each function (weakest first); it stays out only where
  // e_max < e_th still holds on every point it touched.
  bool prune = true;
  bool prune_refit = false;  // refit the neighbours jointly when pruning (slow, rarely pays)
  // Oriented ellipsoids (Basis::Oriented): each new function is fitted with a rotation too (10
  // parameters, fit/oriented_cost.h, starting axis-aligned); joint refinement keeps rotations.
  bool oriented = false;
  // Throws Error naming the option when a value is absurd.
  void validate() const;
};

enum class FitStatus { Converged, FunctionCap };

struct FitReport {
  FitStatus status = FitStatus::Converged;
  std::uint32_t functions = 0;  // inserted by this run
  std::uint32_t spikes = 0;     // of which one-point functions (LM could not reduce the peak)
  std::uint32_t joint_fits = 0; // joint refinements that lowered the cost
  std::uint64_t joint_points = 0;  // points seen by all joint refinements together
  std::uint32_t pruned = 0;     // removed again by the pruning pass (not counted in functions)
  double residual_max = 0;      // max |r| after the run (normalised)
  double seconds = 0;
  // Work counters for benchmarks (not part of a frame message).
  std::uint64_t lm_fits = 0;       // single-function LM runs (one per insertion)
  std::uint64_t lm_iterations = 0; // their iterations together
  std::uint64_t lm_points = 0;     // their window points together (after thinning)
  // Seconds by phase: single-function guess + LM, adding it, gathering the joint windows, joint
  // LM, applying joint results, pruning (apply and gathers inside pruning count as pruning).
  double seconds_single = 0, seconds_add = 0, seconds_joint_gather = 0, seconds_joint_lm = 0,
         seconds_joint_apply = 0, seconds_prune = 0;
  std::string brief() const;
  // Adds another run's work counters and phase seconds (a coarse level's) to these.
  void add_work(const FitReport& other);
};

class Fitter {
 public:
  // unit_positions: points in unit coordinates; targets: normalised values to fit;
  // target_gradients: their gradients in unit coordinates (may be empty for L2).
  // grid_dims: when the points are a grid of these dimensions in input order (x fastest, as
  // Samples grids are), residual updates evaluate functions separably (term_eval.h); the layout
  // is checked point by point and ignored if it does not hold. {0, 0, 0}: scattered points.
  Fitter(std::span<const Vec3> unit_positions, std::span<const double> targets,
         std::span<const Vec3f> target_gradients, const FitOptions& options,
         std::array<int, 3> grid_dims = {0, 0, 0});
  // The same, taking over the inputs: each is freed once copied into the fitter's order (peak
  // memory of a large step: the fitter's arrays, not those plus the caller's).
  Fitter(std::vector<Vec3>&& unit_positions, std::vector<double>&& targets,
         std::vector<Vec3f>&& target_gradients, const FitOptions& options,
         std::array<int, 3> grid_dims = {0, 0, 0});
  // Whether the separable grid evaluation is in use.
  bool on_grid() const { return !grid_.empty(); }

  // Subtract φ from the residual at the points inside its support (truncated sum, see gaussian.h).
  void add(const Gaussian& g);
  double residual_max() const { return tracker_.top().value; }
  // Every |residual| under e_th (the loop condition of run()).
  bool converged() const { return residual_max() < threshold_; }
  // Root mean square of the residual over all points (one pass; for reports).
  double residual_rms() const;
  // Greedy insertion until residual_max() < e_th or the cap; appends the new functions to out.
  FitReport run(std::vector<Gaussian>& out);
  // LM-refine `start` against the current residual (does not add it).
  Gaussian refine(const Gaussian& start);
  std::size_t size() const { return r_.size(); }

 private:
  void build(std::span<const Vec3> unit_positions, std::span<const double> targets,
             std::span<const Vec3f> target_gradients, std::array<int, 3> grid_dims,
             std::vector<Vec3>* own_positions, std::vector<double>* own_targets,
             std::vector<Vec3f>* own_gradients);
  struct Guess {
    Gaussian g;
    Box3 window;
  };
  Guess initial_guess(std::size_t k) const;
  Gaussian optimise(const Guess& guess, double* cost_before, double* cost_after);
  Gaussian optimise_oriented(std::span<const WindowPoint> points, const GaussianBounds& bounds,
                             const double* theta0, Quatf rotation0, double gradient_weight,
                             const Lm7Options& lm, double* cost_after);
  Gaussian spike(std::size_t k) const;
  double half_width(std::size_t k, int axis, int dir) const;
  void refresh_bucket(std::size_t bucket);
  // r −= sign·φ (and ∇r) over φ's support.
  void apply(const Gaussian& g, double sign);
  struct Term {
    Gaussian g;
    double sign;
  };
  // All terms in one pass over the union of their supports (same result as one by one).
  void apply(std::span<const Term> terms);
  // Up to joint_neighbours functions in [first, size) other than `exclude`, not frozen, whose
  // supports overlap g's most (size-limited by joint_size_ratio).
  std::vector<std::size_t> neighbours(const std::vector<Gaussian>& fns, std::size_t first,
                                      const Gaussian& g, std::size_t exclude,
                                      const std::vector<char>& frozen,
                                      const SupportGrid* grid = nullptr) const;
  // Joint LM of fns[set] against the residual plus their own contributions (plus `removed`'s, if
  // given). Without `removed`: applies the result if the cost fell. With it: takes `removed` out
  // and applies the refit, but only if every touched point stays under the threshold; else
  // restores the residual exactly. Returns whether something changed.
  bool refit_group(std::vector<Gaussian>& fns, std::vector<std::size_t> set,
                   const Gaussian* removed, std::uint64_t* points_seen);
  // Takes g out of the residual if every point of its support stays under the threshold (a
  // read-only check first, stopping at the first point that would not); returns whether it did.
  bool try_remove(const Gaussian& g);
  // The coarse level of run(): fits a subsample of the current residual with one level fewer and
  // appends its functions to out (not yet added here); false when the subsample would be too small.
  bool fit_coarse(std::vector<Gaussian>& out, FitReport& report);
  void prune(std::vector<Gaussian>& fns, std::size_t first, std::vector<char>& frozen,
             FitReport& report);

  FitOptions options_;
  PointIndex index_;
  std::vector<Vec3> x_;      // unit positions, bucket order
  std::vector<double> r_;    // residual r = target − Σφ, bucket order
  std::vector<Vec3f> gr_;    // ∇r (H1 only)
  MaxTracker tracker_;
  GridAxes grid_;               // empty unless the points are a checked grid
  std::vector<GridCell> cell_;  // grid indices, bucket order (on_grid() only)
  double threshold_ = 0.05;
  // The points of the current LM window (optimise, refit_group), reused from function to function:
  // at 128³ a window holds up to ~10⁵ points before thinning, and a fresh vector per function made
  // the kernel's page-fault handling ~17 % of an I-frame's time (perf, tornado 128³).
  std::vector<WindowPoint> window_;
  FitReport lm_counts_;  // lm_* counters of the current run
};

}  // namespace funcvol
