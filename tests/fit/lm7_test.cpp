// solve_lm7 (fit/lm7.h) against ceres::TinySolver, whose algorithm it repeats on normal
// equations; GaussianCost::normal_equations against JᵀJ and Jᵀr of the dense Jacobian; and
// PointIndex against brute force: box queries reach every point inside, bucket_box holds every
// point of its bucket (the fitter's per-cell tests rely on both).
#include <gtest/gtest.h>

#include <ceres/tiny_solver.h>

#include <cmath>
#include <random>
#include <vector>

#include "funcvol/fit/gaussian_cost.h"
#include "funcvol/fit/lm7.h"
#include "funcvol/fit/point_index.h"

using namespace funcvol;

namespace {

// A 12³ window around a known Gaussian plus a slope; residual and gradient analytic.
std::vector<WindowPoint> window() {
  const Gaussian truth{0.6f, {0.52f, 0.47f, 0.5f}, {0.09f, 0.13f, 0.07f}};
  std::vector<WindowPoint> pts;
  const int n = 12;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 x{0.2 + 0.6 * i / (n - 1.0), 0.2 + 0.6 * j / (n - 1.0),
                     0.2 + 0.6 * k / (n - 1.0)};
        WindowPoint w{x, truth.value(x) + 0.02 * x.x, truth.gradient(x)};
        w.grad_r.x += 0.02;
        pts.push_back(w);
      }
  return pts;
}

GaussianBounds bounds() {
  GaussianBounds b;
  b.lambda_max = 1.5;
  b.centre = {0.5, 0.5, 0.5};
  b.centre_range = {0.2, 0.2, 0.2};
  b.sigma_lo = {0.01, 0.01, 0.01};
  b.sigma_hi = {0.3, 0.3, 0.3};
  return b;
}

}  // namespace

TEST(Lm7, NormalEquationsAreThoseOfTheDenseJacobian) {
  const auto pts = window();
  const GaussianBounds b = bounds();
  const double theta[7] = {0.4, 0.48, 0.5, 0.53, 0.1, 0.1, 0.1};
  double p[7];
  b.free(theta, p);
  for (bool h1 : {true, false}) {
    const GaussianCost cost(pts, b, h1, 0.05);
    const int rows = cost.NumResiduals();
    Eigen::VectorXd r(rows);
    Eigen::MatrixXd jac(rows, 7);  // column-major, as operator() writes it
    ASSERT_TRUE(cost(p, r.data(), jac.data()));
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd jtr = jac.transpose() * r;
    double a[49], g[7];
    const double c = cost.normal_equations(p, a, g);
    EXPECT_NEAR(c, 0.5 * r.squaredNorm(), 1e-12 * r.squaredNorm());
    for (int i = 0; i < 7; ++i) {
      EXPECT_NEAR(g[i], jtr[i], 1e-10 * (1 + std::abs(jtr[i]))) << i;
      for (int k = 0; k < 7; ++k)
        EXPECT_NEAR(a[7 * i + k], jtj(i, k), 1e-10 * (1 + std::abs(jtj(i, k)))) << i << "," << k;
    }
    EXPECT_NEAR(cost.normal_equations(p, nullptr, nullptr), c, 1e-15 * c);
  }
}

