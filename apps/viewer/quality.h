// viewer/quality: how big to draw, so that the viewer stays interactive on a software rasteriser
// (issue #6: ≥ 15 fps on llvmpipe without a GPU). While the user drags, zooms, moves a slider or
// plays, the volume is drawn at a reduced size (every side divided by k) with half the samples
// (a quarter at the smallest sizes), the largest such size that the measured cost of earlier
// drawings says fits the frame budget; once the
// view has rested for a moment it is drawn once at full size and samples (refine.h spreads that
// drawing over frames), and then not again until something changes (an idle viewer costs no CPU,
// which matters on a shared machine). The cost per pixel·sample is kept per kind of drawing —
// the caller's key, e.g. I- or P-frame and method: an I-frame evaluates hundreds of functions per
// sample where a P-frame over the cache evaluates a few, and playback alternates between them.
// Pure arithmetic over times the caller measures; no window, no GL.
#pragma once
#include <map>
#include <optional>

namespace funcvol::viewer {

struct QualityOptions {
  bool adaptive = true;       // off: every drawing at full size and samples
  double target_fps = 20;     // interactive frames aim here, above the 15 for headroom
  double rest_seconds = 0.2;  // no interaction for this long: refine
  int max_reduction = 16;     // the smallest interactive picture is 1/16 of each side
  int min_samples = 16;       // reduced samples never go below this
};

struct DrawSize {
  int width = 0, height = 0, samples = 0;
  int reduction = 1;  // each side divided by this
  bool full = true;   // full size and samples: what a screenshot gets
};

class QualityControl {
 public:
  explicit QualityControl(QualityOptions options = {}) : options_(options) {}

  // Called once per displayed frame at time `now` (seconds): `changed` says the picture must be
  // redrawn (view, step, transfer function, options or window size changed); `interacting` that
  // the user is in the middle of something (a drag, a held slider, playback). Returns what to
  // draw, or nothing when the last drawing still stands: a change gets the interactive size at
  // once (full when that fits a frame), and a reduced picture its full refinement once nothing
  // has happened for rest_seconds.
  std::optional<DrawSize> plan(double now, bool changed, bool interacting, int width, int height,
                               int samples, int key = 0);
  // The seconds the drawing `size` of kind `key` took: feeds the cost model (seconds per
  // pixel·sample).
  void record(const DrawSize& size, double seconds, int key = 0);
  // A frame's work (events, panels, presenting) besides `drawing` seconds of volume drawing: the
  // volume gets what is left of the frame budget.
  void record_frame(double frame_seconds, double drawing_seconds);
  // Seconds a drawing may take while interacting: 1 / target_fps less the rest of a frame.
  double budget() const;

  QualityOptions& options() { return options_; }
  const QualityOptions& options() const { return options_; }
  // The reduced size plan() would pick now for a full size of width × height × samples.
  DrawSize interactive_size(int width, int height, int samples, int key = 0) const;
  bool refine_pending() const { return refine_pending_; }
  // The picture is full already (a screenshot drew it): no refinement is owed.
  void settle() { refine_pending_ = false; }
  // Predicted seconds for width × height × samples of kind `key`; < 0 before any measurement.
  double predict(int width, int height, int samples, int key = 0) const;

 private:
  QualityOptions options_;
  std::map<int, double> cost_;  // seconds per pixel·sample, smoothed, per key
  double overhead_ = 0;         // seconds of a frame besides the drawing, smoothed
  double last_activity_ = -1e300;
  bool refine_pending_ = false;
};

}  // namespace funcvol::viewer
