#include "funcvol/spatial/function_grid.h"

#include <gtest/gtest.h>

#include <random>

namespace funcvol {
namespace {

TEST(FunctionGrid, EqualsBruteForceTruncatedSumOnRandomPoints) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0, 1), s(0.01f, 0.2f), w(-1, 1);
  std::vector<Gaussian> gs;
  for (int i = 0; i < 300; ++i) gs.push_back({w(rng), {u(rng), u(rng), u(rng)}, {s(rng), s(rng), s(rng)}});
  const FunctionGrid grid(gs, 1e-3);
  EXPECT_GE(grid.stored(), gs.size() / 2);
  std::uniform_real_distribution<double> p(-0.2, 1.2);
  for (int i = 0; i < 5000; ++i) {
    const Vec3 x{p(rng), p(rng), p(rng)};
    EXPECT_EQ(grid.evaluate(x), evaluate_sum(gs, x, 1e-3)) << i;  // same order: bit-identical
  }
}

}  // namespace
}  // namespace funcvol
