// fit/pruner: the pruning pass after convergence (see the header).
#include "funcvol/fit/pruner.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "funcvol/fit/term_eval.h"

namespace funcvol {

Pruner::Pruner(ResidualField& field, const FitOptions& options, double threshold,
               JointRefiner& refiner)
    : field_(field), options_(options), threshold_(threshold), refiner_(refiner) {}

bool Pruner::try_remove(const Gaussian& g) {
  const PointIndex& index = field_.index();
  const std::span<const Vec3> x = field_.positions();
  const std::span<const double> r = field_.residual();
  const Box3 support = g.support(options_.cutoff);
  if (support.empty()) return true;  // zero everywhere: nothing to take out
  // Removing g is the term −(−1)·φ = +φ: the same TermEval as apply(g, −1.0), so the values
  // checked here are the values ResidualField::apply() then writes.
  const TermEval term(g, -1.0, support, field_.grid());
  auto fails = [&](std::size_t b) {
    for (std::size_t k = index.bucket_begin(b); k < index.bucket_end(b); ++k) {
      if (!support.contains(x[k])) continue;
      if (std::abs(r[k] + term.value(x[k], field_.cell(k))) >= threshold_) return true;
    }
    return false;
  };
  // Where φ is largest first: most functions cannot go, and show it at their centre.
  const Vec3 c = to_double(g.center);
  bool failed = false;
  index.for_each_bucket(Box3{c, c}, [&](std::size_t b) { failed = failed || fails(b); });
  if (failed) return false;
  index.for_each_bucket(support, [&](std::size_t b) { failed = failed || fails(b); });
  if (failed) return false;
  field_.apply(g, -1.0);
  return true;
}

void Pruner::prune(std::vector<Gaussian>& fns, std::size_t first, std::vector<char>& frozen,
                   FitReport& report) {
  // Weakest first: |λ|·σxσyσz is proportional to a function's integral.
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t j = first; j < fns.size(); ++j) {
    const Gaussian& g = fns[j];
    order.emplace_back(std::abs(double(g.weight)) * g.sigma.x * g.sigma.y * g.sigma.z, j);
  }
  std::sort(order.begin(), order.end());
  std::vector<char> gone(fns.size() - first, 0);
  for (const auto& [strength, j] : order) {
    (void)strength;
    const Gaussian g = fns[j];
    std::vector<std::size_t> set;
    if (options_.tuning.prune_refit) {  // O(M) per function: only on request
      std::vector<char> skip = frozen;
      for (std::size_t t = 0; t < skip.size(); ++t) skip[t] |= gone[t];
      set = refiner_.neighbours(fns, first, g, j, skip);
    }
    const bool removed = options_.tuning.prune_refit
                             ? refiner_.refit_group(fns, set, &g, &report.joint_points)
                             : try_remove(g);
    if (removed) {
      gone[j - first] = 1;
      ++report.pruned;
    }
  }
  std::size_t w = first;
  for (std::size_t j = first; j < fns.size(); ++j)
    if (!gone[j - first]) {
      fns[w] = fns[j];
      frozen[w - first] = frozen[j - first];
      ++w;
    }
  fns.resize(w);
  frozen.resize(w - first);
}

}  // namespace funcvol
