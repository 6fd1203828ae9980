#include "funcvol/codec/sequence.h"

#include <gtest/gtest.h>

#include <random>

#include "funcvol/core/error.h"

namespace funcvol {
namespace {

Sequence two_group_sequence() {
  Sequence s;
  s.info.domain.origin = {-1, 0, 2};
  s.info.domain.scale = 4;
  Frame i0;
  i0.offset = 10;
  i0.scale = 2;
  i0.functions = {{0.5f, {0.3f, 0.4f, 0.5f}, {0.1f, 0.2f, 0.1f}},
                  {-0.2f, {0.6f, 0.5f, 0.4f}, {0.05f, 0.05f, 0.3f}}};
  Frame p1;
  p1.type = FrameType::P;
  p1.mode = Mode::Residual;
  p1.offset = 11;  // a P-frame's own normalisation is not used for evaluation (Eq. 2)
  p1.scale = 3;
  p1.functions = {{0.1f, {0.5f, 0.5f, 0.5f}, {0.02f, 0.02f, 0.02f}}};
  Frame i2;
  i2.offset = -1;
  i2.scale = 1;
  i2.functions = {{1.0f, {0.5f, 0.5f, 0.5f}, {0.3f, 0.3f, 0.3f}}};
  s.frames = {i0, p1, i2};
  return s;
}

TEST(Sequence, PFrameAddsItsFunctionsToTheIFrameInTheIFramesUnits) {
  const Sequence s = two_group_sequence();
  EXPECT_EQ(s.iframe_of(1), 0u);
  EXPECT_EQ(s.iframe_of(2), 2u);
  EXPECT_EQ(s.functions_for(1).size(), 3u);
  const Vec3 world = s.info.domain.world_from_unit({0.5, 0.5, 0.5});
  const Vec3 u = s.info.domain.unit_from_world(world);
  double expected = 0;
  for (const Frame* f : {&s.frames[0], &s.frames[1]})
    for (const Gaussian& g : f->functions)
      if (g.support().contains(u)) expected += g.value(u);
  EXPECT_NEAR(s.evaluate(1, world), 10 + 2 * expected, 1e-12);
  EXPECT_NEAR(s.evaluate(2, world), -1 + 1 * s.frames[2].functions[0].value(u), 1e-12);
}

TEST(Sequence, PointAndGridEvaluationEqualBruteForce) {
  const Sequence s = two_group_sequence();
  Grid g;
  g.dims = {9, 7, 5};
  g.origin = {-1, 0, 2};
  g.spacing = {0.5, 0.6, 1.0};
  const auto grid_values = s.evaluate_grid(1, g);
  std::vector<Vec3> points;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 9; ++i) points.push_back(g.position(i, j, k));
  const auto point_values = s.evaluate(1, points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double brute = s.evaluate(1, points[i]);
    EXPECT_NEAR(point_values[i], brute, 1e-12) << i;
    EXPECT_NEAR(grid_values[i], brute, 1e-6) << i;  // grid positions in double, points in float
  }
}

TEST(Sequence, StepOutOfRangeIsAClearError) {
  const Sequence s = two_group_sequence();
  try {
    s.evaluate(3, Vec3{0, 0, 0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos);
  }
}

TEST(Domain, MapsTheBoundsIntoTheUnitCubeKeepingAspect) {
  Box3 b;
  b.expand({-2, 0, 10});
  b.expand({2, 1, 12});
  const Domain d = Domain::fit(b);
  const Vec3 hi = d.unit_from_world(b.hi);
  EXPECT_DOUBLE_EQ(hi.x, 1.0);
  EXPECT_DOUBLE_EQ(hi.y, 0.25);
  EXPECT_DOUBLE_EQ(hi.z, 0.5);
  const Vec3 back = d.world_from_unit(d.unit_from_world({1, 0.5, 11}));
  EXPECT_NEAR(back.x, 1, 1e-15);
  EXPECT_NEAR(back.z, 11, 1e-15);
}

}  // namespace
}  // namespace funcvol
