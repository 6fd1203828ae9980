#include "playback.h"

#include <algorithm>

namespace funcvol::viewer {

std::optional<std::size_t> Playback::play(std::size_t current) {
  if (steps_ < 2) return std::nullopt;
  playing_ = true;
  owed_ = 0;
  if (!loop && current + 1 >= steps_) return std::size_t{0};
  return std::nullopt;
}

std::optional<std::size_t> Playback::advance(double seconds, std::size_t current) {
  if (!playing_ || steps_ < 2) return std::nullopt;
  window_seconds_ += seconds;
  if (window_seconds_ >= 1.0) {
    achieved_ = window_steps_ / window_seconds_;
    window_seconds_ = 0;
    window_steps_ = 0;
  }
  const double period = 1.0 / std::max(speed, 1e-3);
  owed_ += seconds;
  if (owed_ < period) return std::nullopt;
  // Keep the remainder (the speed holds when frames are not a multiple of the period), but
  // never bank more than one period: after slow frames it does not race through a backlog.
  owed_ = std::min(owed_ - period, period);
  if (current + 1 < steps_) {
    ++window_steps_;
    return current + 1;
  }
  if (loop) {
    ++window_steps_;
    return std::size_t{0};
  }
  playing_ = false;
  return std::nullopt;
}

}  // namespace funcvol::viewer
