// viewer/orbit: what the mouse does to the camera — drag orbits around the look-at point, the
// wheel moves the eye towards it or away, a pan drag slides the look-at point in the image plane
// so that the point under the cursor follows the cursor. Pure camera arithmetic in pixels, so it
// is tested without a window; the window code only forwards mouse deltas.
#pragma once
#include "funcvol/render/camera.h"

namespace funcvol::viewer {

struct OrbitOptions {
  double degrees_per_pixel = 0.4;
  double zoom_per_notch = 0.9;  // distance factor per wheel notch towards the data
  double min_distance = 1e-3;   // of the initial distance: the eye never reaches the look-at point
};

class OrbitControl {
 public:
  OrbitControl(Camera home, OrbitOptions options = {});

  // Dragging right turns the data to the right (the eye goes left); dragging down tilts its top
  // towards the viewer. Elevation stays within ±89° (the orbit's pole is singular).
  void orbit(double dx_pixels, double dy_pixels);
  // Positive notches zoom in.
  void zoom(double notches);
  // Moves look_at in the camera's image plane so that a point at the look-at depth follows the
  // cursor: (dx, dy) in pixels of a viewport `height_pixels` high (dy down, as screen rows).
  void pan(double dx_pixels, double dy_pixels, int height_pixels);
  // Back to the camera it started with (key R).
  void reset() { camera_ = home_; }

  const Camera& camera() const { return camera_; }
  void set_camera(const Camera& camera);  // validated; throws Error
  const Camera& home() const { return home_; }

 private:
  Camera home_, camera_;
  OrbitOptions options_;
};

}  // namespace funcvol::viewer
