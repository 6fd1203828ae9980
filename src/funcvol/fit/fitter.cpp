#include "funcvol/fit/fitter.h"

#include <ceres/tiny_solver.h>

#include <chrono>
#include <cmath>
#include <sstream>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/joint_fit.h"

namespace funcvol {

void FitOptions::validate() const {
  if (!(e_th > 0 && e_th < 1)) throw Error("--error must be in (0, 1), got " + std::to_string(e_th));
  if (!(cutoff > 0 && cutoff < e_th))
    throw Error("cutoff must be in (0, e_th), got " + std::to_string(cutoff));
  if (!(window_scale >= 1 && window_scale <= 8))
    throw Error("window scale must be in [1, 8], got " + std::to_string(window_scale));
  if (!(gradient_length >= 0 && gradient_length <= 10))
    throw Error("gradient length must be in [0, 10], got " + std::to_string(gradient_length));
  if (lm_iterations < 1 || lm_iterations > 10000)
    throw Error("LM iterations must be in 1..10000, got " + std::to_string(lm_iterations));
  if (joint_neighbours < 0 || joint_neighbours > 32)
    throw Error("joint neighbours must be in 0..32, got " + std::to_string(joint_neighbours));
  if (!(joint_size_ratio >= 1))
    throw Error("joint size ratio must be ≥ 1, got " + std::to_string(joint_size_ratio));
  if (joint_iterations < 1 || joint_iterations > 10000)
    throw Error("joint iterations must be in 1..10000, got " + std::to_string(joint_iterations));
}

std::string FitReport::brief() const {
  std::ostringstream s;
  s << (status == FitStatus::Converged ? "converged" : "FUNCTION CAP HIT, e_th not met") << ": "
    << functions << " functions (" << spikes << " one-point), e_max " << residual_max << ", "
    << seconds << " s";
  return s.str();
}

Fitter::Fitter(std::span<const Vec3> unit_positions, std::span<const double> targets,
               std::span<const Vec3f> target_gradients, const FitOptions& options)
    : options_(options) {
  options_.validate();
  const std::size_t n = unit_positions.size();
  if (targets.size() != n) throw Error("fitter: positions and values differ in count");
  const bool h1 = options_.norm == Norm::H1;
  if (h1 && target_gradients.size() != n) throw Error("fitter: the H1 norm needs gradients");
  std::vector<Vec3f> as_float(n);
  for (std::size_t i = 0; i < n; ++i) as_float[i] = to_float(unit_positions[i]);
  index_ = PointIndex(as_float, 8.0);
  x_.resize(n);
  r_.resize(n);
  if (h1) gr_.resize(n);
  const auto& order = index_.order();
  parallel_blocks(n, [&](std::size_t b0, std::size_t b1, std::size_t) {
    for (std::size_t k = b0; k < b1; ++k) {
      x_[k] = unit_positions[order[k]];
      r_[k] = targets[order[k]];
      if (h1) gr_[k] = target_gradients[order[k]];
    }
  });
  tracker_ = MaxTracker(index_.bucket_count());
  for (std::size_t b = 0; b < index_.bucket_count(); ++b) refresh_bucket(b);
  // A hair under e_th so that round-off between this residual and a decoder's sum cannot push a
  // point that passed here over e_th there.
  threshold_ = options_.e_th * (1 - 1e-6);
}

void Fitter::refresh_bucket(std::size_t b) {
  MaxTracker::Entry e;
  for (std::size_t k = index_.bucket_begin(b); k < index_.bucket_end(b); ++k) {
    double v = std::abs(r_[k]);
    if (v > e.value) e = {v, std::uint32_t(k)};
  }
  tracker_.set(b, e);
}

double Fitter::residual_rms() const {
  double sum = parallel_reduce(
      r_.size(), 0.0,
      [&](std::size_t b0, std::size_t b1) {
        double s = 0;
        for (std::size_t k = b0; k < b1; ++k) s += r_[k] * r_[k];
        return s;
      },
      [](double a, double b) { return a + b; });
  return r_.empty() ? 0 : std::sqrt(sum / double(r_.size()));
}

void Fitter::add(const Gaussian& g) { apply(g, 1.0); }

void Fitter::apply(const Gaussian& g, double sign) {
  const Box3 support = g.support(options_.cutoff);
  if (support.empty()) return;
  std::vector<std::size_t> buckets;
  std::size_t points = 0;
  index_.for_each_bucket(support, [&](std::size_t b) {
    buckets.push_back(b);
    points += index_.bucket_end(b) - index_.bucket_begin(b);
  });
  const bool h1 = !gr_.empty();
  auto update = [&](std::size_t i0, std::size_t i1, std::size_t) {
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t b = buckets[i];
      for (std::size_t k = index_.bucket_begin(b); k < index_.bucket_end(b); ++k) {
        if (!support.contains(x_[k])) continue;
        r_[k] -= sign * g.value(x_[k]);
        if (h1) {
          const Vec3 d = sign * g.gradient(x_[k]);
          gr_[k] = {float(gr_[k].x - d.x), float(gr_[k].y - d.y), float(gr_[k].z - d.z)};
        }
      }
    }
  };
  // Small supports are not worth waking threads for.
  if (points > 20000) parallel_blocks(buckets.size(), update, 64);
  else update(0, buckets.size(), 0);
  for (std::size_t b : buckets) refresh_bucket(b);
}

