// fit/single_fit: LM on one new function over its window (see the header): the axis-aligned fit
// (7 parameters, GaussianCost, solve_lm7) and the oriented one (10, OrientedGaussianCost,
// solve_lm10), on the same window, bounds and stopping rule.
#include "funcvol/fit/single_fit.h"

#include <algorithm>
#include <cmath>

#include "funcvol/core/rotation.h"
#include "funcvol/fit/lm7.h"
#include "funcvol/fit/oriented_cost.h"

namespace funcvol {

namespace {

// Paper Eq. 8 over λ, μ, σ (the identity rotation): the paper's 7-parameter fit.
void fit_axis(const GaussianCost& cost, const GaussianBounds& bounds, const double* theta0,
              const Lm7Options& lm, SingleFit* fit) {
  double p[7];
  bounds.free(theta0, p);
  const Lm7Summary summary = solve_lm7(cost, p, lm);
  fit->cost_after = summary.final_cost;
  fit->iterations = summary.iterations;
  double theta[7];
  bounds.natural(p, theta);
  Gaussian& g = fit->g;
  g.weight = float(theta[0]);
  g.center = {float(theta[1]), float(theta[2]), float(theta[3])};
  g.sigma = {float(theta[4]), float(theta[5]), float(theta[6])};
}

// The same over 10 parameters: λ, μ, σ and the rotation vector ω (fit/oriented_cost.h).
void fit_oriented(std::span<const WindowPoint> points, const GaussianBounds& bounds, bool h1,
                  double gradient_weight, const double* theta0, Quatf rotation0,
                  const Lm7Options& lm, SingleFit* fit) {
  const OrientedGaussianCost cost(points, bounds, h1, gradient_weight);
  double p[10];
  bounds.free(theta0, p);
  // A new function starts axis-aligned (the initial guess's shape); a refined one (mode 2) where
  // it was.
  rotation_vector(rotation_matrix(rotation0), p + 7);
  const Lm7Summary summary = solve_lm10(cost, p, lm);
  fit->cost_after = summary.final_cost;
  fit->iterations = summary.iterations;
  double theta[10];
  cost.natural(p, theta, nullptr);
  Gaussian& g = fit->g;
  g.weight = float(theta[0]);
  g.center = {float(theta[1]), float(theta[2]), float(theta[3])};
  g.sigma = {float(theta[4]), float(theta[5]), float(theta[6])};
  // A rotation of under 10⁻⁴ rad changes nothing visible: the function stays axis-aligned (and
  // keeps the separable fast paths).
  const double angle = std::sqrt(theta[7] * theta[7] + theta[8] * theta[8] + theta[9] * theta[9]);
  if (angle >= 1e-4) g.rotation = quaternion_of(rodrigues(theta + 7));
}

}  // namespace

SingleFit fit_single(const ResidualField& field, const Guess& guess, const FitOptions& options,
                     std::vector<WindowPoint>& points) {
  const double r_window_max = field.gather(guess.window, points);
  thin(points, options.tuning.max_fit_points);
  const double h = field.index().spacing();
  GaussianBounds bounds;
  bounds.lambda_max = std::max(2.0 * r_window_max, 1e-12);
  bounds.centre = to_double(guess.g.center);
  for (int a = 0; a < 3; ++a) {
    const double half = 0.5 * (guess.window.hi[a] - guess.window.lo[a]);
    bounds.centre_range[a] = std::max(half, h);
    bounds.sigma_lo[a] = 0.25 * h;
    bounds.sigma_hi[a] = std::max(half, 2 * bounds.sigma_lo[a]);
  }
  if (options.basis == Basis::Oriented) {
    // σ along the ellipsoid's own axes, which a rotation mixes with the window's: the widest
    // axis's bound for all (before the start is clamped, so a rotated warm start keeps its σ).
    double s_hi = 0;
    for (int a = 0; a < 3; ++a) s_hi = std::max(s_hi, bounds.sigma_hi[a]);
    for (int a = 0; a < 3; ++a) bounds.sigma_hi[a] = s_hi;
  }
  const double theta0[7] = {
      guess.g.weight,
      guess.g.center.x,
      guess.g.center.y,
      guess.g.center.z,
      std::clamp<double>(guess.g.sigma.x, bounds.sigma_lo.x, bounds.sigma_hi.x),
      std::clamp<double>(guess.g.sigma.y, bounds.sigma_lo.y, bounds.sigma_hi.y),
      std::clamp<double>(guess.g.sigma.z, bounds.sigma_lo.z, bounds.sigma_hi.z)};
  const double glen = options.tuning.gradient_length;
  const double gradient_weight = glen > 0 ? glen : h;
  GaussianCost cost(points, bounds, options.norm == Norm::H1, gradient_weight);
  SingleFit fit;
  fit.cost_before = cost.cost_without_function();
  Lm7Options lm;
  lm.max_iterations = options.tuning.lm_iterations;
  lm.function_tolerance = options.tuning.lm_relative_tolerance * fit.cost_before;
  if (options.basis == Basis::Oriented)
    fit_oriented(points, bounds, options.norm == Norm::H1, gradient_weight, theta0,
                 guess.g.rotation, lm, &fit);
  else
    fit_axis(cost, bounds, theta0, lm, &fit);
  fit.points = points.size();
  return fit;
}

}  // namespace funcvol
