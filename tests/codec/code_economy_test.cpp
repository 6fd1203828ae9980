// Code economy (rate-distortion quantisation): after the pass every point of a tornado step is
// still under e_th by brute-force summation of the functions, every function is on its grid, the
// fitter's residual equals a recomputation, the stream is shorter than with the nearest codes,
// ν = 0 never raises Σ r², and a fit that missed e_th is left alone. The stream's prediction as
// one row (function_row / function_of_row) is function_symbols' and decodes back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "fit/unit_problem.h"
#include "funcvol/codec/code_economy.h"
#include "funcvol/codec/function_coding.h"
#include "funcvol/fit/fitter.h"

namespace funcvol {
namespace {

using test::Problem;

using test::brute_force;
using Residual = test::Errors;

bool same(const Gaussian& a, const Gaussian& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

FitOptions quantised(Basis basis) {
  FitOptions o;
  o.basis = basis;
  o.quant_budget = 0.5;
  if (basis == Basis::Oriented) o.norm = Norm::L2;
  return o;
}

class CodeEconomy : public ::testing::TestWithParam<Basis> {};

TEST_P(CodeEconomy, KeepsTheBoundOnEveryPointAndShortensTheStream) {
  const Problem p = test::tornado(20);
  const FitOptions o = quantised(GetParam());
  const Quantiser q = *o.quantiser();
  Fitter fitter(p.x, p.y, p.grad, o);
  std::vector<Gaussian> fns;
  fitter.run(fns);
  ASSERT_TRUE(fitter.converged());
  sort_for_coding(fns);
  const std::vector<Gaussian> nearest = fns;
  const Residual before = brute_force(p, nearest, o.cutoff);
  const CodeEconomyReport report = economise_codes(fns, q, fitter);
  EXPECT_EQ(report.functions, fns.size());
  EXPECT_GT(report.changed, fns.size() / 10) << report.summary();
  EXPECT_LT(report.bits_after, report.bits_before);
  ASSERT_EQ(fns.size(), nearest.size());
  for (const Gaussian& g : fns) EXPECT_TRUE(same(q.snap(g), g));
  const Residual after = brute_force(p, fns, o.cutoff);
  EXPECT_LT(after.max, o.e_th);
  EXPECT_NEAR(fitter.residual_max(), after.max, 1e-9);  // the fitter followed every move
  // Σ r² grows by at most ν·b² per bit saved (the estimates the moves were taken by).
  const double b = double(q.budget());
  EXPECT_GT(report.bits_saved, 0);
  EXPECT_LE(after.sum_sq - before.sum_sq, kEconomyRate * b * b * double(report.bits_saved) + 1e-9);
  const std::size_t plain = encode_functions(nearest, q).size();
  const std::size_t economised = encode_functions(fns, q).size();
  EXPECT_LT(double(economised), 0.97 * double(plain)) << plain << " → " << economised;
  // And the stream decodes to exactly these functions.
  const std::vector<std::uint8_t> stream = encode_functions(fns, q);
  const std::vector<Gaussian> decoded = decode_functions(stream, fns.size(), q, "test");
  ASSERT_EQ(decoded.size(), fns.size());
  for (std::size_t i = 0; i < fns.size(); ++i) EXPECT_TRUE(same(decoded[i], fns[i]));
}

TEST_P(CodeEconomy, RateZeroNeverRaisesTheSquaredResidual) {
  const Problem p = test::tornado(16);
  const FitOptions o = quantised(GetParam());
  Fitter fitter(p.x, p.y, p.grad, o);
  std::vector<Gaussian> fns;
  fitter.run(fns);
  ASSERT_TRUE(fitter.converged());
  sort_for_coding(fns);
  const Residual before = brute_force(p, fns, o.cutoff);
  (void)economise_codes(fns, *o.quantiser(), fitter, 0);
  const Residual after = brute_force(p, fns, o.cutoff);
  EXPECT_LT(after.max, o.e_th);
  EXPECT_LE(after.sum_sq, before.sum_sq * (1 + 1e-12));
}

TEST_P(CodeEconomy, AFitThatMissedTheBoundIsLeftAlone) {
  const Problem p = test::tornado(16);
  FitOptions o = quantised(GetParam());
  o.max_functions = 5;
  Fitter fitter(p.x, p.y, p.grad, o);
  std::vector<Gaussian> fns;
  fitter.run(fns);
  ASSERT_FALSE(fitter.converged());
  const std::vector<Gaussian> kept = fns;
  const CodeEconomyReport report = economise_codes(fns, *o.quantiser(), fitter);
  EXPECT_EQ(report.changed, 0u);
  for (std::size_t i = 0; i < fns.size(); ++i) EXPECT_TRUE(same(fns[i], kept[i]));
}

INSTANTIATE_TEST_SUITE_P(Bases, CodeEconomy, ::testing::Values(Basis::Axis, Basis::Oriented));

TEST(CodeEconomy, EstimatedBitsFollowTheIntegerCode) {
  // 0: one decision; v ≠ 0 of bit length n: zero flag, sign, n length decisions, n − 1 bits.
  EXPECT_EQ(estimated_bits(0), 1);
  EXPECT_EQ(estimated_bits(1), 3);
  EXPECT_EQ(estimated_bits(-1), 3);
  EXPECT_EQ(estimated_bits(2), 5);
  EXPECT_EQ(estimated_bits(-3), 5);
  EXPECT_EQ(estimated_bits(255), 17);
  EXPECT_EQ(estimated_bits(-256), 19);
}

TEST(FunctionStream, OneRowIsFunctionSymbolsRowAndDecodesBack) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (const QuantRules rules :
       {QuantRules{false, RotatedSteps::Principal}, QuantRules{true, RotatedSteps::Legacy},
        QuantRules{true, RotatedSteps::Principal}}) {
    const bool rotated = rules.rotated;
    const Quantiser q(0.004f, rules);
    std::vector<Gaussian> fns;
    for (int i = 0; i < 200; ++i) {
      Gaussian g;
      g.weight = float((u(rng) < 0.5 ? -1 : 1) * (0.02 + u(rng)));
      for (int a = 0; a < 3; ++a) {
        g.center[a] = float(u(rng));
        g.sigma[a] = float(0.005 + 0.3 * u(rng));
      }
      if (rotated) {
        const double w = u(rng), x = u(rng) - 0.5, y = u(rng) - 0.5, z = u(rng) - 0.5;
        const double n = std::sqrt(w * w + x * x + y * y + z * z);
        g.rotation = {float(w / n), float(x / n), float(y / n), float(z / n)};
      }
      fns.push_back(q.snap(g));
    }
    const std::vector<SymbolRow> rows = function_symbols(fns, q);
    for (std::size_t i = 0; i < fns.size(); ++i) {
      const Gaussian* prev = i > 0 ? &fns[i - 1] : nullptr;
      EXPECT_EQ(function_row(prev, fns[i], q), rows[i]);
      EXPECT_TRUE(same(function_of_row(prev, rows[i], q), fns[i])) << i;
    }
  }
}

}  // namespace
}  // namespace funcvol