double Fitter::half_width(std::size_t k, int axis, int dir) const {
  // Walk from point k along ±axis through a thin prism of neighbours until the residual (same
  // sign as at k) falls below half its value there; interpolate the crossing (paper §3.3: σ from
  // the residual's local extent).
  const Vec3 p = x_[k];
  const double r0 = std::abs(r_[k]), sign = r_[k] >= 0 ? 1.0 : -1.0, half = 0.5 * r0;
  const double h = index_.spacing(), tol = 0.5 * h, step = index_.bucket_size(axis);
  const Box3& bounds = index_.bounds();
  double prev_d = 0, prev_v = r0;
  std::vector<std::pair<double, double>> line;  // (distance, signed value)
  for (double t = 0; t <= 1.0 + step; t += step) {
    Box3 slab;
    for (int b = 0; b < 3; ++b) {
      slab.lo[b] = p[b] - tol;
      slab.hi[b] = p[b] + tol;
    }
    slab.lo[axis] = dir > 0 ? p[axis] + t : p[axis] - t - step;
    slab.hi[axis] = dir > 0 ? p[axis] + t + step : p[axis] - t;
    if (slab.lo[axis] > bounds.hi[axis] || slab.hi[axis] < bounds.lo[axis]) break;
    line.clear();
    index_.for_each_bucket(slab, [&](std::size_t b) {
      for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q) {
        const double d = dir * (x_[q][axis] - p[axis]);
        if (d <= t || d > t + step || !slab.contains(x_[q])) continue;
        line.emplace_back(d, sign * r_[q]);
      }
    });
    std::sort(line.begin(), line.end());
    for (const auto& [d, v] : line) {
      if (v < half) return std::max(0.25 * h, prev_d + (d - prev_d) * (prev_v - half) / (prev_v - v));
      prev_d = d;
      prev_v = v;
    }
  }
  return std::max(prev_d, 0.5 * h);  // reached the domain's edge still above half
}

Fitter::Guess Fitter::initial_guess(std::size_t k) const {
  Guess guess;
  const double r0 = r_[k];
  guess.g.weight = float(r0);
  guess.g.center = to_float(x_[k]);
  constexpr double kHalfWidthPerSigma = 1.1774100225154747;  // √(2 ln 2)
  for (int a = 0; a < 3; ++a) {
    const double hw = 0.5 * (half_width(k, a, +1) + half_width(k, a, -1));
    guess.g.sigma[a] = float(hw / kHalfWidthPerSigma);
  }
  const double reach = std::sqrt(2.0 * std::log(std::max(std::abs(r0) / options_.cutoff, 2.0)));
  for (int a = 0; a < 3; ++a) {
    const double w = options_.window_scale * reach * guess.g.sigma[a];
    guess.window.lo[a] = x_[k][a] - w;
    guess.window.hi[a] = x_[k][a] + w;
  }
  return guess;
}

namespace {

// Keeps every k-th point (in bucket order, so spread evenly over space) when a window holds more
// than `limit`: LM on a large, smooth function needs its shape, not all 10^6 of its points. The
// residual update that follows still visits every point of the support.
void thin(std::vector<WindowPoint>& points, std::size_t limit) {
  if (limit == 0 || points.size() <= limit) return;
  const std::size_t stride = (points.size() + limit - 1) / limit;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); i += stride) points[kept++] = points[i];
  points.resize(kept);
}

}  // namespace

