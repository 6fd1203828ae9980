// Camera: rays checked against geometry worked out by hand.
#include "funcvol/render/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "funcvol/core/error.h"

namespace funcvol {
namespace {

void expect_near(Vec3 a, Vec3 b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Camera, EyeOrbitsTheLookAtPointAtTheGivenAnglesAndDistance) {
  Camera c;
  c.look_at = {1, 2, 3};
  c.distance = 2;
  c.azimuth = 0;
  c.elevation = 0;
  expect_near(c.eye(), {3, 2, 3});  // azimuth 0: on +x, looking along −x
  c.azimuth = 90;
  expect_near(c.eye(), {1, 4, 3});
  c.elevation = 30;  // up by sin 30° · 2 = 1, in by cos 30°
  expect_near(c.eye(), {1, 2 + 2 * std::cos(std::numbers::pi / 6), 4});
}

TEST(Camera, CentrePixelRayPointsAtTheLookAtPoint) {
  Camera c;
  c.look_at = {0.2, -0.4, 0.7};
  c.azimuth = 37;
  c.elevation = -25;
  c.distance = 5;
  // Odd sizes have a pixel whose centre is the image centre.
  const Ray r = c.ray(50, 30, 101, 61);
  expect_near(r.origin, c.eye());
  expect_near(r.direction, normalized(c.look_at - c.eye()));
}

TEST(Camera, CornerRaysMakeHalfTheFieldOfViewWithForward) {
  Camera c;
  c.fov_y = 40;
  const int w = 200, h = 100;
  const CameraBasis b = c.basis();
  EXPECT_NEAR(dot(b.forward, b.right), 0, 1e-12);
  EXPECT_NEAR(dot(b.forward, b.up), 0, 1e-12);
  EXPECT_GT(dot(b.up, c.up), 0);  // the image's up is the world's up, not upside down
  // The top edge of the middle column (between pixels w/2 − 1 and w/2, top of row 0) is at
  // tan(fov/2) above the axis; pixel centres are half a pixel inside, so compare with that.
  const double half = std::tan(20 * std::numbers::pi / 180);
  const double sy = half * (1 - 1.0 / h);
  const Ray top = c.ray(w / 2, 0, w, h);
  const double sx = half * (double(w) / h) * (1.0 / w);
  expect_near(top.direction, normalized(b.forward + sy * b.up + sx * b.right));
  // Row 0 is the top of the picture, column 0 its left.
  const Ray corner = c.ray(0, 0, w, h);
  EXPECT_GT(dot(corner.direction, b.up), 0);
  EXPECT_LT(dot(corner.direction, b.right), 0);
}

TEST(Camera, FramingKeepsTheWholeBoxInViewFromAnyDirection) {
  Box3 box;
  box.expand({-1, 0, 2});
  box.expand({3, 1, 2.5});
  for (double az : {0.0, 45.0, 133.0, 270.0})
    for (double el : {-60.0, 0.0, 20.0, 80.0}) {
      const Camera c = Camera::framing(box, az, el);
      expect_near(c.look_at, box.centre());
      const CameraBasis b = c.basis();
      const double limit = std::tan(0.5 * c.fov_y * std::numbers::pi / 180);
      for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p{corner & 1 ? box.hi.x : box.lo.x, corner & 2 ? box.hi.y : box.lo.y,
                     corner & 4 ? box.hi.z : box.lo.z};
        const Vec3 v = p - c.eye();
        const double depth = dot(v, b.forward);
        ASSERT_GT(depth, 0);
        EXPECT_LT(std::abs(dot(v, b.up)) / depth, limit) << az << " " << el;
        EXPECT_LT(std::abs(dot(v, b.right)) / depth, limit) << az << " " << el;
      }
    }
}

TEST(Camera, RaysFromFramingHitTheBoxAndMissBesideIt) {
  Box3 box;
  box.expand({0, 0, 0});
  box.expand({1, 1, 1});
  const Camera c = Camera::framing(box, 30, 20);
  const auto hit = intersect(c.ray(64, 64, 129, 129), box);
  ASSERT_TRUE(hit.has_value());
  // The centre ray enters and leaves the unit box through the centre: the chord is symmetric
  // about the look-at point.
  EXPECT_NEAR(0.5 * (hit->t_near + hit->t_far), c.distance, 1e-9);
  EXPECT_FALSE(intersect(c.ray(0, 0, 129, 129), box).has_value());  // a corner sees past it
}

TEST(Camera, UpAlongXStillGivesAnOrthonormalBasis) {
  Camera c;
  c.up = {2, 0, 0};
  c.elevation = 10;
  const CameraBasis b = c.basis();
  EXPECT_NEAR(length(b.forward), 1, 1e-12);
  EXPECT_NEAR(length(b.right), 1, 1e-12);
  EXPECT_NEAR(dot(b.right, b.up), 0, 1e-12);
  EXPECT_NEAR(dot(normalized(c.eye() - c.look_at), Vec3{1, 0, 0}),
              std::sin(10 * std::numbers::pi / 180), 1e-12);
}

TEST(Camera, ValidateRejectsDegenerateSettings) {
  Camera c;
  c.distance = 0;
  EXPECT_THROW(c.validate(), Error);
  c = Camera{};
  c.elevation = 90;
  EXPECT_THROW(c.validate(), Error);
  c = Camera{};
  c.fov_y = 180;
  EXPECT_THROW(c.validate(), Error);
  c = Camera{};
  c.up = {0, 0, 0};
  EXPECT_THROW(c.validate(), Error);
  EXPECT_NO_THROW(Camera{}.validate());
}

TEST(Ray, IntersectReturnsTheChordOfAnAxisParallelRay) {
  Box3 box;
  box.expand({0, 0, 0});
  box.expand({2, 1, 1});
  const auto hit = intersect(Ray{{-1, 0.5, 0.5}, {1, 0, 0}}, box);
  ASSERT_TRUE(hit.has_value());
  EXPECT_DOUBLE_EQ(hit->t_near, 1);
  EXPECT_DOUBLE_EQ(hit->t_far, 3);
  EXPECT_FALSE(intersect(Ray{{-1, 1.5, 0.5}, {1, 0, 0}}, box).has_value());
  EXPECT_FALSE(intersect(Ray{{3, 0.5, 0.5}, {1, 0, 0}}, box).has_value());  // behind the eye
  const auto inside = intersect(Ray{{1, 0.5, 0.5}, {0, 0, -1}}, box);
  ASSERT_TRUE(inside.has_value());
  EXPECT_DOUBLE_EQ(inside->t_near, 0);
  EXPECT_DOUBLE_EQ(inside->t_far, 0.5);
}

}  // namespace
}  // namespace funcvol
