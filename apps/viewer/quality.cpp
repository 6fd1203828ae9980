#include "quality.h"

#include <algorithm>

namespace funcvol::viewer {

namespace {

DrawSize full_size(int width, int height, int samples) { return {width, height, samples, 1, true}; }

DrawSize reduced(int width, int height, int samples, int k, int divisor, int min_samples) {
  return {std::max(1, width / k), std::max(1, height / k),
          std::max(std::min(samples, min_samples), samples / divisor), k, false};
}

// From the least reduction to the most; each step at most quarters the work, so the size picked
// is never far below what would fit.
struct Level {
  int k, divisor;
};
constexpr Level kLadder[] = {{1, 2}, {2, 2}, {3, 2},  {4, 2}, {6, 2},
                             {8, 2}, {8, 4}, {12, 4}, {16, 4}};

}  // namespace

double QualityControl::budget() const {
  const double frame = 1.0 / std::max(1.0, options_.target_fps);
  // Never less than a third of the frame: on a machine where the panels alone cost a frame, the
  // volume still gets drawn at some size.
  return std::max(frame / 3, frame - overhead_);
}

void QualityControl::record_frame(double frame_seconds, double drawing_seconds) {
  const double rest = std::max(0.0, frame_seconds - drawing_seconds);
  overhead_ = 0.8 * overhead_ + 0.2 * rest;
}

double QualityControl::predict(int width, int height, int samples, int key) const {
  const auto it = cost_.find(key);
  return it == cost_.end() ? -1.0 : it->second * width * height * samples;
}

DrawSize QualityControl::interactive_size(int width, int height, int samples, int key) const {
  const int k_max = std::max(1, options_.max_reduction);
  // Nothing measured yet: half of each side, the suggestion, until the first timing.
  if (!cost_.contains(key))
    return reduced(width, height, samples, std::min(2, k_max), 2, options_.min_samples);
  auto fits = [&](const DrawSize& d) {
    return predict(d.width, d.height, d.samples, key) <= budget();
  };
  // A fast machine (a GPU) keeps the full picture while the user drags.
  if (fits(full_size(width, height, samples))) return full_size(width, height, samples);
  DrawSize d = reduced(width, height, samples, 1, 2, options_.min_samples);
  for (const Level& level : kLadder) {
    if (level.k > k_max) break;
    d = reduced(width, height, samples, level.k, level.divisor, options_.min_samples);
    if (fits(d)) break;
  }
  return d;
}

std::optional<DrawSize> QualityControl::plan(double now, bool changed, bool interacting, int width,
                                             int height, int samples, int key) {
  if (interacting || changed) last_activity_ = now;
  if (!options_.adaptive) {
    refine_pending_ = false;
    if (changed) return full_size(width, height, samples);
    return std::nullopt;
  }
  // Every change is shown at once at a size that fits a frame, even a one-off click: a full
  // drawing would hold the window for seconds on llvmpipe.
  if (changed) {
    const DrawSize d = interactive_size(width, height, samples, key);
    refine_pending_ = !d.full;
    return d;
  }
  // A wheel notch or a click is a moment, not a state: wait out the rest period after the last
  // interaction, so that a run of wheel notches is not refined between each.
  if (refine_pending_ && !interacting && now - last_activity_ >= options_.rest_seconds) {
    refine_pending_ = false;
    return full_size(width, height, samples);
  }
  return std::nullopt;
}

void QualityControl::record(const DrawSize& size, double seconds, int key) {
  const double units = double(size.width) * size.height * size.samples;
  if (units <= 0 || !(seconds > 0)) return;
  const double c = seconds / units;
  // Smoothed, but quick to follow: the cost changes with the zoom and the transfer function.
  const auto [it, fresh] = cost_.try_emplace(key, c);
  if (!fresh) it->second = 0.5 * it->second + 0.5 * c;
}

}  // namespace funcvol::viewer
