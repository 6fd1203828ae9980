#include "funcvol/fit/lm7.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace funcvol {
namespace {

// The state TinySolver::Update leaves: the Jacobi-scaled normal equations at x.
template <int N>
struct Linearisation {
  Eigen::Matrix<double, N, N, Eigen::RowMajor> jtj;  // S JᵀJ S
  Eigen::Matrix<double, N, 1> g;                     // S Jᵀ(−r)
  double cost = 0;
  double gradient_max_norm = 0;
};

template <int N, class Cost>
bool linearise(const Cost& cost, const Eigen::Matrix<double, N, 1>& x, bool first,
               Eigen::Matrix<double, N, 1>& scaling, Linearisation<N>& out) {
  Eigen::Matrix<double, N, N, Eigen::RowMajor> jtj;
  Eigen::Matrix<double, N, 1> jtr;
  const double c = cost.normal_equations(x.data(), jtj.data(), jtr.data());
  if (!std::isfinite(c) || !jtj.allFinite() || !jtr.allFinite()) return false;
  if (first)  // 1 / (1 + column norm of J)
    for (int i = 0; i < N; ++i) scaling[i] = 1.0 / (1.0 + std::sqrt(jtj(i, i)));
  out.jtj = scaling.asDiagonal() * jtj * scaling.asDiagonal();
  out.g = -(scaling.asDiagonal() * jtr);
  out.cost = c;
  out.gradient_max_norm = out.g.array().abs().maxCoeff();
  return true;
}

template <int N, class Cost>
Lm7Summary solve(const Cost& cost, double* p, const Lm7Options& options) {
  using Vec = Eigen::Matrix<double, N, 1>;
  Lm7Summary summary;
  Eigen::Map<Vec> x(p);
  Vec scaling = Vec::Ones();
  Linearisation<N> lin;
  if (!linearise<N>(cost, Vec(x), true, scaling, lin)) {
    summary.initial_cost = summary.final_cost = std::numeric_limits<double>::quiet_NaN();
    return summary;
  }
  summary.ok = true;
  summary.initial_cost = summary.final_cost = lin.cost;
  if (lin.gradient_max_norm < options.gradient_tolerance) return summary;
  if (lin.cost < std::numeric_limits<double>::epsilon()) return summary;
  double u = 1.0 / options.initial_trust_region_radius, v = 2;
  Eigen::LDLT<Eigen::Matrix<double, N, N>> ldlt;
  for (summary.iterations = 1; summary.iterations < options.max_iterations; ++summary.iterations) {
    Eigen::Matrix<double, N, N> regularised = lin.jtj;
    for (int i = 0; i < N; ++i) {
      const double d = std::sqrt(u * std::min(std::max(lin.jtj(i, i), 1e-6), 1e32));
      regularised(i, i) += d * d;
    }
    ldlt.compute(regularised);
    const Vec step = ldlt.solve(lin.g);
    const Vec dx = scaling.asDiagonal() * step;
    const double tolerance = options.parameter_tolerance * (x.norm() + options.parameter_tolerance);
    if (dx.norm() < tolerance) break;
    const Vec x_new = x + dx;
    const double cost_new = cost.normal_equations(x_new.data(), nullptr, nullptr);
    // TinySolver compares ‖r‖² (twice the cost) against the model.
    const double cost_change = 2 * lin.cost - 2 * cost_new;
    const double model_change = step.dot(2 * lin.g - lin.jtj * step);
    const double rho = cost_change / model_change;
    if (rho > 0) {
      x = x_new;
      if (std::abs(cost_change) < options.function_tolerance) {
        lin.cost = cost_new;
        break;
      }
      if (!linearise<N>(cost, Vec(x), false, scaling, lin)) {
        lin.cost = cost_new;  // x moved; its cost is known even if its Jacobian is not
        break;
      }
      if (lin.gradient_max_norm < options.gradient_tolerance) break;
      if (lin.cost < std::numeric_limits<double>::epsilon()) break;
      const double t = 2 * rho - 1;
      u *= std::max(1.0 / 3.0, 1.0 - t * t * t);
      v = 2;
    } else {
      if (std::abs(cost_change) < options.function_tolerance) break;
      u *= v;
      v *= 2;
    }
  }
  summary.final_cost = lin.cost;
  return summary;
}

}  // namespace

Lm7Summary solve_lm7(const GaussianCost& cost, double* p, const Lm7Options& options) {
  return solve<7>(cost, p, options);
}

Lm7Summary solve_lm10(const OrientedGaussianCost& cost, double* p, const Lm7Options& options) {
  return solve<10>(cost, p, options);
}

}  // namespace funcvol
