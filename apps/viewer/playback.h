// viewer/playback: the clock behind play/pause — which step to show next, at a speed in steps per
// second. It advances at most one step per displayed frame: playing forward one step at a time is
// what lets the P-frame cache be extended instead of rebuilt (paper §4.3), so when rendering is
// slower than the requested speed, playback slows down rather than skipping steps. No window.
#pragma once
#include <cstddef>
#include <optional>

namespace funcvol::viewer {

class Playback {
 public:
  explicit Playback(std::size_t steps) : steps_(steps) {}

  bool playing() const { return playing_; }
  // Starts playing; returns 0 when `current` is the last step and it does not loop (play at the
  // end starts over, which is what a user pressing play there wants).
  std::optional<std::size_t> play(std::size_t current);
  void pause() { playing_ = false; }
  bool loop = true;
  double speed = 10;  // steps per second; the panel keeps it in (0, 120]

  // `seconds` since the last call; returns the step to show now, if it changes. At the last step
  // it wraps to 0 when looping, else it pauses there.
  std::optional<std::size_t> advance(double seconds, std::size_t current);
  // Steps actually shown per second of playing, over the last second or so (for the panel).
  double achieved_speed() const { return achieved_; }

 private:
  std::size_t steps_;
  bool playing_ = false;
  double owed_ = 0;  // seconds of playing not yet turned into a step
  double window_seconds_ = 0;
  int window_steps_ = 0;
  double achieved_ = 0;
};

}  // namespace funcvol::viewer
