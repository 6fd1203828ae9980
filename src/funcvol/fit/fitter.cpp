#include "funcvol/fit/fitter.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/lm7.h"
#include "funcvol/fit/oriented_cost.h"
#include "funcvol/fit/phase_timer.h"

namespace funcvol {

void FitOptions::validate() const {
  if (!(e_th > 0 && e_th < 1)) throw OptionError("e_th", "must be in (0, 1), got " + std::to_string(e_th));
  if (!(cutoff > 0 && cutoff < e_th))
    throw OptionError("cutoff", "must be in (0, e_th), got " + std::to_string(cutoff));
  if (!(window_scale >= 1 && window_scale <= 8))
    throw OptionError("window_scale", "must be in [1, 8], got " + std::to_string(window_scale));
  if (!(gradient_length >= 0 && gradient_length <= 10))
    throw OptionError("gradient_length", "must be in [0, 10], got " + std::to_string(gradient_length));
  if (!(lm_relative_tolerance >= 0 && lm_relative_tolerance < 1))
    throw OptionError("lm_relative_tolerance", "must be in [0, 1), got " +
                std::to_string(lm_relative_tolerance));
  if (lm_iterations < 1 || lm_iterations > 10000)
    throw OptionError("lm_iterations", "must be in 1..10000, got " + std::to_string(lm_iterations));
  if (joint_neighbours < 0 || joint_neighbours > 32)
    throw OptionError("joint_neighbours", "must be in 0..32, got " + std::to_string(joint_neighbours));
  if (!(joint_min_cosine >= 0 && joint_min_cosine < 1))
    throw OptionError("joint_min_cosine", "must be in [0, 1), got " + std::to_string(joint_min_cosine));
  if (!(joint_size_ratio >= 1))
    throw OptionError("joint_size_ratio", "must be ≥ 1, got " + std::to_string(joint_size_ratio));
  if (coarse_levels < 0 || coarse_levels > 6)
    throw OptionError("coarse_levels", "must be in 0..6, got " + std::to_string(coarse_levels));
  if (joint_iterations < 1 || joint_iterations > 10000)
    throw OptionError("joint_iterations", "must be in 1..10000, got " + std::to_string(joint_iterations));
}

void FitReport::add_work(const FitReport& o) {
  lm_fits += o.lm_fits;
  lm_iterations += o.lm_iterations;
  lm_points += o.lm_points;
  seconds_single += o.seconds_single;
  seconds_add += o.seconds_add;
  seconds_joint_gather += o.seconds_joint_gather;
  seconds_joint_lm += o.seconds_joint_lm;
  seconds_joint_apply += o.seconds_joint_apply;
  seconds_prune += o.seconds_prune;
}

std::string FitReport::brief() const {
  std::ostringstream s;
  s << (status == FitStatus::Converged ? "converged" : "FUNCTION CAP HIT, e_th not met") << ": "
    << functions << " functions (" << spikes << " one-point), e_max " << residual_max << ", "
    << seconds << " s";
  return s.str();
}

namespace {

// The axes of a grid of `dims` if the positions are exactly that grid (x fastest, ascending
// coordinates per axis, each point's coordinates those of its indices); empty otherwise.
GridAxes grid_axes(std::span<const Vec3> x, std::array<int, 3> dims) {
  GridAxes g;
  const std::size_t nx = std::size_t(std::max(dims[0], 0)), ny = std::size_t(std::max(dims[1], 0)),
                    nz = std::size_t(std::max(dims[2], 0));
  if (nx * ny * nz == 0 || nx * ny * nz != x.size() || std::max({nx, ny, nz}) > 65535) return g;
  for (std::size_t i = 0; i < nx; ++i) g.axis[0].push_back(x[i].x);
  for (std::size_t j = 0; j < ny; ++j) g.axis[1].push_back(x[nx * j].y);
  for (std::size_t k = 0; k < nz; ++k) g.axis[2].push_back(x[nx * ny * k].z);
  for (const auto& ax : g.axis)
    for (std::size_t i = 1; i < ax.size(); ++i)
      if (!(ax[i] > ax[i - 1])) return {};
  // int, not bool: parallel_reduce keeps one result per block, and a vector<bool>'s packed bits
  // written by two threads at once would race.
  const int exact = parallel_reduce(
      x.size(), 1,
      [&](std::size_t b0, std::size_t b1) {
        for (std::size_t n = b0; n < b1; ++n) {
          const std::size_t i = n % nx, j = (n / nx) % ny, k = n / (nx * ny);
          if (x[n].x != g.axis[0][i] || x[n].y != g.axis[1][j] || x[n].z != g.axis[2][k])
            return 0;
        }
        return 1;
      },
      [](int a, int b) { return a & b; });
  return exact ? g : GridAxes{};
}

}  // namespace

Fitter::Fitter(std::span<const Vec3> unit_positions, std::span<const double> targets,
               std::span<const Vec3f> target_gradients, const FitOptions& options,
               std::array<int, 3> grid_dims)
    : options_(options) {
  build(unit_positions, targets, target_gradients, grid_dims, nullptr, nullptr, nullptr);
}

Fitter::Fitter(std::vector<Vec3>&& unit_positions, std::vector<double>&& targets,
               std::vector<Vec3f>&& target_gradients, const FitOptions& options,
               std::array<int, 3> grid_dims)
    : options_(options) {
  build(unit_positions, targets, target_gradients, grid_dims, &unit_positions, &targets,
        &target_gradients);
}

void Fitter::build(std::span<const Vec3> unit_positions, std::span<const double> targets,
                   std::span<const Vec3f> target_gradients, std::array<int, 3> grid_dims,
                   std::vector<Vec3>* own_positions, std::vector<double>* own_targets,
                   std::vector<Vec3f>* own_gradients) {
  options_.validate();
  const std::size_t n = unit_positions.size();
  if (targets.size() != n) throw Error("fitter: positions and values differ in count");
  const bool h1 = options_.norm == Norm::H1;
  if (h1 && target_gradients.size() != n) throw Error("fitter: the H1 norm needs gradients");
  {
    std::vector<Vec3f> as_float(n);
    parallel_blocks(n, [&](std::size_t b0, std::size_t b1, std::size_t) {
      for (std::size_t i = b0; i < b1; ++i) as_float[i] = to_float(unit_positions[i]);
    });
    index_ = PointIndex(as_float, 8.0);
  }
  const auto& order = index_.order();
  grid_ = grid_axes(unit_positions, grid_dims);
  if (!grid_.empty()) {
    cell_.resize(n);
    const std::size_t nx = grid_.axis[0].size(), ny = grid_.axis[1].size();
    parallel_blocks(n, [&](std::size_t b0, std::size_t b1, std::size_t) {
      for (std::size_t k = b0; k < b1; ++k) {
        const std::size_t m = order[k];
        cell_[k] = {std::uint16_t(m % nx), std::uint16_t((m / nx) % ny), std::uint16_t(m / (nx * ny))};
      }
    });
  }
  // Into bucket order, one array at a time; inputs handed over are freed as soon as copied, so
  // that a 25 M-point step never holds two copies of everything.
  auto permute = [&](auto& out, auto in, auto* own) {
    out.resize(n);
    parallel_blocks(n, [&](std::size_t b0, std::size_t b1, std::size_t) {
      for (std::size_t k = b0; k < b1; ++k) out[k] = in[order[k]];
    });
    if (own) std::decay_t<decltype(*own)>().swap(*own);
  };
  permute(x_, unit_positions, own_positions);
  permute(r_, targets, own_targets);
  if (h1) permute(gr_, target_gradients, own_gradients);
  else if (own_gradients) std::vector<Vec3f>().swap(*own_gradients);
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
  const Term term{g, sign};
  apply(std::span<const Term>(&term, 1));
}

void Fitter::apply(std::span<const Term> terms) {
  // One pass over the union of the supports; at each point the terms are applied in their order
  // (∇r summed in double and stored as float once).
  std::vector<Box3> supports;
  Box3 all;
  for (const Term& t : terms) {
    supports.push_back(t.g.support(options_.cutoff));
    // A support that is not finite holds no point (as Box3::contains would say point by point).
    const Box3& b = supports.back();
    if (!(std::isfinite(b.lo.x) && std::isfinite(b.lo.y) && std::isfinite(b.lo.z) &&
          std::isfinite(b.hi.x) && std::isfinite(b.hi.y) && std::isfinite(b.hi.z)))
      supports.back() = Box3{};
    if (supports.back().empty()) continue;
    all.expand(supports.back().lo);
    all.expand(supports.back().hi);
  }
  if (all.empty()) return;
  std::vector<std::size_t> buckets;
  std::size_t points = 0;
  index_.for_each_bucket(all, [&](std::size_t b) {
    buckets.push_back(b);
    points += index_.bucket_end(b) - index_.bucket_begin(b);
  });
  std::vector<TermEval> eval;
  for (std::size_t t = 0; t < terms.size(); ++t)
    eval.emplace_back(terms[t].g, terms[t].sign, supports[t], on_grid() ? &grid_ : nullptr);
  const bool h1 = !gr_.empty();
  auto update = [&](std::size_t i0, std::size_t i1, std::size_t) {
    // Per bucket, the terms that reach its cell (a test per point only where a support's edge
    // crosses the cell).
    std::vector<PointIndex::Reach> active;
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t b = buckets[i];
      index_.reaching(b, supports, active);
      if (active.empty()) continue;
      for (std::size_t k = index_.bucket_begin(b); k < index_.bucket_end(b); ++k) {
        const Vec3 x = x_[k];
        double r = r_[k];
        Vec3 gr = h1 ? to_double(gr_[k]) : Vec3{};
        for (const auto& [t, test] : active) {
          if (test && !supports[t].contains(x)) continue;
          // r −= sign·φ(x), ∇r −= sign·∇φ(x).
          const double v = eval[t].value(x, on_grid() ? &cell_[k] : nullptr);
          r += v;
          if (h1) gr = gr + eval[t].gradient(x, v);
        }
        r_[k] = r;
        if (h1) gr_[k] = to_float(gr);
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


Gaussian Fitter::optimise(const Guess& guess, double* cost_before, double* cost_after) {
  std::vector<WindowPoint>& points = window_;
  points.clear();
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
  if (options_.oriented) {
    // σ along the ellipsoid's own axes, which a rotation mixes with the window's: the widest
    // axis's bound for all (before the start is clamped, so a rotated warm start keeps its σ).
    double s_hi = 0;
    for (int a = 0; a < 3; ++a) s_hi = std::max(s_hi, bounds.sigma_hi[a]);
    for (int a = 0; a < 3; ++a) bounds.sigma_hi[a] = s_hi;
  }
  const double theta0[7] = {guess.g.weight,   guess.g.center.x, guess.g.center.y, guess.g.center.z,
                            std::clamp<double>(guess.g.sigma.x, bounds.sigma_lo.x, bounds.sigma_hi.x),
                            std::clamp<double>(guess.g.sigma.y, bounds.sigma_lo.y, bounds.sigma_hi.y),
                            std::clamp<double>(guess.g.sigma.z, bounds.sigma_lo.z, bounds.sigma_hi.z)};
  const double gradient_weight = options_.gradient_length > 0 ? options_.gradient_length : h;
  GaussianCost cost(points, bounds, options_.norm == Norm::H1, gradient_weight);
  *cost_before = cost.cost_without_function();
  Lm7Options lm;
  lm.max_iterations = options_.lm_iterations;
  lm.function_tolerance = options_.lm_relative_tolerance * *cost_before;
  if (options_.oriented)
    return optimise_oriented(points, bounds, theta0, guess.g.rotation, gradient_weight, lm, cost_after);
  double p[7];
  bounds.free(theta0, p);
  const Lm7Summary summary = solve_lm7(cost, p, lm);
  *cost_after = summary.final_cost;
  ++lm_counts_.lm_fits;
  lm_counts_.lm_iterations += std::uint64_t(summary.iterations);
  lm_counts_.lm_points += points.size();
  double theta[7];
  bounds.natural(p, theta);
  Gaussian g;
  g.weight = float(theta[0]);
  g.center = {float(theta[1]), float(theta[2]), float(theta[3])};
  g.sigma = {float(theta[4]), float(theta[5]), float(theta[6])};
  return g;
}

Gaussian Fitter::optimise_oriented(std::span<const WindowPoint> points, const GaussianBounds& bounds,
                                   const double* theta0, Quatf rotation0, double gradient_weight,
                                   const Lm7Options& lm, double* cost_after) {
  const OrientedGaussianCost cost(points, bounds, options_.norm == Norm::H1, gradient_weight);
  double p[10];
  bounds.free(theta0, p);
  // A new function starts axis-aligned (the initial guess's shape); a refined one (mode 2) where
  // it was.
  rotation_vector(rotation_matrix(rotation0), p + 7);
  const Lm7Summary summary = solve_lm10(cost, p, lm);
  *cost_after = summary.final_cost;
  ++lm_counts_.lm_fits;
  lm_counts_.lm_iterations += std::uint64_t(summary.iterations);
  lm_counts_.lm_points += points.size();
  double theta[10];
  cost.natural(p, theta, nullptr);
  Gaussian g;
  g.weight = float(theta[0]);
  g.center = {float(theta[1]), float(theta[2]), float(theta[3])};
  g.sigma = {float(theta[4]), float(theta[5]), float(theta[6])};
  // A rotation of under 10⁻⁴ rad changes nothing visible: the function stays axis-aligned (and
  // keeps the separable fast paths).
  const double angle = std::sqrt(theta[7] * theta[7] + theta[8] * theta[8] + theta[9] * theta[9]);
  if (angle >= 1e-4) g.rotation = quaternion_of(rodrigues(theta + 7));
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
  // The window around the ellipsoid's bounding box (σ_a itself when axis-aligned).
  const Rot3 r = start.axes();
  for (int a = 0; a < 3; ++a) {
    const double w = options_.window_scale * reach * start.extent(a, r);
    guess.window.lo[a] = start.center[a] - w;
    guess.window.hi[a] = start.center[a] + w;
  }
  double before = 0, after = 0;
  return optimise(guess, &before, &after);
}

bool Fitter::fit_coarse(std::vector<Gaussian>& out, FitReport& report) {
  const std::size_t n = x_.size();
  std::vector<Vec3> cx;
  std::vector<double> cy;
  std::vector<Vec3f> cg;
  std::array<int, 3> dims{0, 0, 0};
  const bool h1 = !gr_.empty();
  auto take = [&](std::size_t k, std::size_t slot) {
    cx[slot] = x_[k];
    cy[slot] = r_[k];
    if (h1) cg[slot] = gr_[k];
  };
  if (on_grid()) {
    // Every second grid point per axis (indices divisible by 2), in grid order for the coarse
    // fitter's own grid check.
    // An axis of one point (a 2-D grid) stays one point; the others must keep ≥ 16.
    for (int a = 0; a < 3; ++a) {
      const std::size_t size = grid_.axis[a].size();
      dims[a] = size == 1 ? 1 : int((size + 1) / 2);
      if (size > 1 && dims[a] < 16) return false;
    }
    const std::size_t count = std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
    cx.resize(count), cy.resize(count);
    if (h1) cg.resize(count);
    for (std::size_t k = 0; k < n; ++k) {
      const GridCell& c = cell_[k];
      if (c[0] % 2 || c[1] % 2 || c[2] % 2) continue;
      take(k, std::size_t(c[0] / 2) +
                  std::size_t(dims[0]) * (std::size_t(c[1] / 2) + std::size_t(dims[1]) * (c[2] / 2)));
    }
  } else {
    // Every 8th point in bucket order: spread evenly over space, like one level of a grid.
    if (n / 8 < 4096) return false;
    const std::size_t count = (n + 7) / 8;
    cx.resize(count), cy.resize(count);
    if (h1) cg.resize(count);
    for (std::size_t k = 0, slot = 0; k < n; k += 8, ++slot) take(k, slot);
    dims = {0, 0, 0};
  }
  FitOptions coarse = options_;
  coarse.coarse_levels = options_.coarse_levels - 1;
  Fitter level(std::move(cx), std::move(cy), std::move(cg), coarse, dims);
  const FitReport r = level.run(out);
  report.joint_fits += r.joint_fits;
  report.joint_points += r.joint_points;
  report.pruned += r.pruned;
  lm_counts_.add_work(r);
  return true;
}

FitReport Fitter::run(std::vector<Gaussian>& out) {
  const auto t0 = std::chrono::steady_clock::now();
  FitReport report;
  lm_counts_ = {};
  const std::uint64_t cap = options_.max_functions ? options_.max_functions : r_.size();
  const std::size_t first = out.size();
  std::vector<char> frozen;  // spikes are not refined jointly
  // Supports of this run's non-spike functions, to find neighbours without scanning them all.
  SupportGrid supports(index_.bounds(), 16);
  auto support_of = [&](std::size_t j) { return out[j].support(options_.cutoff); };
  if (options_.coarse_levels > 0 && !converged() && fit_coarse(out, report)) {
    // The coarse level's functions, applied here, are where the greedy loop goes on from.
    PhaseTimer timer(lm_counts_.seconds_add);
    for (std::size_t j = first; j < out.size(); ++j) {
      add(out[j]);
      frozen.push_back(0);  // a coarse level's one-point function spans fine points: refinable
      supports.insert(std::uint32_t(j), support_of(j));
    }
    report.functions = std::uint32_t(out.size() - first);
  }
  while (!converged()) {
    if (report.functions >= cap) {
      report.status = FitStatus::FunctionCap;
      break;
    }
    const std::size_t k = tracker_.top().point;
    const double r0 = std::abs(r_[k]);
    double before = 0, after = 0;
    Gaussian g;
    {
      PhaseTimer timer(lm_counts_.seconds_single);
      g = optimise(initial_guess(k), &before, &after);
    }
    bool use_spike = !(after < before) || !std::isfinite(after);
    if (!use_spike) {
      {
        PhaseTimer timer(lm_counts_.seconds_add);
        add(g);
      }
      out.push_back(g);
      frozen.push_back(0);
      ++report.functions;
      const std::size_t i0 = out.size() - 1;
      std::vector<std::size_t> set = neighbours(out, first, g, i0, frozen, &supports);
      set.push_back(i0);
      std::vector<Box3> before_refit;
      for (std::size_t j : set) before_refit.push_back(j == i0 ? Box3{} : support_of(j));
      if (set.size() > 1)
        report.joint_fits += refit_group(out, set, nullptr, &report.joint_points);
      for (std::size_t s = 0; s < set.size(); ++s) {
        supports.erase(std::uint32_t(set[s]), before_refit[s]);
        supports.insert(std::uint32_t(set[s]), support_of(set[s]));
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
    FitReport phases = lm_counts_;
    {
      PhaseTimer timer(phases.seconds_prune);
      prune(out, first, frozen, report);
    }
    lm_counts_ = phases;  // pruning's gathers and applies are pruning's
  }
  // A function whose |λ| ended at or below the cutoff is zero everywhere (truncated, gaussian.h):
  // it changes no point, so it goes (tornado 32³ × 100, DE: 3 of 6,488).
  for (std::size_t i = out.size(); i-- > first;) {
    if (!out[i].support(options_.cutoff).empty()) continue;
    out.erase(out.begin() + std::ptrdiff_t(i));
    frozen.erase(frozen.begin() + std::ptrdiff_t(i - first));
    ++report.pruned;
  }
  report.functions = std::uint32_t(out.size() - first);
  report.spikes = 0;
  for (char f : frozen) report.spikes += f;
  report.residual_max = residual_max();
  report.add_work(lm_counts_);  // report's own counters are still zero here
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace funcvol
