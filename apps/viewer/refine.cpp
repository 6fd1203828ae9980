#include "refine.h"

#include <algorithm>
#include <chrono>

#include "funcvol/render/gl/gl_api.h"

namespace funcvol::viewer {

void BandedRefine::start(const RenderOptions& options, double seconds_per_row) {
  options_ = options;
  height_ = options.height;
  done_ = 0;
  total_ = 0;
  seconds_per_row_ = seconds_per_row;
  band_ = 8;
  active_ = height_ > 0;
}

bool BandedRefine::step(gl::GlRenderer& renderer, const Scene& scene, double budget,
                        double* seconds, int* rows) {
  if (!active_) return false;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  int drawn = 0;
  glEnable(GL_SCISSOR_TEST);
  while (done_ < height_) {
    // Rows that fit what is left of the budget, from the measured cost per row.
    if (seconds_per_row_ > 0)
      band_ = std::clamp(int((budget - elapsed()) / seconds_per_row_), 2, height_);
    const int band = std::min(band_, height_ - done_);
    glScissor(0, done_, options_.width, band);
    gl::GlRenderStats stats;
    renderer.draw(scene, options_, &stats);
    const double per_row = stats.seconds / band;
    seconds_per_row_ = seconds_per_row_ > 0 ? 0.5 * seconds_per_row_ + 0.5 * per_row : per_row;
    done_ += band;
    drawn += band;
    if (elapsed() + seconds_per_row_ * 2 > budget) break;
  }
  glDisable(GL_SCISSOR_TEST);
  const double spent = elapsed();
  total_ += spent;
  if (seconds) *seconds = spent;
  if (rows) *rows = drawn;
  if (done_ < height_) return false;
  active_ = false;
  return true;
}

}  // namespace funcvol::viewer
