// fit/fitter: encodes one field as a sum of ellipsoidal Gaussians (paper §3.3). Greedy: insert a
// function at the point of largest |residual| (fit/initial_guess.h: λ from the residual there, σ
// from its local half-widths), then Levenberg–Marquardt on it alone over a fit window
// (fit/single_fit.h: 7 parameters with the H1 cost of Eq. 8, or 10 for the oriented basis), then
// a joint LM with the existing functions it overlaps most (fit/joint_refiner.h); repeat until
// e_max^curr (Eq. 6) < e_th on every point, then drop functions whose removal keeps it so
// (fit/pruner.h). With coarse_levels it first fits a subsampled copy of itself. The residual
// lives in a ResidualField (fit/residual_field.h), updated only where a changed function reaches.
// This class is the loop. Works in unit coordinates and normalised values; knows nothing of
// files, frames or time (codec/ does that).
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "funcvol/core/gaussian.h"
#include "funcvol/fit/fit_options.h"
#include "funcvol/fit/fit_report.h"
#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/residual_field.h"

namespace funcvol {

class Fitter {
 public:
  // unit_positions: points in unit coordinates; targets: normalised values to fit;
  // target_gradients: their gradients in unit coordinates (may be empty for L2).
  // grid_dims: when the points are a grid of these dimensions in input order (x fastest, as
  // Samples grids are), residual updates evaluate functions separably (term_eval.h); the layout
  // is checked point by point and ignored if it does not hold. {0, 0, 0}: scattered points.
  // Throws OptionError (options.validate()) or Error (inputs of different counts).
  Fitter(std::span<const Vec3> unit_positions, std::span<const double> targets,
         std::span<const Vec3f> target_gradients, const FitOptions& options,
         std::array<int, 3> grid_dims = {0, 0, 0});
  // The same, taking over the inputs: each is freed once copied into the fitter's order (peak
  // memory of a large step: the fitter's arrays, not those plus the caller's).
  Fitter(std::vector<Vec3>&& unit_positions, std::vector<double>&& targets,
         std::vector<Vec3f>&& target_gradients, const FitOptions& options,
         std::array<int, 3> grid_dims = {0, 0, 0});
  // Whether the separable grid evaluation is in use.
  bool on_grid() const { return field_.on_grid(); }

  // Subtract φ from the residual at the points inside its support (truncated sum, see gaussian.h).
  void add(const Gaussian& g) { field_.add(g); }
  // g on the quantisation grid of options.quant_budget (g itself when it is 0): what run() and
  // refine() hand out and apply, so that the residual is that of the decoded functions. A rotated
  // function is first put in its least-turned frame (core/gaussian.h): the same function, with
  // smaller rotation codes.
  Gaussian snap(const Gaussian& g) const {
    return quantiser_ ? quantiser_->snap(least_turned(g)) : g;
  }
  double residual_max() const { return field_.residual_max(); }
  // Every |residual| under e_th (the loop condition of run()).
  bool converged() const { return residual_max() < threshold_; }
  // The bound |residual| must stay under: a hair under e_th (see threshold_).
  double threshold() const { return threshold_; }
  // Root mean square of the residual over all points (one pass; for reports).
  double residual_rms() const { return field_.residual_rms(); }
  // Greedy insertion until residual_max() < e_th or the cap; appends the new functions to out.
  // profile (may be null): this run's work counters and seconds by phase are added to it.
  FitReport run(std::vector<Gaussian>& out, FitProfile* profile = nullptr);
  // LM-refine `start` against the current residual (does not add it); the result is snapped.
  Gaussian refine(const Gaussian& start);
  // Prediction–correction of one function `old` that is already added (an update frame's step):
  // where |residual| ≥ e_th within old's reach, refine old against the residual without it; take
  // the refined function, or else nothing, if that meets e_th on every point both reach (the
  // refined one when both do and it leaves the smaller max |residual|); else keep old. The
  // residual is left as that choice makes it.
  struct Replacement {
    enum class Kind : std::uint8_t { Keep, Replace, Remove };
    Kind kind = Kind::Keep;
    Gaussian g;  // the replacement (Replace)
  };
  Replacement try_replace(const Gaussian& old);
  // Replaces `old` (already added) by `candidate` in the residual where that keeps |residual|
  // under e_th on every point either reaches and raises Σ r² over those points by at most
  // `allowance` (the rest is untouched, so a fitter that has converged stays so); returns whether
  // it did. Otherwise the residual is exactly as before.
  bool try_swap(const Gaussian& old, const Gaussian& candidate, double allowance);
  // Adds `g` where that keeps |residual| under e_th on every point it reaches; returns whether it
  // did. Otherwise the residual is exactly as before.
  bool try_add(const Gaussian& g);
  std::size_t size() const { return field_.size(); }
  // The residual, its points and their order (read-only).
  const ResidualField& field() const { return field_; }

 private:
  // The coarse level of run(): fits a subsample of the current residual with one level fewer and
  // appends its functions to out (not yet added here); false when the subsample would be too small.
  bool fit_coarse(std::vector<Gaussian>& out, FitReport& report, FitProfile* profile);

  FitOptions options_;
  std::optional<Quantiser> quantiser_;
  ResidualField field_;
  // A hair under e_th so that round-off between this residual and a decoder's sum cannot push a
  // point that passed here over e_th there.
  double threshold_;
  // The points of the current LM window (single and joint fits), reused from function to function:
  // at 128³ a window holds up to ~10⁵ points before thinning, and a fresh vector per function made
  // the kernel's page-fault handling ~17 % of an I-frame's time (perf, tornado 128³).
  std::vector<WindowPoint> window_;
};

}  // namespace funcvol
