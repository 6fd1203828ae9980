// fit/initial_guess: the start of a new function (see the header).
#include "funcvol/fit/initial_guess.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace funcvol {

namespace {

double half_width(const ResidualField& field, std::size_t k, int axis, int dir) {
  const PointIndex& index = field.index();
  const std::span<const Vec3> x = field.positions();
  const std::span<const double> r = field.residual();
  // Walk from point k along ±axis through a thin prism of neighbours until the residual (same
  // sign as at k) falls below half its value there; interpolate the crossing (paper §3.3: σ from
  // the residual's local extent).
  const Vec3 p = x[k];
  const double r0 = std::abs(r[k]), sign = r[k] >= 0 ? 1.0 : -1.0, half = 0.5 * r0;
  const double h = index.spacing(), tol = 0.5 * h, step = index.bucket_size(axis);
  const Box3& bounds = index.bounds();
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
    index.for_each_bucket(slab, [&](std::size_t b) {
      for (std::size_t q = index.bucket_begin(b); q < index.bucket_end(b); ++q) {
        const double d = dir * (x[q][axis] - p[axis]);
        if (d <= t || d > t + step || !slab.contains(x[q])) continue;
        line.emplace_back(d, sign * r[q]);
      }
    });
    std::sort(line.begin(), line.end());
    for (const auto& [d, v] : line) {
      if (v < half)
        return std::max(0.25 * h, prev_d + (d - prev_d) * (prev_v - half) / (prev_v - v));
      prev_d = d;
      prev_v = v;
    }
  }
  return std::max(prev_d, 0.5 * h);  // reached the domain's edge still above half
}

}  // namespace

Guess initial_guess(const ResidualField& field, std::size_t k, double window_scale) {
  const std::span<const Vec3> x = field.positions();
  const std::span<const double> r = field.residual();
  Guess guess;
  const double r0 = r[k];
  guess.g.weight = float(r0);
  guess.g.center = to_float(x[k]);
  constexpr double kHalfWidthPerSigma = 1.1774100225154747;  // √(2 ln 2)
  for (int a = 0; a < 3; ++a) {
    const double hw = 0.5 * (half_width(field, k, a, +1) + half_width(field, k, a, -1));
    guess.g.sigma[a] = float(hw / kHalfWidthPerSigma);
  }
  const double reach = std::sqrt(2.0 * std::log(std::max(std::abs(r0) / field.cutoff(), 2.0)));
  for (int a = 0; a < 3; ++a) {
    const double w = window_scale * reach * guess.g.sigma[a];
    guess.window.lo[a] = x[k][a] - w;
    guess.window.hi[a] = x[k][a] + w;
  }
  return guess;
}

Gaussian spike(const ResidualField& field, std::size_t k) {
  // A function that fixes point k alone: σ small enough that its neighbours (≈ h away) see
  // exp(−0.5/0.3²) ≈ 0.4 % of it.
  const float s = float(0.3 * field.index().spacing());
  return {float(field.residual()[k]), to_float(field.positions()[k]), {s, s, s}};
}

Guess warm_start(const Gaussian& start, double cutoff, double window_scale) {
  Guess guess;
  guess.g = start;
  const double reach = std::sqrt(2.0 * std::log(std::max(std::abs(start.weight) / cutoff, 2.0)));
  // The window around the ellipsoid's bounding box (σ_a itself when axis-aligned).
  const Rot3 r = start.axes();
  for (int a = 0; a < 3; ++a) {
    const double w = window_scale * reach * start.extent(a, r);
    guess.window.lo[a] = start.center[a] - w;
    guess.window.hi[a] = start.center[a] + w;
  }
  return guess;
}

}  // namespace funcvol
