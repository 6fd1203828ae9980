#include "orbit.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace funcvol::viewer {

OrbitControl::OrbitControl(Camera home, OrbitOptions options)
    : home_(home), camera_(home), options_(options) {
  home_.validate();
}

void OrbitControl::orbit(double dx, double dy) {
  camera_.azimuth = std::remainder(camera_.azimuth - options_.degrees_per_pixel * dx, 360.0);
  camera_.elevation = std::clamp(camera_.elevation + options_.degrees_per_pixel * dy, -89.0, 89.0);
}

void OrbitControl::zoom(double notches) {
  const double floor = options_.min_distance * home_.distance;
  camera_.distance = std::max(floor, camera_.distance * std::pow(options_.zoom_per_notch, notches));
}

void OrbitControl::pan(double dx, double dy, int height_pixels) {
  // World units per pixel at the look-at depth: the image plane at distance d is
  // 2·d·tan(fov_y / 2) high.
  const double per_pixel = 2 * camera_.distance *
                           std::tan(camera_.fov_y * std::numbers::pi / 360.0) /
                           std::max(1, height_pixels);
  const CameraBasis b = camera_.basis();
  // The data moves with the cursor, so the look-at point moves against it (rows grow downwards).
  camera_.look_at = camera_.look_at + (-dx * per_pixel) * b.right + (dy * per_pixel) * b.up;
}

void OrbitControl::set_camera(const Camera& camera) {
  camera.validate();
  camera_ = camera;
}

}  // namespace funcvol::viewer
