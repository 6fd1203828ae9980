// OrbitControl: pan keeps the point under the cursor under it, orbit keeps the look-at point and
// distance, zoom scales the distance and never reaches the look-at point, reset goes home.
#include "orbit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace funcvol::viewer {
namespace {

Camera home() {
  Camera c;
  c.look_at = {1, 2, 3};
  c.azimuth = 30;
  c.elevation = 20;
  c.distance = 5;
  c.fov_y = 40;
  return c;
}

// Distance from point p to the ray.
double miss(const Ray& r, Vec3 p) {
  const Vec3 d = p - r.origin;
  const double along = dot(d, r.direction);
  return length(d - along * r.direction);
}

TEST(OrbitControl, PanMovesThePointAtTheLookAtDepthWithTheCursor) {
  OrbitControl orbit(home());
  const int w = 400, h = 300;
  // The look-at point is under the image centre; after panning by (dx, dy) pixels it must be
  // under the centre + (dx, dy).
  const Vec3 before = orbit.camera().look_at;
  orbit.pan(60, -40, h);
  const Ray r = orbit.camera().ray(w / 2 + 60, h / 2 - 40, w, h);
  // Pixel centres sit half a pixel off the exact centre: allow a pixel's width at that depth.
  const double pixel = 2 * 5 * std::tan(std::numbers::pi / 9) / h;
  EXPECT_LT(miss(r, before), 1.5 * pixel);
  EXPECT_DOUBLE_EQ(orbit.camera().distance, 5);
  EXPECT_DOUBLE_EQ(orbit.camera().azimuth, 30);
}

TEST(OrbitControl, OrbitTurnsAroundTheLookAtPointAndStopsShortOfThePole) {
  OrbitControl orbit(home());
  orbit.orbit(100, 50);
  EXPECT_DOUBLE_EQ(orbit.camera().azimuth, 30 - 40);
  EXPECT_DOUBLE_EQ(orbit.camera().elevation, 40);
  EXPECT_NEAR(length(orbit.camera().eye() - orbit.camera().look_at), 5, 1e-12);
  orbit.orbit(0, 10000);
  EXPECT_DOUBLE_EQ(orbit.camera().elevation, 89);
  EXPECT_NO_THROW(orbit.camera().validate());
  orbit.orbit(0, -100000);
  EXPECT_DOUBLE_EQ(orbit.camera().elevation, -89);
  orbit.orbit(1e6, 0);  // azimuth stays a small angle, however far one drags
  EXPECT_LE(std::abs(orbit.camera().azimuth), 180);
}

TEST(OrbitControl, ZoomScalesTheDistanceAndResetRestoresTheHomeView) {
  OrbitControl orbit(home());
  orbit.zoom(2);
  EXPECT_NEAR(orbit.camera().distance, 5 * 0.81, 1e-12);
  orbit.zoom(-2);
  EXPECT_NEAR(orbit.camera().distance, 5, 1e-12);
  orbit.zoom(1e6);
  EXPECT_GT(orbit.camera().distance, 0);
  EXPECT_NO_THROW(orbit.camera().validate());
  orbit.pan(10, 10, 100);
  orbit.orbit(5, 5);
  orbit.reset();
  EXPECT_EQ(orbit.camera().look_at, home().look_at);
  EXPECT_DOUBLE_EQ(orbit.camera().distance, 5);
  EXPECT_DOUBLE_EQ(orbit.camera().elevation, 20);
}

}  // namespace
}  // namespace funcvol::viewer
