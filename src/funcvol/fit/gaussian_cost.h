// fit/gaussian_cost: the cost of one new basis function over the points of its fit window, as
// residuals for Levenberg–Marquardt (ceres/tiny_solver.h). With the H1 norm (paper Eq. 8) each
// point contributes 4 residuals — value and the 3 partial derivatives — against the current
// residual r and its gradient; with L2 only the value. The 7 parameters are bounded through a
// smooth change of variables (tanh / logistic), because unbounded LM lets λ blow up and centres
// leave the domain (measured in the prototype).
#pragma once
#include <Eigen/Core>
#include <span>
#include <vector>

#include "funcvol/core/gaussian.h"

namespace funcvol {

// Bounds of the search and the map between free variables p ∈ R^7 and (λ, μ, σ).
struct GaussianBounds {
  double lambda_max = 1;  // |λ| ≤ lambda_max
  Vec3 centre;            // μ_a ∈ centre_a ± centre_range_a
  Vec3 centre_range{1, 1, 1};
  Vec3 sigma_lo{1e-3, 1e-3, 1e-3}, sigma_hi{1, 1, 1};

  // θ = (λ, μx, μy, μz, σx, σy, σz) from p; dθ/dp (diagonal) if wanted.
  void natural(const double* p, double* theta, double* dtheta_dp = nullptr) const;
  // p from θ (θ clamped strictly inside the bounds).
  void free(const double* theta, double* p) const;
};

struct WindowPoint {
  Vec3 x;       // unit coordinates
  double r;     // current residual (normalised units)
  Vec3 grad_r;  // ∇r
};

class GaussianCost {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 7 };

  // gradient_weight multiplies the derivative residuals (1 = paper Eq. 8 in unit coordinates).
  GaussianCost(std::span<const WindowPoint> points, const GaussianBounds& bounds, bool h1,
               double gradient_weight = 1.0)
      : points_(points),
        bounds_(bounds),
        per_point_(h1 ? 4 : 1),
        gradient_weight_(gradient_weight) {}

  int NumResiduals() const { return int(points_.size()) * per_point_; }
  // Residuals φ(x_i) − r_i (and ∂φ/∂x_a − ∂r/∂x_a for H1); jacobian column-major, may be null.
  bool operator()(const double* p, double* residuals, double* jacobian) const;
  // ½ Σ residual² with no function at all (λ = 0): what a new function must beat.
  double cost_without_function() const;
  // ½ Σ residual² at p and, if jtj/jtr are given, the normal equations JᵀJ (7×7, row-major) and
  // Jᵀr of the residuals above, summed point by point (no Jacobian stored). NaN if not finite.
  double normal_equations(const double* p, double* jtj, double* jtr) const;

 private:
  std::span<const WindowPoint> points_;
  GaussianBounds bounds_;
  int per_point_;
  double gradient_weight_;
};

// Residuals and Jacobian with respect to θ = (λ, μ, σ) for one point (exposed for tests).
// out_r[0..per_point), out_j[per_point × 7] row-major.
void gaussian_point_residuals(const double* theta, const WindowPoint& q, bool h1, double* out_r,
                              double* out_j);

// Keeps every k-th point (in the given order) when there are more than `limit` (0 = no limit).
void thin(std::vector<WindowPoint>& points, std::size_t limit);

}  // namespace funcvol