Gaussian Fitter::optimise(const Guess& guess, double* cost_before, double* cost_after) {
  std::vector<WindowPoint> points;
  double r_window_max = 0;
  index_.for_each_bucket(guess.window, [&](std::size_t b) {
    for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q) {
      if (!guess.window.contains(x_[q])) continue;
      points.push_back({x_[q], r_[q], gr_.empty() ? Vec3{} : to_double(gr_[q])});
      r_window_max = std::max(r_window_max, std::abs(r_[q]));
    }
  });
  thin(points, options_.max_fit_points);
  const double h = index_.spacing();
  GaussianBounds bounds;
  bounds.lambda_max = std::max(2.0 * r_window_max, 1e-12);
  bounds.centre = to_double(guess.g.center);
  for (int a = 0; a < 3; ++a) {
    const double half = 0.5 * (guess.window.hi[a] - guess.window.lo[a]);
    bounds.centre_range[a] = std::max(half, h);
    bounds.sigma_lo[a] = 0.25 * h;
    bounds.sigma_hi[a] = std::max(half, 2 * bounds.sigma_lo[a]);
  }
  const double theta0[7] = {guess.g.weight,   guess.g.center.x, guess.g.center.y, guess.g.center.z,
                            std::clamp<double>(guess.g.sigma.x, bounds.sigma_lo.x, bounds.sigma_hi.x),
                            std::clamp<double>(guess.g.sigma.y, bounds.sigma_lo.y, bounds.sigma_hi.y),
                            std::clamp<double>(guess.g.sigma.z, bounds.sigma_lo.z, bounds.sigma_hi.z)};
  const double gradient_weight = options_.gradient_length > 0 ? options_.gradient_length : h;
  GaussianCost cost(points, bounds, options_.norm == Norm::H1, gradient_weight);
  *cost_before = cost.cost_without_function();
  using Solver = ceres::TinySolver<GaussianCost>;
  Solver solver;
  solver.options.max_num_iterations = options_.lm_iterations;
  Solver::Parameters p;
  bounds.free(theta0, p.data());
  solver.Solve(cost, &p);
  *cost_after = solver.summary.final_cost;
  double theta[7];
  bounds.natural(p.data(), theta);
  Gaussian g;
  g.weight = float(theta[0]);
  g.center = {float(theta[1]), float(theta[2]), float(theta[3])};
  g.sigma = {float(theta[4]), float(theta[5]), float(theta[6])};
  return g;
}

Gaussian Fitter::spike(std::size_t k) const {
  // A function that fixes point k alone: σ small enough that its neighbours (≈ h away) see
  // exp(−0.5/0.3²) ≈ 0.4 % of it.
  const float s = float(0.3 * index_.spacing());
  return {float(r_[k]), to_float(x_[k]), {s, s, s}};
}

Gaussian Fitter::refine(const Gaussian& start) {
  Guess guess;
  guess.g = start;
  const double reach = std::sqrt(2.0 * std::log(std::max(std::abs(start.weight) / options_.cutoff, 2.0)));
  for (int a = 0; a < 3; ++a) {
    const double w = options_.window_scale * reach * start.sigma[a];
    guess.window.lo[a] = start.center[a] - w;
    guess.window.hi[a] = start.center[a] + w;
  }
  double before = 0, after = 0;
  return optimise(guess, &before, &after);
}

namespace {

// ∫ φ_a φ_b over R³ up to the constant (2π)^{3/2}: how much two functions overlap.
double overlap(const Gaussian& a, const Gaussian& b) {
  double v = std::abs(double(a.weight) * double(b.weight));
  for (int k = 0; k < 3; ++k) {
    const double sa = a.sigma[k], sb = b.sigma[k], s2 = sa * sa + sb * sb;
    const double d = double(a.center[k]) - double(b.center[k]);
    v *= sa * sb / std::sqrt(s2) * std::exp(-0.5 * d * d / s2);
  }
  return v;
}

}  // namespace

