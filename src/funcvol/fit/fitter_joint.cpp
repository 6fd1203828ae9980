// Joint refinement and pruning of the Fitter (split from fitter.cpp to keep files readable): a
// new function is refit together with its most-overlapping neighbours; at the end, functions
// whose removal keeps every point under e_th are dropped.
#include "funcvol/fit/fitter.h"

#include <cmath>
#include <algorithm>
#include <optional>

#include "funcvol/core/parallel.h"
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

std::vector<std::size_t> Fitter::neighbours(const std::vector<Gaussian>& fns, std::size_t first,
                                            const Gaussian& g, std::size_t exclude,
                                            const std::vector<char>& frozen,
                                            const SupportGrid* grid) const {
  std::vector<std::size_t> set;
  const int k_max = options_.joint_neighbours;
  if (k_max <= 0) return set;
  const double cutoff = options_.cutoff;
  const Box3 s0 = g.support(cutoff);
  auto volume = [](const Box3& b) {
    const Vec3 e = b.extent();
    return e.x * e.y * e.z;
  };
  const double v_max = options_.joint_size_ratio * volume(s0);
  std::vector<std::pair<double, std::size_t>> cand;
  auto consider = [&](std::size_t j) {
    if (j < first || j >= fns.size() || j == exclude || frozen[j - first]) return;
    const Box3 sj = fns[j].support(cutoff);
    if (!sj.overlaps(s0) || volume(sj) > v_max) return;
    if (overlap_cosine(g, fns[j]) < options_.joint_min_cosine) return;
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

bool Fitter::refit_group(std::vector<Gaussian>& fns, std::vector<std::size_t> set,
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
  const bool h1 = !gr_.empty();
  std::vector<WindowPoint>& points = window_;
  points.clear();
  double t_max = 0;
  // The fit sees every stride-th point of the union of the supports (in bucket order, as thin()
  // would keep them), so count first and evaluate only the points it keeps: at 128³ a union
  // holds ~10⁵ points for a fit of ≤ max_fit_points. Without a set (pruning alone) nothing is
  // fitted and nothing is gathered.
  std::optional<PhaseTimer> gather_timer(std::in_place, lm_counts_.seconds_joint_gather);
  if (!set.empty() && !all.empty()) {
    // The supports to gather from: the set's, then the removed function's.
    std::vector<Box3> boxes(supp.begin(), supp.end());
    std::vector<const Gaussian*> fn;
    for (const Gaussian& g : old) fn.push_back(&g);
    if (removed && !removed_support.empty()) {
      boxes.push_back(removed_support);
      fn.push_back(removed);
    }
    std::vector<Rot3> axes;  // rotation matrices once, not per point
    for (const Gaussian* g : fn) axes.push_back(g->axes());
    std::vector<std::size_t> buckets;
    index_.for_each_bucket(all, [&](std::size_t b) { buckets.push_back(b); });
    auto reaching = [&](std::size_t b, std::vector<PointIndex::Reach>& out) {
      index_.reaching(b, boxes, out);
    };
    auto inside = [&](const Vec3& x, const std::vector<PointIndex::Reach>& reach) {
      for (const auto& [s, test] : reach)
        if (!test || boxes[s].contains(x)) return true;
      return false;
    };
    // Pass 1: the points inside some support, counted per bucket. Exactly: a stride from an upper
    // bound (all points of the cells reached) thinned windows that would fit whole (tornado
    // t = 0: 412 → 438 functions).
    std::vector<std::size_t> offset(buckets.size() + 1, 0);
    parallel_blocks(buckets.size(), [&](std::size_t i0, std::size_t i1, std::size_t) {
      std::vector<PointIndex::Reach> reach;
      for (std::size_t i = i0; i < i1; ++i) {
        const std::size_t b = buckets[i];
        reaching(b, reach);
        std::size_t c = 0;
        if (!reach.empty())
          for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q)
            c += inside(x_[q], reach);
        offset[i + 1] = c;
      }
    }, 1024);
    for (std::size_t i = 0; i < buckets.size(); ++i) offset[i + 1] += offset[i];
    const std::size_t count = offset.back();
    const std::size_t limit =
        options_.joint_fit_points ? options_.joint_fit_points : options_.max_fit_points;
    const std::size_t stride = limit == 0 || count <= limit ? 1 : (count + limit - 1) / limit;
    // Pass 2: every stride-th of them (the inside point numbered n goes to n / stride).
    points.resize((count + stride - 1) / stride);
    std::vector<double> block_max((buckets.size() + 1023) / 1024, 0.0);
    parallel_blocks(buckets.size(), [&](std::size_t i0, std::size_t i1, std::size_t bi) {
      std::vector<PointIndex::Reach> reach;
      double m = 0;
      for (std::size_t i = i0; i < i1; ++i) {
        if (offset[i + 1] == offset[i]) continue;
        const std::size_t b = buckets[i];
        reaching(b, reach);
        std::size_t n = offset[i];
        for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q) {
          const Vec3 x = x_[q];
          if (!inside(x, reach)) continue;
          if (n++ % stride != 0) continue;
          WindowPoint w{x, r_[q], h1 ? to_double(gr_[q]) : Vec3{}};
          for (const auto& [s, test] : reach) {
            if (test && !boxes[s].contains(x)) continue;
            const double v = fn[s]->value(x, axes[s]);
            w.r += v;
            if (h1) w.grad_r = w.grad_r + fn[s]->gradient_from_value(x, v, axes[s]);
          }
          points[(n - 1) / stride] = w;
          m = std::max(m, std::abs(w.r));
        }
      }
      block_max[bi] = m;
    }, 1024);
    for (double m : block_max) t_max = std::max(t_max, m);
  }
  gather_timer.reset();
  if (points_seen) *points_seen += points.size();
  std::vector<Gaussian> fitted = old;
  bool changed = false;
  if (!points.empty()) {
    const double h = index_.spacing();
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
    const double gradient_weight = options_.gradient_length > 0 ? options_.gradient_length : h;
    PhaseTimer timer(lm_counts_.seconds_joint_lm);
    const JointFitResult res =
        joint_fit(points, fitted, bounds, h1, gradient_weight, options_.joint_iterations, cutoff);
    changed = res.cost_after < res.cost_before;
  }
  if (!removed) {
    if (!changed) return false;
    std::vector<Term> terms;
    for (std::size_t s = 0; s < set.size(); ++s) {
      terms.push_back({old[s], -1.0});
      terms.push_back({fitted[s], 1.0});
      fns[set[s]] = fitted[s];
    }
    PhaseTimer timer(lm_counts_.seconds_joint_apply);
    apply(terms);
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
  std::vector<std::size_t> saved_buckets;
  std::vector<double> saved_r;
  std::vector<Vec3f> saved_g;
  index_.for_each_bucket(touched, [&](std::size_t b) {
    saved_buckets.push_back(b);
    for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q) {
      saved_r.push_back(r_[q]);
      if (h1) saved_g.push_back(gr_[q]);
    }
  });
  std::vector<Term> terms{{*removed, -1.0}};
  if (changed)
    for (std::size_t s = 0; s < set.size(); ++s) {
      terms.push_back({old[s], -1.0});
      terms.push_back({fitted[s], 1.0});
    }
  apply(terms);
  double worst = 0;
  for (std::size_t b : saved_buckets)
    for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q)
      worst = std::max(worst, std::abs(r_[q]));
  if (worst < threshold_) {
    if (changed)
      for (std::size_t s = 0; s < set.size(); ++s) fns[set[s]] = fitted[s];
    return true;
  }
  std::size_t i = 0;
  for (std::size_t b : saved_buckets) {
    for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q, ++i) {
      r_[q] = saved_r[i];
      if (h1) gr_[q] = saved_g[i];
    }
    refresh_bucket(b);
  }
  return false;
}

