#include "funcvol/render/camera.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>

#include "funcvol/core/error.h"

namespace funcvol {

namespace {

constexpr double kDegree = std::numbers::pi / 180;

void require_finite(Vec3 v, const char* name) {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    throw Error(std::string("camera: ") + name + " is not finite");
}

// X and Y of the orbit plane (see Camera::eye()).
void orbit_axes(Vec3 up, Vec3* x, Vec3* y) {
  const Vec3 w = normalized(up);
  int k = 0;  // the world axis least parallel to up (ties: the lowest)
  for (int i = 1; i < 3; ++i)
    if (std::abs(w[i]) < std::abs(w[k])) k = i;
  Vec3 a;
  a[k] = 1;
  *x = normalized(a - dot(a, w) * w);
  *y = cross(w, *x);
}

}  // namespace

void Camera::validate() const {
  require_finite(look_at, "look-at point");
  require_finite(up, "up vector");
  if (length(up) == 0) throw Error("camera: up vector is zero");
  if (!std::isfinite(azimuth)) throw Error("camera: azimuth is not finite");
  if (!std::isfinite(elevation) || std::abs(elevation) >= 90)
    throw Error(fmt::format("camera: elevation {:g} must lie strictly between -90 and 90 degrees",
                            elevation));
  if (!std::isfinite(distance) || distance <= 0)
    throw Error(fmt::format("camera: distance {:g} must be positive", distance));
  if (!std::isfinite(fov_y) || fov_y <= 0 || fov_y >= 180)
    throw Error(fmt::format(
        "camera: field of view {:g} must lie strictly between 0 and 180 degrees", fov_y));
}

Vec3 Camera::eye() const {
  Vec3 x, y;
  orbit_axes(up, &x, &y);
  const double a = azimuth * kDegree, e = elevation * kDegree;
  const Vec3 out =
      std::cos(e) * std::cos(a) * x + std::cos(e) * std::sin(a) * y + std::sin(e) * normalized(up);
  return look_at + distance * out;
}

CameraBasis Camera::basis() const {
  CameraBasis b;
  b.forward = normalized(look_at - eye());
  // |elevation| < 90 keeps forward off the up axis, so right is well defined.
  b.right = normalized(cross(b.forward, up));
  b.up = cross(b.right, b.forward);
  return b;
}

Ray Camera::ray(int px, int py, int width, int height) const {
  return PixelRays(*this, width, height)(px, py);
}

PixelRays::PixelRays(const Camera& camera, int width, int height)
    : eye_(camera.eye()), basis_(camera.basis()), width_(width), height_(height) {
  half_y_ = std::tan(0.5 * camera.fov_y * kDegree);
  half_x_ = half_y_ * double(width) / double(height);
}

Camera Camera::framing(const Box3& box, double azimuth, double elevation, double fov_y,
                       double fill) {
  if (box.empty()) throw Error("camera: cannot frame an empty box");
  if (!(fill > 0 && fill <= 1)) throw Error("camera: fill must lie in (0, 1]");
  Camera c;
  c.look_at = box.centre();
  c.azimuth = azimuth;
  c.elevation = elevation;
  c.fov_y = fov_y;
  const double radius = 0.5 * length(box.extent());
  // The sphere's silhouette subtends asin(r/d) from the eye; make that fill·(fov/2).
  const double half = 0.5 * fov_y * kDegree * fill;
  c.distance = radius > 0 ? radius / std::sin(half) : 1.0;
  c.validate();
  return c;
}

}  // namespace funcvol
