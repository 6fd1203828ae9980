// core/quantiser against its own statement: every code round-trips within half a step, snapping is
// idempotent (what the container writes is what it reads), and quantising a whole function moves
// it by at most about the budget b anywhere — measured here on random functions against a dense
// brute-force evaluation, since the bound is first order.
#include "funcvol/core/quantiser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace funcvol {
namespace {

Gaussian random_function(std::mt19937& rng, bool rotated) {
  std::uniform_real_distribution<double> u(0, 1);
  Gaussian g;
  const double magnitude = std::exp(std::log(0.01) + u(rng) * std::log(500.0));  // 0.01 … 5
  g.weight = float(u(rng) < 0.5 ? -magnitude : magnitude);
  for (int a = 0; a < 3; ++a) {
    g.center[a] = float(-0.2 + 1.4 * u(rng));
    g.sigma[a] = float(std::exp(std::log(1e-3) + u(rng) * std::log(500.0)));  // 0.001 … 0.5
  }
  if (rotated) {
    std::normal_distribution<double> n(0, 1);
    double q[4] = {n(rng), n(rng), n(rng), n(rng)};
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    g.rotation = {float(q[0] / norm), float(q[1] / norm), float(q[2] / norm), float(q[3] / norm)};
  }
  return g;
}

bool same_bits(const Gaussian& a, const Gaussian& b) {
  return a.weight == b.weight && a.center == b.center && a.sigma == b.sigma &&
         a.rotation == b.rotation && std::signbit(a.weight) == std::signbit(b.weight);
}

// The angle of the rotation that takes a to b (unit quaternions), from q = conj(a)·b as
// 2 atan2(|q.xyz|, |q.w|): accurate for small angles, where acos of a dot product is not.
double angle_between(Quatf a, Quatf b) {
  const double aw = a.w, ax = -double(a.x), ay = -double(a.y), az = -double(a.z);
  const double w = aw * b.w - ax * b.x - ay * b.y - az * b.z;
  const double x = aw * b.x + ax * b.w + ay * b.z - az * b.y;
  const double y = aw * b.y - ax * b.z + ay * b.w + az * b.x;
  const double z = aw * b.z + ax * b.y - ay * b.x + az * b.w;
  return 2 * std::atan2(std::sqrt(x * x + y * y + z * z), std::abs(w));
}

TEST(Quantiser, EveryParameterIsWithinHalfItsStep) {
  for (bool rotated : {false, true}) {
    std::mt19937 rng(rotated ? 7 : 3);
    const Quantiser q(0.5 * 0.05, rotated);
    for (int i = 0; i < 5000; ++i) {
      const Gaussian g = random_function(rng, rotated);
      const QuantCodes c = q.quantise(g);
      const Gaussian s = q.dequantise(c);
      if (c.lambda == 0) {
        EXPECT_LE(std::abs(double(g.weight)), 0.5 * q.lambda_step() * (1 + 1e-6));
        continue;
      }
      const double lambda = std::abs(double(s.weight));
      EXPECT_LE(std::abs(double(s.weight) - g.weight), 0.5 * q.lambda_step() * (1 + 1e-6));
      const double ds = q.log_sigma_step(lambda);
      for (int a = 0; a < 3; ++a)
        EXPECT_LE(std::abs(std::log(double(s.sigma[a])) - std::log(double(g.sigma[a]))),
                  0.5 * ds * (1 + 1e-4) + 1e-7);
      for (int a = 0; a < 3; ++a)
        EXPECT_LE(std::abs(double(s.center[a]) - g.center[a]),
                  0.5 * q.centre_step(lambda, s.sigma, a) * (1 + 1e-4) + 1e-7);
      if (rotated) {  // ε ≤ ‖δr‖ ≤ (√3/2)·Δ_r
        EXPECT_LE(angle_between(s.rotation, g.rotation),
                  0.5 * std::sqrt(3.0) * q.rotation_step(lambda, s.sigma) * (1 + 1e-3) + 1e-6);
      }
    }
  }
}

TEST(Quantiser, SnappingTwiceChangesNothing) {
  for (bool rotated : {false, true}) {
    std::mt19937 rng(rotated ? 11 : 5);
    for (double budget : {1e-4, 0.025, 0.5}) {
      const Quantiser q(budget, rotated);
      for (int i = 0; i < 3000; ++i) {
        const Gaussian s = q.snap(random_function(rng, rotated));
        ASSERT_TRUE(same_bits(q.snap(s), s)) << "budget " << budget << " function " << i;
        EXPECT_EQ(q.quantise(s), q.quantise(q.snap(s)));
      }
    }
  }
}

TEST(Quantiser, AFunctionUnderHalfALambdaStepVanishes) {
  const Quantiser q(0.01, false);
  const Gaussian tiny{float(0.49 * q.lambda_step()), {0.5f, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f}};
  EXPECT_EQ(q.quantise(tiny).lambda, 0);
  EXPECT_EQ(q.snap(tiny).weight, 0.f);
  EXPECT_TRUE(q.snap(tiny).support(1e-3).empty());
}

TEST(Quantiser, NonFiniteParametersCodeToBoundedValues) {
  // A diverged LM fit may hand NaN or ∞ to snap before the fitter discards it: no undefined
  // conversion, and the codes stay within what a decoder accepts.
  const Quantiser q(0.025, true);
  const float nan = std::numeric_limits<float>::quiet_NaN(),
              inf = std::numeric_limits<float>::infinity();
  for (const Gaussian& g :
       {Gaussian{nan, {0.5f, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f}},
        Gaussian{1, {nan, inf, -inf}, {0.1f, nan, inf}},
        Gaussian{inf, {0.5f, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f}, {nan, 0, 0, 1}}}) {
    const QuantCodes c = q.quantise(g);
    EXPECT_LE(std::abs(c.lambda), Quantiser::kMaxCode);
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(std::abs(c.sigma[std::size_t(a)]), Quantiser::kMaxCode);
      EXPECT_LE(std::abs(c.centre[std::size_t(a)]), Quantiser::kMaxCode);
      EXPECT_LE(std::abs(c.rotation[std::size_t(a)]), Quantiser::kMaxCode);
    }
  }
}

