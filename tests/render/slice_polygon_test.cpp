// slice_polygon: the cross-section of a box by a view-aligned plane, against an independent
// point test — random points of the plane are inside the polygon exactly when they are inside
// the box — plus the axis-aligned case counted by hand and planes that miss.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "funcvol/render/ray.h"
#include "funcvol/render/slice_polygon.h"

using namespace funcvol;

namespace {

Vec3 normalised(Vec3 a) { return (1.0 / length(a)) * a; }

// Inside the convex polygon (vertices ordered counter-clockwise in (right, up)), with a tolerance.
bool inside_polygon(const std::vector<Vec3>& poly, Vec3 p, Vec3 right, Vec3 up, double tol) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec3 a = poly[i], b = poly[(i + 1) % poly.size()];
    const double ax = dot(b - a, right), ay = dot(b - a, up);
    const double px = dot(p - a, right), py = dot(p - a, up);
    if (ax * py - ay * px < -tol) return false;
  }
  return true;
}

}  // namespace

TEST(SlicePolygon, AxisAlignedViewCutsTheBoxFace) {
  Box3 box;
  box.lo = {0, 0, 0};
  box.hi = {2, 1, 3};
  const Vec3 eye{1, 0.5, -5}, forward{0, 0, 1}, right{1, 0, 0}, up{0, 1, 0};
  const auto poly = slice_polygon(box, eye, forward, right, up, 6.5);  // the plane z = 1.5
  ASSERT_EQ(poly.size(), 4u);
  for (const Vec3& p : poly) {
    EXPECT_DOUBLE_EQ(p.z, 1.5);
    EXPECT_TRUE(p.x == 0 || p.x == 2);
    EXPECT_TRUE(p.y == 0 || p.y == 1);
  }
  EXPECT_TRUE(slice_polygon(box, eye, forward, right, up, 4.9).empty());  // before the box
  EXPECT_TRUE(slice_polygon(box, eye, forward, right, up, 8.1).empty());  // behind it
}

TEST(SlicePolygon, RandomPlanesHoldExactlyThePointsInsideTheBox) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Box3 box;
  box.lo = {0.1, -0.2, 0.3};
  box.hi = {1.1, 0.5, 0.9};
  int polygons = 0, six = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 forward = normalised({u(rng), u(rng), u(rng)});
    const Vec3 right = normalised(cross(forward, Vec3{0.3, 1, -0.2}));
    const Vec3 up = cross(right, forward);
    const Vec3 eye = box.centre() - 3.0 * forward;
    const double depth = 3.0 + 0.8 * u(rng);
    const auto poly = slice_polygon(box, eye, forward, right, up, depth);
    if (poly.empty()) continue;
    ++polygons;
    six += poly.size() == 6;
    ASSERT_GE(poly.size(), 3u);
    ASSERT_LE(poly.size(), 6u);
    for (const Vec3& p : poly) EXPECT_NEAR(dot(p - eye, forward), depth, 1e-12);
    // Orientation: make it counter-clockwise in (right, up) for the test.
    std::vector<Vec3> ccw = poly;
    double area = 0;  // signed, in (right, up) coordinates
    for (std::size_t i = 0; i < ccw.size(); ++i) {
      const Vec3 a = ccw[i], b = ccw[(i + 1) % ccw.size()];
      area += dot(a, right) * dot(b, up) - dot(b, right) * dot(a, up);
    }
    if (area < 0) std::reverse(ccw.begin(), ccw.end());
    const Vec3 centre = eye + depth * forward;
    for (int k = 0; k < 200; ++k) {
      const Vec3 p = centre + (1.5 * u(rng)) * right + (1.5 * u(rng)) * up;
      // Points within 1e-9 of the boundary may go either way.
      Box3 inner = box, outer = box;
      for (int a = 0; a < 3; ++a) {
        inner.lo[a] += 1e-9, inner.hi[a] -= 1e-9;
        outer.lo[a] -= 1e-9, outer.hi[a] += 1e-9;
      }
      if (inner.contains(p)) {
        EXPECT_TRUE(inside_polygon(ccw, p, right, up, 1e-12));
      }
      if (!outer.contains(p)) {
        EXPECT_FALSE(inside_polygon(ccw, p, right, up, -1e-12));
      }
    }
  }
  EXPECT_GT(polygons, 100);
  EXPECT_GT(six, 0);  // some planes cut all six faces
}
