// core/quantiser against its own statement: every code round-trips within half a step, snapping is
// idempotent (what the container writes is what it reads), and quantising a whole function moves
// it by at most about the budget b anywhere — measured here on random functions against a dense
// brute-force evaluation, since the bound is first order.
#include "funcvol/core/quantiser.h"

#include <gtest/gtest.h>

#include <algorithm>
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

// The three rule sets: the axis basis (alike in every version), the oriented basis in versions
// 3–7 and in version 8 (rotation steps from the eigenvalue bound, μ on the function's own axes).
struct Rules {
  const char* name;
  QuantRules rules;
  unsigned seed;
};
const Rules kRules[] = {{"axis", {false, RotatedSteps::Principal}, 3},
                        {"oriented, versions 3-7", {true, RotatedSteps::Legacy}, 7},
                        {"oriented, version 8", {true, RotatedSteps::Principal}, 9}};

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

// max |h(x) − g(x)| over 41³ points spanning ±4σ of g's own axes: the sample sees the extremes
// of every first-order term (t = 0, 1, √2).
double max_difference(const Gaussian& g, const Gaussian& h) {
  const Rot3 r = g.axes();
  double worst = 0;
  const int n = 40;
  for (int a = 0; a <= n; ++a)
    for (int b = 0; b <= n; ++b)
      for (int c = 0; c <= n; ++c) {
        const Vec3 local{(a - n / 2) * 8.0 / n * g.sigma[0], (b - n / 2) * 8.0 / n * g.sigma[1],
                         (c - n / 2) * 8.0 / n * g.sigma[2]};
        const Vec3 x = to_double(g.center) + r.to_world(local);
        worst = std::max(worst, std::abs(h.value(x) - g.value(x)));
      }
  return worst;
}

TEST(Quantiser, EveryParameterIsWithinHalfItsStep) {
  for (const Rules& rules : kRules) {
    SCOPED_TRACE(rules.name);
    const bool rotated = rules.rules.rotated;
    std::mt19937 rng(rules.seed);
    const Quantiser q(0.5 * 0.05, rules.rules);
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
      // μ's codes lie on the world axes, or (version 8, rotated) on the function's own.
      const Vec3 moved = to_double(s.center) - to_double(g.center);
      const bool own = rules.rules.steps == RotatedSteps::Principal && !s.axis_aligned();
      const Vec3 along = own ? s.axes().to_local(moved) : moved;
      for (int a = 0; a < 3; ++a)
        EXPECT_LE(std::abs(along[a]), 0.5 * q.centre_step(lambda, s.sigma, a) * (1 + 1e-4) + 1e-7);
      if (rotated) {  // ε ≤ ‖δr‖ ≤ (√3/2)·Δ_r
        EXPECT_LE(angle_between(s.rotation, g.rotation),
                  0.5 * std::sqrt(3.0) * q.rotation_step(lambda, s.sigma) * (1 + 1e-3) + 1e-6);
      }
    }
  }
}

TEST(Quantiser, SnappingTwiceChangesNothing) {
  for (const Rules& rules : kRules) {
    SCOPED_TRACE(rules.name);
    const bool rotated = rules.rules.rotated;
    std::mt19937 rng(rules.seed + 100);
    for (double budget : {1e-4, 0.025, 0.5}) {
      const Quantiser q(budget, rules.rules);
      for (int i = 0; i < 3000; ++i) {
        const Gaussian s = q.snap(random_function(rng, rotated));
        ASSERT_TRUE(same_bits(q.snap(s), s)) << "budget " << budget << " function " << i;
        EXPECT_EQ(q.quantise(s), q.quantise(q.snap(s)));
      }
    }
  }
}

// Far out and wide (an encoder's clamps at work: μ beyond [−4, 4], σ up to 10): snapping is still
// idempotent, and the decoded centre stays inside what a decoder accepts (|μ_a| ≤ 8).
TEST(Quantiser, FarAndWideFunctionsSnapOnce) {
  for (const Rules& rules : kRules) {
    SCOPED_TRACE(rules.name);
    std::mt19937 rng(rules.seed + 200);
    std::uniform_real_distribution<double> u(0, 1);
    const Quantiser q(0.025, rules.rules);
    for (int i = 0; i < 3000; ++i) {
      Gaussian g = random_function(rng, rules.rules.rotated);
      for (int a = 0; a < 3; ++a) {
        g.center[a] = float(-6 + 12 * u(rng));
        g.sigma[a] = float(std::exp(std::log(0.01) + u(rng) * std::log(1000.0)));  // … 10
      }
      const Gaussian s = q.snap(g);
      ASSERT_TRUE(same_bits(q.snap(s), s)) << "function " << i;
      for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(s.center[a]), 8.f);
    }
  }
}