TEST(Quantiser, TheBudgetIsFloat32SoEncoderAndDecoderAgree) {
  const Quantiser a(0.1, false), b(double(float(0.1)), false);
  EXPECT_EQ(a.budget(), b.budget());
  EXPECT_EQ(a.lambda_step(), b.lambda_step());
  EXPECT_THROW(Quantiser(0, false), std::invalid_argument);
  EXPECT_THROW(Quantiser(std::nan(""), true), std::invalid_argument);
}

// The stated fraction: max over space of |φ_q − φ| is at most ≈ b (first order; the measured
// worst ratio is printed). Sampled on a grid of 41³ points over ±4σ of each function's axes, so
// the sample sees the extremes of every term (t = 0, 1, √2).
TEST(Quantiser, QuantisingAFunctionCostsAtMostItsBudget) {
  for (bool rotated : {false, true}) {
    std::mt19937 rng(rotated ? 17 : 13);
    const double budget = 0.025;
    const Quantiser q(budget, rotated);
    double worst_ratio = 0;
    for (int i = 0; i < 150; ++i) {
      const Gaussian g = random_function(rng, rotated);
      const Gaussian s = q.snap(g);
      const Rot3 r = g.axes();
      double worst = 0;
      const int n = 40;
      for (int a = 0; a <= n; ++a)
        for (int b = 0; b <= n; ++b)
          for (int c = 0; c <= n; ++c) {
            const Vec3 local{(a - n / 2) * 8.0 / n * g.sigma[0], (b - n / 2) * 8.0 / n * g.sigma[1],
                             (c - n / 2) * 8.0 / n * g.sigma[2]};
            const Vec3 x = to_double(g.center) + r.to_world(local);
            worst = std::max(worst, std::abs(s.value(x) - g.value(x)));
          }
      worst_ratio = std::max(worst_ratio, worst / budget);
    }
    std::printf("[ measured ] %s basis: max |φ_q − φ| = %.3f·b over 150 random functions\n",
                rotated ? "oriented" : "axis", worst_ratio);
    EXPECT_LE(worst_ratio, 1.1);
    EXPECT_GT(worst_ratio, 0.2);  // the steps are not needlessly fine either
  }
}

}  // namespace
}  // namespace funcvol
