// fit/oriented_cost against independent computations: Rodrigues' rotation against Eigen's
// AngleAxis, the right Jacobian and the point Jacobian against central differences, and the
// 10-parameter LM recovering a known rotated Gaussian.
#include "funcvol/fit/oriented_cost.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "funcvol/fit/lm7.h"

namespace funcvol {
namespace {

TEST(OrientedCost, RodriguesIsEigensAngleAxisAndLogInvertsIt) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int t = 0; t < 50; ++t) {
    double w[3] = {u(rng), u(rng), u(rng)};
    if (t == 0) w[0] = w[1] = w[2] = 1e-7;  // the series branch
    const Eigen::Vector3d v(w[0], w[1], w[2]);
    const Eigen::Matrix3d e = v.norm() > 0
                                  ? Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix()
                                  : Eigen::Matrix3d::Identity();
    const Rot3 r = rodrigues(w);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.m[i][j], e(i, j), 1e-12);
    if (v.norm() < 3.1) {
      double back[3];
      rotation_vector(r, back);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], w[i], 1e-9);
    }
  }
}

TEST(OrientedCost, RightJacobianMatchesDifferences) {
  // R(ω + h e_c) ≈ R(ω) exp([h J_r e_c]×): the log of R(ω)ᵀ R(ω + h e_c), divided by h.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int t = 0; t < 20; ++t) {
    double w[3] = {u(rng), u(rng), u(rng)}, jr[3][3];
    right_jacobian(w, jr);
    const Rot3 r0 = rodrigues(w);
    for (int c = 0; c < 3; ++c) {
      const double h = 1e-6;
      double wp[3] = {w[0], w[1], w[2]};
      wp[c] += h;
      const Rot3 r1 = rodrigues(wp);
      Rot3 d;  // r0ᵀ r1
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          d.m[i][j] = 0;
          for (int l = 0; l < 3; ++l) d.m[i][j] += r0.m[l][i] * r1.m[l][j];
        }
      double v[3];
      rotation_vector(d, v);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(v[i] / h, jr[i][c], 1e-5);
    }
  }
}

TEST(OrientedCost, PointJacobianMatchesCentralDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.35, 0.65), a(-1, 1);
  for (int t = 0; t < 30; ++t) {
    const double theta[10] = {0.7, 0.5, 0.48, 0.52, 0.08, 0.03, 0.05, a(rng), a(rng), a(rng)};
    const WindowPoint q{{u(rng), u(rng), u(rng)}, 0.2, {0.1, -0.3, 0.2}};
    double r[4], j[40];
    oriented_point_residuals(theta, q, true, r, j);
    for (int k = 0; k < 10; ++k) {
      const double h = 1e-7;
      double tp[10], tm[10], rp[4], rm[4];
      std::copy(theta, theta + 10, tp);
      std::copy(theta, theta + 10, tm);
      tp[k] += h;
      tm[k] -= h;
      oriented_point_residuals(tp, q, true, rp, nullptr);
      oriented_point_residuals(tm, q, true, rm, nullptr);
      for (int row = 0; row < 4; ++row) {
        const double numeric = (rp[row] - rm[row]) / (2 * h);
        EXPECT_NEAR(j[10 * row + k], numeric, 1e-5 * (1 + std::abs(numeric)))
            << "row " << row << " parameter " << k;
      }
    }
  }
}

TEST(OrientedCost, LmRecoversARotatedGaussianThatNoAxisAlignedOneFits) {
  // Data: one thin ellipsoid tilted 40° about z and 25° about x; start axis-aligned.
  const double angle_z = 40 * M_PI / 180, angle_x = 25 * M_PI / 180;
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(angle_z, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(angle_x, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  Rot3 truth_r;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) truth_r.m[i][k] = rot(i, k);
  const Gaussian truth{0.8f, {0.5f, 0.5f, 0.5f}, {0.15f, 0.03f, 0.06f}, quaternion_of(truth_r)};
  std::vector<WindowPoint> points;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 24; ++j)
      for (int k = 0; k < 24; ++k) {
        const Vec3 x{0.1 + 0.8 * i / 23, 0.1 + 0.8 * j / 23, 0.1 + 0.8 * k / 23};
        const double v = truth.value(x);
        points.push_back({x, v, truth.gradient_from_value(x, v)});
      }
  GaussianBounds b;
  b.lambda_max = 2;
  b.centre = {0.5, 0.5, 0.5};
  b.centre_range = {0.3, 0.3, 0.3};
  b.sigma_lo = {0.005, 0.005, 0.005};
  b.sigma_hi = {0.4, 0.4, 0.4};
  const OrientedGaussianCost cost(points, b, true, 1.0 / 23);
  const double start[7] = {0.5, 0.52, 0.49, 0.5, 0.1, 0.05, 0.05};
  double p[10];
  b.free(start, p);
  p[7] = 0.05, p[8] = -0.05, p[9] = 0.1;  // a nudge off the identity
  Lm7Options o;
  o.max_iterations = 200;
  const Lm7Summary s = solve_lm10(cost, p, o);
  ASSERT_TRUE(s.ok);
  EXPECT_LT(s.final_cost, 1e-8 * s.initial_cost);
  double theta[10];
  cost.natural(p, theta, nullptr);
  const Gaussian fitted{float(theta[0]),
                        {float(theta[1]), float(theta[2]), float(theta[3])},
                        {float(theta[4]), float(theta[5]), float(theta[6])},
                        quaternion_of(rodrigues(theta + 7))};
  double worst = 0;
  for (const WindowPoint& q : points) worst = std::max(worst, std::abs(fitted.value(q.x) - q.r));
  EXPECT_LT(worst, 1e-4);
}

}  // namespace
}  // namespace funcvol