std::vector<std::size_t> Fitter::neighbours(const std::vector<Gaussian>& fns, std::size_t first,
                                            const Gaussian& g, std::size_t exclude,
                                            const std::vector<char>& frozen) const {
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
  for (std::size_t j = first; j < fns.size(); ++j) {
    if (j == exclude || frozen[j - first]) continue;
    const Box3 sj = fns[j].support(cutoff);
    if (!sj.overlaps(s0) || volume(sj) > v_max) continue;
    cand.emplace_back(-overlap(g, fns[j]), j);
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
  std::vector<WindowPoint> points;
  double t_max = 0;
  if (!set.empty() && !all.empty()) {
    index_.for_each_bucket(all, [&](std::size_t b) {
      for (std::size_t q = index_.bucket_begin(b); q < index_.bucket_end(b); ++q) {
        const Vec3 x = x_[q];
        WindowPoint w{x, r_[q], h1 ? to_double(gr_[q]) : Vec3{}};
        bool inside = false;
        for (std::size_t s = 0; s < set.size(); ++s) {
          if (!supp[s].contains(x)) continue;
          inside = true;
          w.r += old[s].value(x);
          if (h1) w.grad_r = w.grad_r + old[s].gradient(x);
        }
        if (removed && removed_support.contains(x)) {
          inside = true;
          w.r += removed->value(x);
          if (h1) w.grad_r = w.grad_r + removed->gradient(x);
        }
        if (!inside) continue;
        points.push_back(w);
        t_max = std::max(t_max, std::abs(w.r));
      }
    });
  }
  thin(points, options_.max_fit_points);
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
    const JointFitResult res =
        joint_fit(points, fitted, bounds, h1, gradient_weight, options_.joint_iterations, cutoff);
    changed = res.cost_after < res.cost_before;
  }
  if (!removed) {
    if (!changed) return false;
    for (std::size_t s = 0; s < set.size(); ++s) {
      apply(old[s], -1.0);
      apply(fitted[s], 1.0);
      fns[set[s]] = fitted[s];
    }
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
  apply(*removed, -1.0);
  if (changed)
    for (std::size_t s = 0; s < set.size(); ++s) {
      apply(old[s], -1.0);
      apply(fitted[s], 1.0);
    }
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
    std::vector<char> skip = frozen;
    for (std::size_t t = 0; t < skip.size(); ++t) skip[t] |= gone[t];
    std::vector<std::size_t> set;
    if (options_.prune_refit) set = neighbours(fns, first, g, j, skip);
    if (refit_group(fns, set, &g, &report.joint_points)) {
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

FitReport Fitter::run(std::vector<Gaussian>& out) {
  const auto t0 = std::chrono::steady_clock::now();
  FitReport report;
  const std::uint64_t cap = options_.max_functions ? options_.max_functions : r_.size();
  const std::size_t first = out.size();
  std::vector<char> frozen;  // spikes are not refined jointly
  while (residual_max() >= threshold_) {
    if (report.functions >= cap) {
      report.status = FitStatus::FunctionCap;
      break;
    }
    const std::size_t k = tracker_.top().point;
    const double r0 = std::abs(r_[k]);
    double before = 0, after = 0;
    Gaussian g = optimise(initial_guess(k), &before, &after);
    bool use_spike = !(after < before) || !std::isfinite(after);
    if (!use_spike) {
      add(g);
      out.push_back(g);
      frozen.push_back(0);
      ++report.functions;
      const std::size_t i0 = out.size() - 1;
      std::vector<std::size_t> set = neighbours(out, first, g, i0, frozen);
      if (!set.empty()) {
        set.push_back(i0);
        report.joint_fits += refit_group(out, set, nullptr, &report.joint_points);
      }
      // LM may trade the peak for the gradients; if the peak barely moved, fix it directly so
      // every insertion makes progress.
      use_spike = std::abs(r_[k]) > 0.9 * r0 && std::abs(r_[k]) >= threshold_ &&
                  report.functions < cap;
    }
    if (use_spike) {
      Gaussian s = spike(k);
      add(s);
      out.push_back(s);
      frozen.push_back(1);
      ++report.functions;
      ++report.spikes;
    }
  }
  if (options_.prune && report.status == FitStatus::Converged) {
    prune(out, first, frozen, report);
    report.functions = std::uint32_t(out.size() - first);
    report.spikes = 0;
    for (char f : frozen) report.spikes += f;
  }
  report.residual_max = residual_max();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace funcvol
