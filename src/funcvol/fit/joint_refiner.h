// fit/joint_refiner: after an insertion, Levenberg–Marquardt on the new function together with the
// existing functions that overlap it most (at most joint_neighbours, by ∫φ_new·φ_j; paper §3.3's
// LM extended to a small set, fit/joint_fit.h), over the union of their supports, against the
// residual plus their own contributions; the result is applied to the ResidualField only if the
// cost fell. Pruning uses the same refit with a function taken out (Pruner, prune_refit). Works on
// the functions of one run, fns[first, size); knows nothing of the loop that calls it.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "funcvol/core/gaussian.h"
#include "funcvol/fit/fit_options.h"
#include "funcvol/fit/fit_report.h"
#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/residual_field.h"
#include "funcvol/fit/support_grid.h"

namespace funcvol {

class JointRefiner {
 public:
  // threshold: the fitter's e_th margin (a hair under e_th). window: scratch for the LM window,
  // shared with the single-function fit. profile: where gather, LM and apply seconds go (may be
  // null). All are referenced, not copied: they must outlive the refiner.
  JointRefiner(ResidualField& field, const FitOptions& options, double threshold,
               std::vector<WindowPoint>& window, FitProfile* profile);

  // Up to joint_neighbours functions in [first, size) other than `exclude`, not frozen, whose
  // supports overlap g's most (size-limited by joint_size_ratio, and joint_min_cosine). The grid
  // only narrows the candidates: the choice is the same without it.
  std::vector<std::size_t> neighbours(const std::vector<Gaussian>& fns, std::size_t first,
                                      const Gaussian& g, std::size_t exclude,
                                      const std::vector<char>& frozen,
                                      const SupportGrid* grid = nullptr) const;
  // Joint LM of fns[set] against the residual plus their own contributions (plus `removed`'s, if
  // given). Without `removed`: applies the result if the cost fell. With it: takes `removed` out
  // and applies the refit, but only if every touched point stays under the threshold; else
  // restores the residual exactly. Returns whether something changed. points_seen (may be null)
  // grows by the window's points.
  bool refit_group(std::vector<Gaussian>& fns, std::vector<std::size_t> set,
                   const Gaussian* removed, std::uint64_t* points_seen);

 private:
  ResidualField& field_;
  const FitOptions& options_;
  double threshold_;
  std::vector<WindowPoint>& window_;
  FitProfile* profile_;
  std::optional<Quantiser> quantiser_;  // options.quantiser(): refits are snapped before applied
};

}  // namespace funcvol
