#include "quality.h"

#include <algorithm>

namespace funcvol::viewer {

namespace {

DrawSize full_size(int width, int height, int samples) {
  return {width, height, samples, 1, true};
}

DrawSize reduced(int width, int height, int samples, int k, int min_samples) {
  return {std::max(1, width / k), std::max(1, height / k),
          std::max(std::min(samples, min_samples), samples / 2), k, false};
}

}  // namespace

double QualityControl::predict(int width, int height, int samples, int key) const {
  const auto it = cost_.find(key);
  return it == cost_.end() ? -1.0 : it->second * width * height * samples;
}

DrawSize QualityControl::interactive_size(int width, int height, int samples, int key) const {
  const int k_max = std::max(1, options_.max_reduction);
  // Nothing measured yet: half of each side, the suggestion, until the first timing.
  if (!cost_.contains(key))
    return reduced(width, height, samples, std::min(2, k_max), options_.min_samples);
  const double budget = 1.0 / std::max(1.0, options_.target_fps);
  auto predicted = [&](const DrawSize& d) { return predict(d.width, d.height, d.samples, key); };
  // A fast machine (a GPU) keeps the full picture while the user drags.
  if (predicted(full_size(width, height, samples)) <= budget) return full_size(width, height, samples);
  for (int k = 1; k < k_max; ++k) {
    const DrawSize d = reduced(width, height, samples, k, options_.min_samples);
    if (predicted(d) <= budget) return d;
  }
  return reduced(width, height, samples, k_max, options_.min_samples);
}

std::optional<DrawSize> QualityControl::plan(double now, bool changed, bool interacting,
                                             int width, int height, int samples, int key) {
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
