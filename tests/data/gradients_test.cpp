#include "funcvol/data/gradients.h"

#include <gtest/gtest.h>

#include <random>

#include "funcvol/data/generators.h"

namespace funcvol {
namespace {

double linear(Vec3 p) { return 2.0 - 3.0 * p.x + 0.5 * p.y + 4.0 * p.z; }

TEST(Gradients, CentralDifferencesAreExactForALinearFieldOnAGrid) {
  Grid g;
  g.dims = {5, 6, 7};
  g.origin = {1, -2, 0.5};
  g.spacing = {0.5, 0.25, 2.0};
  Samples s;
  auto points = std::make_shared<PointSet>(PointSet::from_grid(g));
  for (const Vec3& p : points->positions) s.values.push_back(float(linear(p)));
  s.points = points;
  estimate_gradients(s);
  ASSERT_EQ(s.gradients.size(), s.values.size());
  for (const Vec3f& d : s.gradients) {  // faces use one-sided differences: also exact
    EXPECT_NEAR(d.x, -3.0, 1e-4);
    EXPECT_NEAR(d.y, 0.5, 1e-4);
    EXPECT_NEAR(d.z, 4.0, 1e-4);
  }
}

TEST(Gradients, CentralDifferencesApproximateAQuadratic) {
  // f = x², spacing h: the central difference is exact for a quadratic inside the grid.
  Grid g;
  g.dims = {11, 3, 3};
  g.spacing = {0.1, 0.1, 0.1};
  Samples s;
  auto points = std::make_shared<PointSet>(PointSet::from_grid(g));
  for (const Vec3& p : points->positions) s.values.push_back(float(p.x * p.x));
  s.points = points;
  estimate_gradients(s);
  const std::size_t c = g.index(5, 1, 1);
  EXPECT_NEAR(s.gradients[c].x, 2 * 0.5, 1e-5);
}

TEST(Gradients, LeastSquaresPlaneRecoversALinearFieldOnScatteredPoints) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  auto points = std::make_shared<PointSet>();
  for (int i = 0; i < 2000; ++i) points->positions.push_back({u(rng), u(rng), u(rng)});
  Samples s;
  for (const Vec3& p : points->positions) s.values.push_back(float(linear(p)));
  s.points = points;
  estimate_gradients(s);
  for (std::size_t i = 0; i < s.size(); i += 17) {
    EXPECT_NEAR(s.gradients[i].x, -3.0, 1e-2);
    EXPECT_NEAR(s.gradients[i].y, 0.5, 1e-2);
    EXPECT_NEAR(s.gradients[i].z, 4.0, 1e-2);
  }
}

TEST(Gradients, ScatteredGradientsDoNotDependOnThreadCount) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  auto points = std::make_shared<PointSet>();
  for (int i = 0; i < 5000; ++i) points->positions.push_back({u(rng), u(rng), u(rng)});
  Samples a;
  a.points = points;
  for (const Vec3& p : points->positions)
    a.values.push_back(float(std::sin(7 * p.x) * p.y + p.z * p.z));
  Samples b = a;
  estimate_gradients(a, {12, 1});
  estimate_gradients(b, {12, 2});
  ASSERT_EQ(a.gradients.size(), b.gradients.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.gradients[i], b.gradients[i]) << i;
}

}  // namespace
}  // namespace funcvol
