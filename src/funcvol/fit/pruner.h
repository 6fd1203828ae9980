// fit/pruner: after a fit has converged (every |r| < e_th), each of the run's functions, weakest
// first (|λ|·σxσyσz), is taken out of the residual where every point of its support stays under
// the threshold (a read-only check first, from its centre, stopping at the first point that would
// not); with prune_refit its neighbours are refit jointly without it (JointRefiner). Functions
// taken out are removed from the list. Greedy and order-dependent, like the insertion it follows.
#pragma once
#include <cstddef>
#include <vector>

#include "funcvol/core/gaussian.h"
#include "funcvol/fit/fit_options.h"
#include "funcvol/fit/fit_report.h"
#include "funcvol/fit/joint_refiner.h"
#include "funcvol/fit/residual_field.h"

namespace funcvol {

class Pruner {
 public:
  // threshold: the fitter's e_th margin. All arguments are referenced: they must outlive it.
  Pruner(ResidualField& field, const FitOptions& options, double threshold, JointRefiner& refiner);

  // Takes g out of the residual if every point of its support stays under the threshold; returns
  // whether it did (a function with an empty support is zero everywhere: true, nothing changes).
  bool try_remove(const Gaussian& g);
  // Prunes fns[first, size) (frozen: their one-point flags, kept in step); counts report.pruned
  // and, with prune_refit, report.joint_points.
  void prune(std::vector<Gaussian>& fns, std::size_t first, std::vector<char>& frozen,
             FitReport& report);

 private:
  ResidualField& field_;
  const FitOptions& options_;
  double threshold_;
  JointRefiner& refiner_;
};

}  // namespace funcvol
