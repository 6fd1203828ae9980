// render/camera: an orbit camera in the data's world coordinates — a look-at point, an up axis,
// azimuth and elevation around it, a distance and a vertical field of view (perspective) — and
// the primary ray through each pixel. A plain value: the CPU renderer casts its rays, a GL
// renderer would build its view and projection matrices from the same numbers. No I/O, no GL.
#pragma once
#include "funcvol/core/vec3.h"
#include "funcvol/render/ray.h"

namespace funcvol {

// The camera's orthonormal frame: forward points from the eye to the look-at point, right and
// up span the image plane (up is the image's "up", perpendicular to forward).
struct CameraBasis {
  Vec3 forward, right, up;
};

struct Camera {
  Vec3 look_at{0.5, 0.5, 0.5};
  Vec3 up{0, 0, 1};       // world axis the orbit turns around (the tornado's axis is z)
  double azimuth = 30;    // degrees around `up`, from the reference axis (see basis())
  double elevation = 20;  // degrees above the plane perpendicular to `up`; |e| < 90
  double distance = 3;    // eye to look_at, in view units (Domain: world ⊙ axis_scale)
  double fov_y = 30;      // vertical field of view, degrees, in (0, 180)

  // Throws Error naming the offending field (non-finite, distance ≤ 0, |elevation| ≥ 90, ...).
  void validate() const;

  // Eye position: look_at + distance·(cos e cos a · X + cos e sin a · Y + sin e · up), where X is
  // the world axis least parallel to `up` (x for the default z-up) made perpendicular to up, and
  // Y = up × X: azimuth 0 looks along −X, azimuth 90 along −Y.
  Vec3 eye() const;
  CameraBasis basis() const;
  // The ray through the centre of pixel (px, py) of a width × height image; row 0 is the top.
  // Square pixels: the horizontal field of view follows from the aspect ratio.
  Ray ray(int px, int py, int width, int height) const;

  // A camera that looks at the centre of `box` from (azimuth, elevation) and sits far enough
  // back that the box's bounding sphere fills `fill` (0, 1] of the shorter image side: the whole
  // box is in view from any direction.
  static Camera framing(const Box3& box, double azimuth = 30, double elevation = 20,
                        double fov_y = 30, double fill = 0.9);
};

// Camera::ray for every pixel of one image, with the camera's frame worked out once (renderers
// cast a ray per pixel; the result is the same as Camera::ray).
class PixelRays {
 public:
  PixelRays(const Camera& camera, int width, int height);
  Ray operator()(int px, int py) const {
    const double sx = (2.0 * (px + 0.5) / width_ - 1.0) * half_x_;
    const double sy = (1.0 - 2.0 * (py + 0.5) / height_) * half_y_;
    return Ray{eye_, normalized(basis_.forward + sx * basis_.right + sy * basis_.up)};
  }
  const CameraBasis& basis() const { return basis_; }
  // tan(fov_x / 2) and tan(fov_y / 2): the image plane's half extent at unit distance.
  double half_x() const { return half_x_; }
  double half_y() const { return half_y_; }
  Vec3 eye() const { return eye_; }

 private:
  Vec3 eye_;
  CameraBasis basis_;
  double half_x_ = 1, half_y_ = 1;
  int width_ = 1, height_ = 1;
};

}  // namespace funcvol
