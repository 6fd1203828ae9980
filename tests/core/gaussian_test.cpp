#include "funcvol/core/gaussian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>

namespace funcvol {
namespace {

Gaussian sample_gaussian() { return {0.8f, {0.4f, 0.5f, 0.6f}, {0.1f, 0.05f, 0.2f}}; }

TEST(Gaussian, ValueAtCentreIsWeightAndFallsOffAsTheFormula) {
  const Gaussian g = sample_gaussian();
  EXPECT_DOUBLE_EQ(g.value({0.4f, 0.5f, 0.6f}), double(0.8f));
  // One σ away along y: λ·e^{−1/2}.
  const Vec3 p{0.4f, 0.5f + 0.05f, 0.6f};
  const double dy = (p.y - double(0.5f)) / double(0.05f);
  EXPECT_NEAR(g.value(p), double(0.8f) * std::exp(-0.5 * dy * dy), 1e-15);
  EXPECT_NEAR(g.value(p), 0.8 * std::exp(-0.5), 1e-6);
}

TEST(Gaussian, GradientMatchesCentralDifferences) {
  const Gaussian g = sample_gaussian();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.2, 0.8);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    const Vec3 grad = g.gradient(x);
    for (int a = 0; a < 3; ++a) {
      const double h = 1e-6;
      Vec3 xp = x, xm = x;
      xp[a] += h;
      xm[a] -= h;
      const double numeric = (g.value(xp) - g.value(xm)) / (2 * h);
      EXPECT_NEAR(grad[a], numeric, 1e-6 * (1 + std::abs(numeric))) << "axis " << a;
    }
  }
}

TEST(Gaussian, SupportIsWhereMagnitudeReachesTheCutoff) {
  const Gaussian g = sample_gaussian();
  const double cutoff = 1e-3;
  const Box3 box = g.support(cutoff);
  for (int a = 0; a < 3; ++a) {
    Vec3 on_face = to_double(g.center);
    on_face[a] = box.hi[a];
    EXPECT_NEAR(std::abs(g.value(on_face)), cutoff, 1e-9);
    on_face[a] = box.lo[a];
    EXPECT_NEAR(std::abs(g.value(on_face)), cutoff, 1e-9);
  }
  const Gaussian tiny{0.0005f, {0.5f, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f}};
  EXPECT_TRUE(tiny.support(cutoff).empty());
}

// least_turned against brute force: all 48 signed permutation matrices Q, those with det +1 the
// 24 frames of one ellipsoid (R' = R·Q, σ'_a = σ_π(a)); the chosen frame has the largest trace
// among them, describes the same function and turns by at most 62.8°.
TEST(Gaussian, LeastTurnedIsTheFrameOfLargestTraceAndTheSameFunction) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  int turned = 0;
  for (int trial = 0; trial < 500; ++trial) {
    double q[4] = {n(rng), n(rng), n(rng), n(rng)};
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const Quatf rotation{float(std::abs(q[0]) / norm), float(q[1] / norm), float(q[2] / norm),
                         float(q[3] / norm)};
    const Gaussian g(
        0.7f, {0.5f, 0.4f, 0.6f},
        {float(0.02 + 0.2 * u(rng)), float(0.02 + 0.2 * u(rng)), float(0.02 + 0.2 * u(rng))},
        rotation);
    const Gaussian h = least_turned(g);
    const Rot3 r = g.axes(), rh = h.axes();
    double brute = -4;
    for (const auto& pi : perms)
      for (int signs = 0; signs < 8; ++signs) {
        double m[3][3] = {};
        for (int a = 0; a < 3; ++a) m[pi[a]][a] = (signs >> a & 1) ? -1 : 1;
        const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        if (det < 0) continue;
        double trace = 0;
        for (int a = 0; a < 3; ++a)
          for (int k = 0; k < 3; ++k) trace += r.m[a][k] * m[k][a];
        brute = std::max(brute, trace);
      }
    const double trace = rh.m[0][0] + rh.m[1][1] + rh.m[2][2];
    EXPECT_NEAR(trace, brute, 1e-6) << "trial " << trial;
    EXPECT_LE(std::acos(std::clamp((trace - 1) / 2, -1.0, 1.0)), 1.0965 + 1e-6);
    // The same σ, in some order.
    std::array<float, 3> a{g.sigma.x, g.sigma.y, g.sigma.z}, b{h.sigma.x, h.sigma.y, h.sigma.z};
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b);
    for (int k = 0; k < 20; ++k) {
      const Vec3 x{0.5 + 0.1 * n(rng), 0.4 + 0.1 * n(rng), 0.6 + 0.1 * n(rng)};
      EXPECT_NEAR(h.value(x), g.value(x), 2e-6) << "trial " << trial;
    }
    turned += !(h.rotation == g.rotation);
  }
  EXPECT_GT(turned, 400);  // a random rotation is rarely its own least-turned frame
  const Gaussian aligned = sample_gaussian();
  const Gaussian same = least_turned(aligned);
  EXPECT_EQ(same.rotation, aligned.rotation);
  EXPECT_EQ(same.sigma, aligned.sigma);
}

TEST(Gaussian, TruncatedSumSkipsPointsOutsideTheSupport) {
  const std::vector<Gaussian> gs = {sample_gaussian(),
                                    {-0.3f, {0.7f, 0.7f, 0.7f}, {0.05f, 0.05f, 0.05f}}};
  const Vec3 inside_first{0.45, 0.5, 0.6};
  EXPECT_NEAR(evaluate_sum(gs, inside_first), gs[0].value(inside_first), 1e-15);
  const Vec3 far{0.0, 0.0, 0.0};
  EXPECT_EQ(evaluate_sum(gs, far), 0.0);
}

}  // namespace
}  // namespace funcvol
