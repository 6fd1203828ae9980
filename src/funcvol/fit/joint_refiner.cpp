// fit/joint_refiner: joint refinement of a new function with its neighbours (see the header).
#include "funcvol/fit/joint_refiner.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/joint_fit.h"
#include "funcvol/fit/phase_timer.h"

namespace funcvol {

namespace {

// ∫ φ_a φ_b over R³ up to the constant (2π)^{3/2}: how much two functions overlap. For rotated
// functions (the oriented basis) this is the formula of their σ as if axis-aligned: it only ranks
// candidates for a joint refinement, which is correct whatever it picks.
double overlap(const Gaussian& a, const Gaussian& b) {
  double v = std::abs(double(a.weight) * double(b.weight));
  for (int k = 0; k < 3; ++k) {
    const double sa = a.sigma[k], sb = b.sigma[k], s2 = sa * sa + sb * sb;
    const double d = double(a.center[k]) - double(b.center[k]);
    v *= sa * sb / std::sqrt(s2) * std::exp(-0.5 * d * d / s2);
  }
  return v;
}

// ∫φ_a φ_b / √(∫φ_a² ∫φ_b²) ∈ [0, 1]: the overlap as a cosine, free of λ and of size.
double overlap_cosine(const Gaussian& a, const Gaussian& b) {
  double v = 1;
  for (int k = 0; k < 3; ++k) {
    const double sa = a.sigma[k], sb = b.sigma[k], s2 = sa * sa + sb * sb;
    const double d = double(a.center[k]) - double(b.center[k]);
    v *= std::sqrt(2 * sa * sb / s2) * std::exp(-0.5 * d * d / s2);
  }
  return v;
}

}  // namespace

JointRefiner::JointRefiner(ResidualField& field, const FitOptions& options, double threshold,
                           std::vector<WindowPoint>& window, FitProfile* profile)
    : field_(field),
      options_(options),
      threshold_(threshold),
      window_(window),
      profile_(profile),
      quantiser_(options.quantiser()) {}

std::vector<std::size_t> JointRefiner::neighbours(const std::vector<Gaussian>& fns,
                                                  std::size_t first, const Gaussian& g,
                                                  std::size_t exclude,
                                                  const std::vector<char>& frozen,
                                                  const SupportGrid* grid) const {
  std::vector<std::size_t> set;
  const int k_max = options_.tuning.joint_neighbours;
  if (k_max <= 0) return set;
  const double cutoff = options_.cutoff;
  const Box3 s0 = g.support(cutoff);
  auto volume = [](const Box3& b) {
    const Vec3 e = b.extent();
    return e.x * e.y * e.z;
  };
  const double v_max = options_.tuning.joint_size_ratio * volume(s0);
  std::vector<std::pair<double, std::size_t>> cand;
  auto consider = [&](std::size_t j) {
    if (j < first || j >= fns.size() || j == exclude || frozen[j - first]) return;
    const Box3 sj = fns[j].support(cutoff);
    if (!sj.overlaps(s0) || volume(sj) > v_max) return;
    if (overlap_cosine(g, fns[j]) < options_.tuning.joint_min_cosine) return;
    cand.emplace_back(-overlap(g, fns[j]), j);
  };
  // The grid only narrows the candidates; the tests and the order (by overlap, then index) are
  // the same either way, so the choice is too.
  if (grid) {
    for (std::uint32_t j : grid->query(s0)) consider(j);
  } else {
    for (std::size_t j = first; j < fns.size(); ++j) consider(j);
  }
  const std::size_t k = std::min<std::size_t>(std::size_t(k_max), cand.size());
  std::partial_sort(cand.begin(), cand.begin() + k, cand.end());
  for (std::size_t c = 0; c < k; ++c) set.push_back(cand[c].second);
  return set;
}

bool JointRefiner::refit_group(std::vector<Gaussian>& fns, std::vector<std::size_t> set,
                               const Gaussian* removed, std::uint64_t* points_seen) {
  std::sort(set.begin(), set.end());
  const double cutoff = options_.cutoff;
  std::vector<Gaussian> old(set.size());
  std::vector<Box3> supp(set.size());
  Box3 all;
  for (std::size_t s = 0; s < set.size(); ++s) {
    old[s] = fns[set[s]];
    supp[s] = old[s].support(cutoff);
    all.expand(supp[s].lo);
    all.expand(supp[s].hi);
  }
  const Box3 removed_support = removed ? removed->support(cutoff) : Box3{};
  if (removed && !removed_support.empty()) {
    all.expand(removed_support.lo);
    all.expand(removed_support.hi);
  }
  const bool h1 = field_.h1();
  std::vector<WindowPoint>& points = window_;
  points.clear();
  double t_max = 0;
  // The fit sees every stride-th point of the union of the supports (in bucket order, as thin()
  // would keep them), so count first and evaluate only the points it keeps: at 128³ a union
  // holds ~10⁵ points for a fit of ≤ max_fit_points. Without a set (pruning alone) nothing is
  // fitted and nothing is gathered.
  std::optional<PhaseTimer> gather_timer(std::in_place,
                                         phase_slot(profile_, &FitProfile::seconds_joint_gather));
  if (!set.empty() && !all.empty()) {
    // The supports to gather from: the set's, then the removed function's.
    std::vector<Box3> boxes(supp.begin(), supp.end());
    std::vector<const Gaussian*> fn;
    for (const Gaussian& g : old) fn.push_back(&g);
    if (removed && !removed_support.empty()) {
      boxes.push_back(removed_support);
      fn.push_back(removed);
    }
    const std::size_t limit = options_.tuning.joint_fit_points ? options_.tuning.joint_fit_points
                                                               : options_.tuning.max_fit_points;
    t_max = field_.gather_union(all, boxes, fn, limit, points);
  }
  gather_timer.reset();
  if (points_seen) *points_seen += points.size();
  std::vector<Gaussian> fitted = old;
  bool changed = false;
  if (!points.empty()) {
    const double h = field_.index().spacing();
    std::vector<GaussianBounds> bounds(set.size());
    for (std::size_t s = 0; s < set.size(); ++s) {
      GaussianBounds& b = bounds[s];
      const Gaussian& g = old[s];
      b.lambda_max = std::max({2.0 * std::abs(double(g.weight)), 2.0 * t_max, 1e-12});
      b.centre = to_double(g.center);
      for (int a = 0; a < 3; ++a) {
        b.centre_range[a] = std::max(2.0 * g.sigma[a], 2 * h);
        b.sigma_lo[a] = std::min(0.25 * h, 0.5 * double(g.sigma[a]));
        b.sigma_hi[a] = std::max(3.0 * g.sigma[a], 2 * h);
      }
    }
    const double glen = options_.tuning.gradient_length;
    const double gradient_weight = glen > 0 ? glen : h;
    PhaseTimer timer(phase_slot(profile_, &FitProfile::seconds_joint_lm));
    const JointFitResult res = joint_fit(points, fitted, bounds, h1, gradient_weight,
                                         options_.tuning.joint_iterations, cutoff);
    changed = res.cost_after < res.cost_before;
    if (quantiser_)
      for (Gaussian& g : fitted) g = quantiser_->snap(least_turned(g));
  }
  if (!removed) {
    if (!changed) return false;
    std::vector<ResidualField::Term> terms;
    for (std::size_t s = 0; s < set.size(); ++s) {
      terms.push_back({old[s], -1.0});
      terms.push_back({fitted[s], 1.0});
      fns[set[s]] = fitted[s];
    }
    PhaseTimer timer(phase_slot(profile_, &FitProfile::seconds_joint_apply));
    field_.apply(terms);
    return true;
  }
  // Removal: accept only if every point it touches stays under the threshold. Save the points
  // that may change so that a refusal restores them exactly.
  Box3 touched = all;
  for (std::size_t s = 0; s < set.size(); ++s) {
    const Box3 b = fitted[s].support(cutoff);
    if (b.empty()) continue;
    touched.expand(b.lo);
    touched.expand(b.hi);
  }
  if (touched.empty()) return false;
  ResidualField::Saved saved = field_.save(touched);
  std::vector<ResidualField::Term> terms{{*removed, -1.0}};
  if (changed)
    for (std::size_t s = 0; s < set.size(); ++s) {
      terms.push_back({old[s], -1.0});
      terms.push_back({fitted[s], 1.0});
    }
  field_.apply(terms);
  if (field_.max_abs(saved) < threshold_) {
    if (changed)
      for (std::size_t s = 0; s < set.size(); ++s) fns[set[s]] = fitted[s];
    return true;
  }
  field_.restore(saved);
  return false;
}

}  // namespace funcvol
