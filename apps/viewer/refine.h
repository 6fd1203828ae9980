// viewer/refine: the full-quality drawing after an interaction, spread over frames in horizontal
// bands. A full picture takes seconds on llvmpipe; drawn at once it would freeze the window that
// long, and a user who grabs the view again would wait for it. Each band is the renderer's draw()
// inside a scissor box: GL clips the proxy geometry and the clears to it, and every pixel
// depends only on its own ray, so the bands add up to exactly the picture one draw() makes
// (tests/viewer/refine_test.cpp checks this). GlRenderer::draw never touches the scissor state;
// if it ever does, that test fails. Needs the GL context current.
#pragma once
#include "funcvol/render/gl/gl_renderer.h"

namespace funcvol::viewer {

class BandedRefine {
 public:
  // Begins a drawing of options.width × options.height; `seconds_per_row` is the predicted cost
  // of one row (< 0: unknown), which sizes the first band.
  void start(const RenderOptions& options, double seconds_per_row);
  bool active() const { return active_; }
  void cancel() { active_ = false; }
  // Draws bands for about `budget` seconds (at least one band) and returns true when the picture
  // is complete. `seconds` gets the time spent in this call, `rows` the rows drawn.
  bool step(gl::GlRenderer& renderer, const Scene& scene, double budget, double* seconds = nullptr,
            int* rows = nullptr);
  double progress() const { return height_ > 0 ? double(done_) / height_ : 0.0; }
  // Seconds all bands of the last complete picture took together.
  double total_seconds() const { return total_; }

 private:
  RenderOptions options_;
  int height_ = 0, done_ = 0;  // rows drawn so far, from the bottom (GL's row order)
  int band_ = 8;
  double seconds_per_row_ = -1;
  double total_ = 0;
  bool active_ = false;
};

}  // namespace funcvol::viewer
