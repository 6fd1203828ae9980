// codec/encoder: encodes a series step by step (streaming: one step in memory at a time) into
// frames, handing each frame on as soon as it is made; the modes of paper §3.2 are chosen by
// codec/temporal_encoder. Knows nothing of files: the caller writes the frames.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "funcvol/codec/sequence.h"
#include "funcvol/data/gradients.h"
#include "funcvol/data/series.h"
#include "funcvol/fit/fitter.h"

namespace funcvol {

struct EncodeOptions {
  EncoderSettings settings;  // e_th, normalisation, norm, cutoff, cap (stored in the file)
  FitTuning tuning;          // how the fitter runs (not stored); the rest of FitOptions is settings
  GradientOptions gradients;
  // Joint refinement of mode-1 (P-frame) fits: the residual r(t) is a scatter of small, separate
  // corrections where the data moved, and refitting a new function together with its neighbours
  // makes them spread and overlap more, not less (tornado 32³ × 100, DE: 0 → 6,024 functions,
  // 2 → 6,270, 4 → 6,370, 8 → 6,485). I-frames keep tuning.joint_neighbours (8: 602 → 425).
  int pframe_joint_neighbours = 0;
  // Rate-distortion quantisation of every quantised frame's new functions (codec/code_economy):
  // codes moved to cheaper ones where the residual stays under e_th on every point.
  bool economise_codes = true;
  // I-frames made to continue the error of the step before them where it had the same points
  // (codec/iframe_smoothing; in rate modes also by re-optimising its functions, codec/
  // temporal_encoder), so that the decoded field does not jump at group boundaries. Serial
  // encoding only: a distributed encode (codec/distributed_encode) codes each group without the
  // step before it, as if this were false.
  bool smooth_iframes = true;
  // Weights of the axes (x, y, z) before the one unit scale (core/domain.h: --axis-scale), for
  // axes in different units; stored as the file's domain.axis_scale. nullopt: 1, 1, 1, and the
  // encoder warns when the sample spacing differs more than 10× between axes (axis_spacing.h).
  std::optional<Vec3> axis_scale;
  // A fit that needs more than one function per this many points stops the encode with an
  // error naming the likely cause (the functions would cost about what the samples do:
  // unweighted axes in different units, noise, or a bound finer than the data resolve); 0:
  // never. The tornado 32³ at e_th 0.5 % needs one per 15 points. Small steps are not stopped
  // below min_guarded_functions: there a tight bound is cheap, and may need that many.
  double min_points_per_function = 10;
  std::uint32_t min_guarded_functions = 4096;
  void validate() const;
  // The I-frame fit: settings' e_th, norm, cutoff, max_functions, coarse_levels, basis, and tuning.
  FitOptions fit_options() const;
};

// What a Normalize rule gives for one step: y_unit = (y − offset) / scale (paper: divide by Y_max;
// "range": by max − min). Not to be confused with Norm, the LM cost's norm (H1 or L2).
struct ValueScaling {
  double offset = 0;
  double scale = 1;
};
ValueScaling value_scaling_of(std::span<const float> values, Normalize mode);

struct StepReport {
  std::size_t step = 0;
  FitReport fit;
  double sum_sq_data = 0;               // Σ (y − f)² over the step's points, in data units
  double value_min = 0, value_max = 0;  // of the step's input values (PSNR over the series)
  double e_th = 0;       // the bound this step had to meet, relative to its own value scale
  double e_max_abs = 0;  // max |f̂ − f| over the step's points, in the data's units
};

struct ErrorMeasure {
  double e_max = 0;        // normalised (Eq. 6)
  double e_rms = 0;        // normalised (Eq. 7)
  double sum_sq_data = 0;  // Σ (y − f)² in data units, for PSNR over a series
};
// Errors of decoded values against the samples, normalised by `scale`.
ErrorMeasure measure_errors(std::span<const float> values, std::span<const double> decoded,
                            double scale);

// Encodes one step independently (mode 3, I-frame). Fills the frame's stats from an
// independent decode of its functions at every input point. profile (may be null): the fitter's
// work counters and seconds by phase are added to it (benchmarks).
Frame encode_independent(Samples samples, const Domain& domain, const EncodeOptions& options,
                         StepReport* report = nullptr, FitProfile* profile = nullptr);

struct EncodeSummary {
  std::size_t steps = 0;
  std::uint64_t functions = 0;
  std::uint64_t points = 0;       // Σ_t N_t
  std::uint64_t input_bytes = 0;  // Σ_t N_t · 4
  double e_max = 0;               // max over steps (normalised)
  double e_max_abs = 0;           // max over steps of |f̂ − f|, in the data's units
  double e_rms = 0;               // RMS over all points of all steps (normalised)
  double psnr = 0;                // 20 log10(data range / RMS error in data units)
  double seconds = 0;
  std::size_t steps_over_threshold = 0;
  std::uint64_t peak_memory = 0;  // peak resident bytes of the process at the end
  // zfp-style one line: steps= functions= bytes= ratio= emax= emax_abs= rms= psnr= s= peak_mb=
  std::string brief(std::uint64_t file_bytes) const;
};

// The summary of a series from its frames, added in step order: the sums run in one fixed order,
// so an encode split over workers (codec/distributed_encode) reports the same figures, bit for
// bit, as one process.
class SummaryTally {
 public:
  void add(const Frame& frame, const StepReport& report);
  // seconds and peak_memory are the caller's: wall time of the whole encode, peak over processes.
  EncodeSummary summary(double seconds, std::uint64_t peak_memory) const;

 private:
  EncodeSummary s_;
  double sum_sq_unit_ = 0, sum_sq_data_ = 0, lo_ = 1e300, hi_ = -1e300;
};

// The container's metadata, from the series and its first step (paper §3: the unit domain is
// fitted to step 0's bounds and kept for the whole series).
SequenceInfo sequence_info(const Series& series, const Samples& first,
                           const EncodeOptions& options);

struct EncodeCallbacks {
  // Called once, after the first step is read, with the metadata the container needs first.
  std::function<void(const SequenceInfo&)> begin;
  // Something the user should know that does not stop the encode (one line, no prefix).
  std::function<void(const std::string&)> warning;
  std::function<void(const Frame&, const StepReport&)> frame;
};

// Warns through callbacks.warning when no axis_scale was given and the first step's samples
// are spaced more than 10× differently along two axes (codec/axis_spacing.h).
void warn_of_axis_spacing(const Samples& first, const SequenceInfo& info,
                          const EncodeOptions& options, const EncodeCallbacks& callbacks);

EncodeSummary encode_series(Series& series, const EncodeOptions& options,
                            const EncodeCallbacks& callbacks);

}  // namespace funcvol