bool Fitter::try_remove(const Gaussian& g) {
  const Box3 support = g.support(options_.cutoff);
  if (support.empty()) return true;  // zero everywhere: nothing to take out
  // Removing g is the term −(−1)·φ = +φ: the same TermEval as apply(g, −1.0), so the values
  // checked here are the values apply() then writes.
  const TermEval term(g, -1.0, support, on_grid() ? &grid_ : nullptr);
  auto fails = [&](std::size_t b) {
    for (std::size_t k = index_.bucket_begin(b); k < index_.bucket_end(b); ++k) {
      if (!support.contains(x_[k])) continue;
      if (std::abs(r_[k] + term.value(x_[k], on_grid() ? &cell_[k] : nullptr)) >= threshold_)
        return true;
    }
    return false;
  };
  // Where φ is largest first: most functions cannot go, and show it at their centre.
  const Vec3 c = to_double(g.center);
  bool failed = false;
  index_.for_each_bucket(Box3{c, c}, [&](std::size_t b) { failed = failed || fails(b); });
  if (failed) return false;
  index_.for_each_bucket(support, [&](std::size_t b) { failed = failed || fails(b); });
  if (failed) return false;
  apply(g, -1.0);
  return true;
}

void Fitter::prune(std::vector<Gaussian>& fns, std::size_t first, std::vector<char>& frozen,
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
    if (options_.prune_refit) {  // O(M) per function: only on request
      std::vector<char> skip = frozen;
      for (std::size_t t = 0; t < skip.size(); ++t) skip[t] |= gone[t];
      set = neighbours(fns, first, g, j, skip);
    }
    const bool removed = options_.prune_refit ? refit_group(fns, set, &g, &report.joint_points)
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