// Version 8's rotation bound against brute force: turning a function by a small ε about any axis
// changes it by at most |λ|·ε·(2/√3)(ρ − 1/ρ)/e anywhere (max_difference, as a ratio to the
// bound, printed; version 3's (ρ² − 1)/e is looser by ≈ ρ·√3/2).
TEST(Quantiser, Version8RotationBoundHoldsAgainstBruteForce) {
  std::mt19937 rng(31);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0, legacy_slack = 1e300;
  for (int i = 0; i < 60; ++i) {
    Gaussian g = random_function(rng, true);
    g.weight = 1;
    const double lo = std::min({g.sigma.x, g.sigma.y, g.sigma.z});
    const double hi = std::max({g.sigma.x, g.sigma.y, g.sigma.z});
    const double rho = hi / lo;
    if (rho < 1.2) continue;
    // q·δq, δq a turn by ε about a random unit axis (body frame: the bound holds for any axis).
    const double eps = 1e-5;
    double axis[3] = {n(rng), n(rng), n(rng)};
    const double len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const double c = std::cos(eps / 2), sn = std::sin(eps / 2) / len;
    const double dw = c, dx = axis[0] * sn, dy = axis[1] * sn, dz = axis[2] * sn;
    const Quatf q = g.rotation;
    Gaussian turned = g;
    turned.rotation = {float(q.w * dw - q.x * dx - q.y * dy - q.z * dz),
                       float(q.w * dx + q.x * dw + q.y * dz - q.z * dy),
                       float(q.w * dy - q.x * dz + q.y * dw + q.z * dx),
                       float(q.w * dz + q.x * dy - q.y * dx + q.z * dw)};
    const double angle = angle_between(g.rotation, turned.rotation);  // after float rounding
    if (!(angle > 0)) continue;
    const double change = max_difference(g, turned);
    const double e = 2.718281828459045;
    const double bound = angle * (2 / std::sqrt(3.0)) * (rho - 1 / rho) / e;
    worst = std::max(worst, change / bound);
    legacy_slack = std::min(legacy_slack, angle * (rho * rho - 1) / e / bound);
  }
  std::printf("[ measured ] turned functions: max |δφ| = %.3f of the version-8 bound\n", worst);
  EXPECT_LE(worst, 1.02);          // first order: ε = 1e-5 leaves ~1e-5 relative
  EXPECT_GT(worst, 0.5);           // and it is not loose
  EXPECT_GE(legacy_slack, 0.999);  // version 3's bound is never the tighter one for ρ ≥ 1.2
}