TEST(Lm7, FollowsTinySolverStepForStep) {
  const auto pts = window();
  const GaussianBounds b = bounds();
  const double theta0[7] = {0.3, 0.46, 0.5, 0.55, 0.12, 0.09, 0.1};
  for (bool h1 : {true, false}) {
    const GaussianCost cost(pts, b, h1, 0.05);
    double p_ours[7];
    b.free(theta0, p_ours);
    ceres::TinySolver<GaussianCost>::Parameters p_tiny;
    b.free(theta0, p_tiny.data());
    ceres::TinySolver<GaussianCost> tiny;
    tiny.options.max_num_iterations = 50;
    tiny.Solve(cost, &p_tiny);
    Lm7Options o;  // TinySolver's defaults
    const Lm7Summary s = solve_lm7(cost, p_ours, o);
    ASSERT_TRUE(s.ok);
    EXPECT_EQ(s.iterations, tiny.summary.iterations);
    EXPECT_NEAR(s.initial_cost, tiny.summary.initial_cost, 1e-12 * tiny.summary.initial_cost);
    EXPECT_NEAR(s.final_cost, tiny.summary.final_cost, 1e-9 * tiny.summary.initial_cost);
    EXPECT_LT(s.final_cost, 0.05 * s.initial_cost);  // what remains is mostly the slope
    for (int c = 0; c < 7; ++c) EXPECT_NEAR(p_ours[c], p_tiny[c], 1e-6) << c;
  }
}

TEST(Lm7, StopsEarlierWithALooserTolerance) {
  const auto pts = window();
  const GaussianBounds b = bounds();
  const double theta0[7] = {0.3, 0.46, 0.5, 0.55, 0.12, 0.09, 0.1};
  const GaussianCost cost(pts, b, true, 0.05);
  double tight[7], loose[7];
  b.free(theta0, tight);
  b.free(theta0, loose);
  Lm7Options o;
  const Lm7Summary a = solve_lm7(cost, tight, o);
  o.function_tolerance = 1e-2 * cost.cost_without_function();
  const Lm7Summary c = solve_lm7(cost, loose, o);
  EXPECT_LT(c.iterations, a.iterations);
  EXPECT_LE(a.final_cost, c.final_cost);
  EXPECT_LT(c.final_cost, 0.05 * c.initial_cost);
}

TEST(PointIndex, BoxQueriesReachEveryPointInsideInDouble) {
  // Points are filed by their float positions; a box in double must still reach every point
  // whose double position it contains, also when the box edge sits on the points.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3f> fp;
  std::vector<Vec3> dp;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 x{u(rng), u(rng), 0.1 + 0.3 * u(rng)};
    dp.push_back(x);
    fp.push_back(to_float(x));
  }
  const PointIndex index(fp, 8.0);
  std::vector<int> position(dp.size());
  for (std::size_t k = 0; k < dp.size(); ++k) position[index.order()[k]] = int(k);
  for (int trial = 0; trial < 300; ++trial) {
    // Box edges exactly on points' double coordinates.
    const Vec3 a = dp[std::size_t(trial) * 37 % dp.size()],
               b = dp[std::size_t(trial) * 91 % dp.size()];
    Box3 box;
    box.expand(a);
    box.expand(b);
    std::vector<char> reached(dp.size(), 0);
    index.for_each_bucket(box, [&](std::size_t bucket) {
      for (std::size_t k = index.bucket_begin(bucket); k < index.bucket_end(bucket); ++k)
        reached[k] = 1;
    });
    for (std::size_t i = 0; i < dp.size(); ++i)
      if (box.contains(dp[i])) {
        ASSERT_TRUE(reached[std::size_t(position[i])]) << trial << " " << i;
      }
  }
}

TEST(PointIndex, BucketBoxHoldsEveryPointOfItsBucket) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 5.0);
  std::vector<Vec3f> fp;
  std::vector<Vec3> dp;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 x{u(rng), 0.25 * u(rng), 1e-3 * u(rng) + 100};
    dp.push_back(x);
    fp.push_back(to_float(x));
  }
  const PointIndex index(fp, 8.0);
  std::size_t checked = 0;
  for (std::size_t b = 0; b < index.bucket_count(); ++b) {
    const Box3 cell = index.bucket_box(b);
    for (std::size_t k = index.bucket_begin(b); k < index.bucket_end(b); ++k, ++checked)
      ASSERT_TRUE(cell.contains(dp[index.order()[k]])) << "bucket " << b;
  }
  EXPECT_EQ(checked, dp.size());
}
