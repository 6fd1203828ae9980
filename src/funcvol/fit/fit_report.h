// fit/fit_report: what a Fitter run returns. FitReport holds the results (what a frame message
// carries: status, counts, e_max, seconds); FitProfile the work counters and seconds by phase that
// only benchmarks read, filled only when the caller hands one to Fitter::run.
#pragma once
#include <cstdint>
#include <string>

namespace funcvol {

enum class FitStatus { Converged, FunctionCap };

struct FitReport {
  // The first eight fields are a frame message's (codec/frame_message.cpp), in this order.
  FitStatus status = FitStatus::Converged;
  std::uint32_t functions = 0;     // inserted by this run
  std::uint32_t spikes = 0;        // of which one-point functions (LM could not reduce the peak)
  std::uint32_t joint_fits = 0;    // joint refinements that lowered the cost
  std::uint64_t joint_points = 0;  // points seen by all joint refinements together
  std::uint32_t pruned = 0;        // removed again by the pruning pass (not counted in functions)
  double residual_max = 0;         // max |r| after the run (normalised)
  double seconds = 0;
  std::string brief() const;
};

// Work counters and seconds by phase, for benchmarks (not part of a frame message).
struct FitProfile {
  std::uint64_t lm_fits = 0;        // single-function LM runs (one per insertion)
  std::uint64_t lm_iterations = 0;  // their iterations together
  std::uint64_t lm_points = 0;      // their window points together (after thinning)
  // Seconds by phase: single-function guess + LM, adding it, gathering the joint windows, joint
  // LM, applying joint results, pruning (apply and gathers inside pruning count as pruning).
  double seconds_single = 0, seconds_add = 0, seconds_joint_gather = 0, seconds_joint_lm = 0,
         seconds_joint_apply = 0, seconds_prune = 0;
  // Adds another run's counters and seconds (a coarse level's) to these.
  void add_work(const FitProfile& other);
};

}  // namespace funcvol
