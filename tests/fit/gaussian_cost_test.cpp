// GaussianCost / gaussian_point_residuals: the analytic Jacobians against central differences,
// in θ = (λ, μ, σ) and through the bounded change of variables; and joint_fit's Jacobian-free
// contract (it lowers the cost and recovers a known pair of functions).
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/joint_fit.h"

using namespace funcvol;

namespace {

const double kTheta[7] = {0.7, 0.45, 0.52, 0.48, 0.11, 0.07, 0.15};

std::vector<WindowPoint> some_points() {
  std::vector<WindowPoint> pts;
  for (double x : {0.3, 0.47, 0.6})
    for (double y : {0.41, 0.55})
      for (double z : {0.35, 0.5, 0.62})
        pts.push_back({{x, y, z}, 0.1 * x - 0.2 * y, {0.3, -0.1, 0.2}});
  return pts;
}

void check_theta_jacobian(bool h1) {
  const int rows = h1 ? 4 : 1;
  for (const WindowPoint& q : some_points()) {
    double r[4], j[28];
    gaussian_point_residuals(kTheta, q, h1, r, j);
    for (int c = 0; c < 7; ++c) {
      const double step = 1e-6 * std::max(1.0, std::abs(kTheta[c]));
      double tp[7], tm[7], rp[4], rm[4];
      std::copy(kTheta, kTheta + 7, tp);
      std::copy(kTheta, kTheta + 7, tm);
      tp[c] += step;
      tm[c] -= step;
      gaussian_point_residuals(tp, q, h1, rp, nullptr);
      gaussian_point_residuals(tm, q, h1, rm, nullptr);
      for (int k = 0; k < rows; ++k) {
        const double fd = (rp[k] - rm[k]) / (2 * step);
        EXPECT_NEAR(j[7 * k + c], fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << "row " << k << " column " << c;
      }
    }
  }
}

}  // namespace

TEST(GaussianCost, PointJacobianH1MatchesFiniteDifferences) { check_theta_jacobian(true); }
TEST(GaussianCost, PointJacobianL2MatchesFiniteDifferences) { check_theta_jacobian(false); }

TEST(GaussianCost, BoundedJacobianMatchesFiniteDifferences) {
  const auto pts = some_points();
  GaussianBounds b;
  b.lambda_max = 2;
  b.centre = {0.5, 0.5, 0.5};
  b.centre_range = {0.2, 0.2, 0.2};
  b.sigma_lo = {0.01, 0.01, 0.01};
  b.sigma_hi = {0.3, 0.3, 0.3};
  double p[7];
  b.free(kTheta, p);
  double back[7];
  b.natural(p, back);
  for (int c = 0; c < 7; ++c) EXPECT_NEAR(back[c], kTheta[c], 1e-9);
  for (bool h1 : {true, false}) {
    GaussianCost cost(pts, b, h1, 0.03);
    const int rows = cost.NumResiduals();
    std::vector<double> res(rows), jac(std::size_t(rows) * 7), rp(rows), rm(rows);
    ASSERT_TRUE(cost(p, res.data(), jac.data()));
    for (int c = 0; c < 7; ++c) {
      double pp[7], pm[7];
      std::copy(p, p + 7, pp);
      std::copy(p, p + 7, pm);
      const double step = 1e-6;
      pp[c] += step;
      pm[c] -= step;
      ASSERT_TRUE(cost(pp, rp.data(), nullptr));
      ASSERT_TRUE(cost(pm, rm.data(), nullptr));
      for (int k = 0; k < rows; ++k) {
        const double fd = (rp[k] - rm[k]) / (2 * step);
        EXPECT_NEAR(jac[std::size_t(c) * rows + k], fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << (h1 ? "H1" : "L2") << " row " << k << " column " << c;
      }
    }
  }
}

namespace {

// Σ of the given functions and its gradient on a 20³ grid of the unit cube.
std::vector<WindowPoint> sum_on_grid(std::span<const Gaussian> truth) {
  std::vector<WindowPoint> pts;
  const int n = 20;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 x{i / (n - 1.0), j / (n - 1.0), k / (n - 1.0)};
        WindowPoint w{x, 0, {}};
        for (const Gaussian& g : truth) {
          w.r += g.value(x);
          w.grad_r = w.grad_r + g.gradient(x);
        }
        pts.push_back(w);
      }
  return pts;
}

std::vector<GaussianBounds> loose_bounds(std::span<const Gaussian> start) {
  std::vector<GaussianBounds> bounds(start.size());
  for (std::size_t f = 0; f < start.size(); ++f) {
    bounds[f].lambda_max = 2;
    bounds[f].centre = to_double(start[f].center);
    bounds[f].centre_range = {0.2, 0.2, 0.2};
    bounds[f].sigma_lo = {0.01, 0.01, 0.01};
    bounds[f].sigma_hi = {0.3, 0.3, 0.3};
  }
  return bounds;
}

}  // namespace

TEST(JointFit, RecoversTwoOverlappingGaussians) {
  const Gaussian truth[2] = {{0.8f, {0.45f, 0.5f, 0.5f}, {0.1f, 0.08f, 0.12f}},
                             {-0.4f, {0.6f, 0.55f, 0.5f}, {0.06f, 0.09f, 0.07f}}};
  const std::vector<WindowPoint> pts = sum_on_grid(truth);
  std::vector<Gaussian> start = {{0.6f, {0.47f, 0.52f, 0.49f}, {0.08f, 0.1f, 0.1f}},
                                 {-0.3f, {0.58f, 0.53f, 0.52f}, {0.08f, 0.08f, 0.08f}}};
  const std::vector<GaussianBounds> bounds = loose_bounds(start);
  const JointFitResult r = joint_fit(pts, start, bounds, true, 1.0 / 19, 100, 1e-6);
  EXPECT_LT(r.cost_after, 1e-6 * r.cost_before);
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR(start[f].weight, truth[f].weight, 2e-3);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(start[f].center[a], truth[f].center[a], 1e-3);
      EXPECT_NEAR(start[f].sigma[a], truth[f].sigma[a], 1e-3);
    }
  }
}

