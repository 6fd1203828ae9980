// codec/temporal_encoder: the paper's time-dependent encoding (§3.1–3.2). For each step t it
// measures the residual against f(t−1) (Eq. 3–5) and picks
//   mode 1 → P-frame: e_RMS^prev < α·e_th and e_max^prev > e_th; encode only r(t), store only the
//            new functions (f(t) = f(t−1) + new, Eq. 2);
//   mode 2 → I-frame: e_max^prev < e_th; re-optimise f(t−1)'s functions one at a time, in order,
//            each against the residual of all the others, stop as soon as e_max^curr < e_th;
//   mode 3 → I-frame: otherwise, at t = 0 and every GOF-th step; encode Y(t) independently.
// With settings.modes == Modes::Rate (the default) the rules give way to bytes: a step that f(t−1)
// already meets is a skip frame (no functions); otherwise the residual frame (mode 1) and the
// update frame (mode 4: refit the functions of f(t−1) that reach a point over e_th, remove those
// that only hurt, then insert for what is left) are both encoded and the one of fewer bytes is
// kept (bytes as the file holds them: in format versions 6–7, coded after the group's frames
// before); mode 3 is tried when that costs more than the group's last independent frame. Mode 2 is
// never chosen where a P-frame could be (a skip is always fewer bytes). Unless
// EncodeOptions::smooth_iframes is off, an I-frame (mode 2 or 3) that follows a step on the same
// points is smoothed towards that step's error (codec/iframe_smoothing), and in rate modes a mode-3
// step is also tried as the continuation of its group (mode 2 from f(t−1), smoothed too), kept
// where that jumps less (D(t)) for at most 25 % more bytes: an I-frame that starts from the
// functions of the step before it, decodable alone all the same. With settings.temporal ==
// Temporal::IE every step is mode 3. Holds only f(t−1) between steps: memory O(N + functions of the
// current group), never O(N·T). Knows nothing of files.
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "funcvol/codec/encoder.h"
#include "funcvol/codec/frame_bytes.h"

namespace funcvol {

class TemporalEncoder {
 public:
  // first_step: the step of the first call; it must be a forced mode-3 step (0, a multiple of
  // GOF, or any step with --temporal ie), so that an encoder started there makes the same frames
  // as one that ran through all earlier steps (codec/group_plan).
  TemporalEncoder(const Domain& domain, const EncodeOptions& options, std::size_t first_step = 0);
  // Encodes step t (t counts from first_step and must increase by one per call). profile (may
  // be null): the step's fit adds its work counters and seconds by phase to it. Throws Error
  // when the failure guard (EncodeOptions::min_points_per_function) stops a fit that still
  // misses the bound, naming the likely causes and the fixes.
  Frame encode(Samples samples, StepReport* report = nullptr, FitProfile* profile = nullptr);

 private:
  Domain domain_;
  EncodeOptions options_;
  std::size_t t_ = 0;
  std::vector<Gaussian> previous_;  // f(t−1): the current group's functions, I-frame first
  ValueScaling group_;              // the current I-frame's normalisation (P-frames add in it)
  std::uint64_t last_independent_bytes_ = 0;  // bytes of the group's last mode-3 frame (rate)
  FrameContext context_;  // format versions 6–7: the coders' state after step t − 1
  // I-frame smoothing (EncodeOptions::smooth_iframes): e(t − 1) = f(t − 1) − f̂(t − 1) in data
  // units at the points of step t − 1 (empty: none).
  std::vector<float> previous_error_;
  // Step t − 1's points: the object (not kept alive: a reader may make one per step) and a hash of
  // the positions, for steps whose equal points are another object.
  std::weak_ptr<const PointSet> previous_points_;
  std::uint64_t previous_points_hash_ = 0;
  // The sum and count of the P-frames' D(t) (each in its own normalised units): their mean is the
  // I-frames' target.
  double p_frame_d_sum_ = 0;
  std::size_t p_frame_d_count_ = 0;
  // Smooths the I-frame `frame` fitted by `fitter` in normalised units of `fit_scale` (step t's
  // own scale `own_scale`) where step t's points are step t − 1's (`same_points`) and a P-frame
  // gave a target; re-sorts its functions for coding. Returns D(t) after it, in step t's own
  // units; nullopt where no smoothing applies.
  std::optional<double> smooth(Frame& frame, Fitter& fitter, bool same_points, double fit_scale,
                               double own_scale) const;
};

}  // namespace funcvol
