// fit/oriented_cost: the cost of one new *oriented* basis function (paper §3.3's "arbitrary
// directional ellipsoids") over its fit window — GaussianCost's residuals (value, and with H1 the
// three partial derivatives, paper Eq. 8) for φ(x) = λ exp(−½ Σ_a (u_a/σ_a)²), u = R(ω)ᵀ(x − μ),
// with 10 free variables: the 7 of GaussianBounds (λ, μ, σ bounded by the same change of
// variables) and the rotation vector ω (axis·angle, unbounded; R(ω) by Rodrigues' formula). The
// Jacobian in ω is exact through SO(3)'s right Jacobian J_r(ω): R(ω + dω) ≈ R(ω) exp([J_r dω]×).
#pragma once
#include <span>

#include "funcvol/core/rotation.h"
#include "funcvol/fit/gaussian_cost.h"

namespace funcvol {

// R(ω) (Rodrigues) and J_r(ω), exact to rounding for every ω (series near 0).
Rot3 rodrigues(const double* omega);
void right_jacobian(const double* omega, double jr[3][3]);
// The rotation vector of a rotation (its log), |ω| ≤ π.
void rotation_vector(const Rot3& r, double* omega);

// Residuals φ − r (and R g − ∇r) and their Jacobian (row-major, per_point × 10) with respect to
// θ = (λ, μ, σ, ω), at one point; exposed for tests.
void oriented_point_residuals(const double* theta, const WindowPoint& q, bool h1, double* out_r,
                              double* out_j);

class OrientedGaussianCost {
 public:
  OrientedGaussianCost(std::span<const WindowPoint> points, const GaussianBounds& bounds, bool h1,
                       double gradient_weight = 1.0)
      : points_(points),
        bounds_(bounds),
        per_point_(h1 ? 4 : 1),
        gradient_weight_(gradient_weight) {}

  // ½ Σ residual² at p; with jtj/jtr, the 10×10 normal equations (row-major) and Jᵀr. NaN if not
  // finite.
  double normal_equations(const double* p, double* jtj, double* jtr) const;
  // θ = (λ, μ, σ, ω) from p.
  void natural(const double* p, double* theta, double* dtheta_dp) const;

 private:
  std::span<const WindowPoint> points_;
  GaussianBounds bounds_;
  int per_point_;
  double gradient_weight_;
};

}  // namespace funcvol