// Rotated functions keep their orientation in a joint fit; λ, μ and σ are refined in their own
// axes (the H1 rows rotated back to world axes), and the result is the truth.
TEST(JointFit, RecoversTwoOverlappingRotatedGaussians) {
  const Quatf q0{0.9238795f, 0.0f, 0.0f, 0.3826834f};  // 45° about z
  const Quatf q1{0.8660254f, 0.5f, 0.0f, 0.0f};        // 60° about x
  const Gaussian truth[2] = {{0.8f, {0.45f, 0.5f, 0.5f}, {0.12f, 0.05f, 0.1f}, q0},
                             {-0.4f, {0.6f, 0.55f, 0.5f}, {0.06f, 0.1f, 0.04f}, q1}};
  const std::vector<WindowPoint> pts = sum_on_grid(truth);
  std::vector<Gaussian> start = {{0.6f, {0.47f, 0.52f, 0.49f}, {0.1f, 0.07f, 0.08f}, q0},
                                 {-0.3f, {0.58f, 0.53f, 0.52f}, {0.08f, 0.08f, 0.06f}, q1}};
  const std::vector<GaussianBounds> bounds = loose_bounds(start);
  const JointFitResult r = joint_fit(pts, start, bounds, true, 1.0 / 19, 100, 1e-6);
  EXPECT_LT(r.cost_after, 1e-6 * r.cost_before);
  for (int f = 0; f < 2; ++f) {
    EXPECT_EQ(start[f].rotation, truth[f].rotation);
    EXPECT_NEAR(start[f].weight, truth[f].weight, 2e-3);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(start[f].center[a], truth[f].center[a], 1e-3);
      EXPECT_NEAR(start[f].sigma[a], truth[f].sigma[a], 1e-3);
    }
  }
}
