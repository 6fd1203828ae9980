#include "funcvol/core/gaussian.h"

#include <gtest/gtest.h>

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
