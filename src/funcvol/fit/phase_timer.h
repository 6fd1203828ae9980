// fit/phase_timer: adds the wall seconds of its lifetime to a counter (the fitter's per-phase
// figures in FitProfile, for benchmarks). A null counter times nothing (no profile asked for).
#pragma once
#include <chrono>

namespace funcvol {

class PhaseTimer {
 public:
  explicit PhaseTimer(double* total) : total_(total) {
    if (total_) t0_ = std::chrono::steady_clock::now();
  }
  ~PhaseTimer() {
    if (total_)
      *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double* total_;
  std::chrono::steady_clock::time_point t0_;
};

// The counter `field` of `profile`, or null without a profile (for PhaseTimer).
template <class Profile>
double* phase_slot(Profile* profile, double Profile::*field) {
  return profile ? &(profile->*field) : nullptr;
}

}  // namespace funcvol