// A function's codes decoded as docs/FORMAT.md says, without core/quantiser: "Quantisation" for
// the axis basis and for the oriented basis of versions 3–7 (rotation step from ρ² − 1, μ on the
// world axes at σ_min), "Version 8" for the oriented basis since (the bound (2/√3)(ρ − 1/ρ) where
// it is the smaller, μ on the function's own axes at σ_a).
Gaussian decode_by_hand(const QuantCodes& c, float budget, QuantRules rules) {
  const bool v8 = rules.rotated && rules.steps == RotatedSteps::Principal;
  const double e = 2.718281828459045, sqrt3 = std::sqrt(3.0);
  const double s = double(budget) / (rules.rotated ? 10 : 7), dl = 2 * s;
  Gaussian g;
  g.weight = float(double(c.lambda) * dl);
  const double l = double(std::abs(c.lambda)) * dl;
  const double ds = std::clamp(3 * e * s / l, 1.0 / 65536, 0.25);
  for (int a = 0; a < 3; ++a) g.sigma[a] = float(std::exp(double(c.sigma[std::size_t(a)]) * ds));
  const double lo = std::min({g.sigma.x, g.sigma.y, g.sigma.z});
  const double hi = std::max({g.sigma.x, g.sigma.y, g.sigma.z});
  const double rho = hi / lo;
  const double gr = v8 ? std::min(rho * rho - 1, 2 / sqrt3 * (rho - 1 / rho)) : rho * rho - 1;
  const double dr = gr > 0 ? std::clamp(6 * e * s / (sqrt3 * l * gr), 1.0 / 65536, 0.25) : 0.25;
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (rules.rotated && (c.rotation[0] || c.rotation[1] || c.rotation[2])) {
    const double r[3] = {double(c.rotation[0]) * dr, double(c.rotation[1]) * dr,
                         double(c.rotation[2]) * dr};
    const double theta = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double k = std::sin(0.5 * theta) / theta;
    g.rotation = {float(std::cos(0.5 * theta)), float(r[0] * k), float(r[1] * k), float(r[2] * k)};
    double w = g.rotation.w, x = g.rotation.x, y = g.rotation.y, z = g.rotation.z;
    const double n = std::sqrt(w * w + x * x + y * y + z * z);
    w /= n, x /= n, y /= n, z /= n;
    const double r3[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                             {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                             {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    if (v8) std::copy(&r3[0][0], &r3[0][0] + 9, &m[0][0]);  // else μ stays on the world axes
  }
  const double cm = std::min(1.0, 6 * std::sqrt(e) * s / (sqrt3 * l));
  double u[3];
  for (int a = 0; a < 3; ++a) {
    const double sigma = rules.rotated && !v8 ? lo : double(g.sigma[a]);  // σ′_a
    u[a] = double(c.centre[std::size_t(a)]) * std::max(cm * sigma, 1.0 / 1048576);
  }
  for (int a = 0; a < 3; ++a) g.center[a] = float(m[a][0] * u[0] + m[a][1] * u[1] + m[a][2] * u[2]);
  return g;
}

TEST(Quantiser, EveryRuleSetDecodesAsTheFormatPageSays) {
  for (const Rules& rules : kRules) {
    std::mt19937 rng(rules.seed + 20);
    const Quantiser q(0.025, rules.rules);
    int rotated = 0, decoded = 0;
    for (int i = 0; i < 3000; ++i) {
      const Gaussian g = random_function(rng, rules.rules.rotated && i % 4 != 0);  // some aligned
      const QuantCodes c = q.quantise(g);
      if (c.lambda == 0) continue;
      ++decoded;
      rotated += !q.dequantise(c).axis_aligned();
      ASSERT_TRUE(same_bits(decode_by_hand(c, q.budget(), rules.rules), q.dequantise(c)))
          << rules.name << ", function " << i;
    }
    EXPECT_GT(decoded, 2500) << rules.name;
    if (rules.rules.rotated)
      EXPECT_GT(rotated, 1500) << rules.name;
    else
      EXPECT_EQ(rotated, 0) << rules.name;
  }
}

TEST(Quantiser, AFunctionUnderHalfALambdaStepVanishes) {
  const Quantiser q(0.01, {});
  const Gaussian tiny{float(0.49 * q.lambda_step()), {0.5f, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f}};
  EXPECT_EQ(q.quantise(tiny).lambda, 0);
  EXPECT_EQ(q.snap(tiny).weight, 0.f);
  EXPECT_TRUE(q.snap(tiny).support(1e-3).empty());
}

TEST(Quantiser, NonFiniteParametersCodeToBoundedValues) {
  // A diverged LM fit may hand NaN or ∞ to snap before the fitter discards it: no undefined
  // conversion, and the codes stay within what a decoder accepts.
  const Quantiser q(0.025, {true, RotatedSteps::Principal});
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
  const Quantiser a(0.1, {}), b(double(float(0.1)), {});
  EXPECT_EQ(a.budget(), b.budget());
  EXPECT_EQ(a.lambda_step(), b.lambda_step());
  EXPECT_THROW(Quantiser(0, {}), std::invalid_argument);
  EXPECT_THROW(Quantiser(std::nan(""), {true, RotatedSteps::Principal}), std::invalid_argument);
}

// The stated fraction: max over space of |φ_q − φ| is at most ≈ b (first order; the measured
// worst ratio is printed), sampled by max_difference.
TEST(Quantiser, QuantisingAFunctionCostsAtMostItsBudget) {
  for (const Rules& rules : kRules) {
    const bool rotated = rules.rules.rotated;
    std::mt19937 rng(rules.seed + 10);
    const double budget = 0.025;
    const Quantiser q(budget, rules.rules);
    double worst_ratio = 0;
    for (int i = 0; i < 150; ++i) {
      const Gaussian g = random_function(rng, rotated);
      worst_ratio = std::max(worst_ratio, max_difference(g, q.snap(g)) / budget);
    }
    std::printf("[ measured ] %s: max |φ_q − φ| = %.3f·b over 150 random functions\n", rules.name,
                worst_ratio);
    EXPECT_LE(worst_ratio, 1.1);
    EXPECT_GT(worst_ratio, 0.2);  // the steps are not needlessly fine either
  }
}

}  // namespace
}  // namespace funcvol
