#include "funcvol/codec/encoder.h"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "funcvol/codec/axis_spacing.h"
#include "funcvol/codec/temporal_encoder.h"
#include "funcvol/core/error.h"
#include "funcvol/core/memory.h"
#include "funcvol/core/parallel.h"

namespace funcvol {

void EncodeOptions::validate() const {
  if (!(settings.abs_error >= 0) || !std::isfinite(settings.abs_error))
    throw OptionError("abs_error",
                      "must be a finite number > 0, got " + std::to_string(settings.abs_error));
  if (settings.abs_error > 0 && settings.e_th == 0) {
    // No relative bound: the fit options are checked with the loosest one a step can get.
    FitOptions f = fit_options();
    f.e_th = 0.5;
    f.validate();
  } else {
    fit_options().validate();
  }
  if (settings.max_functions > 100'000'000u)
    throw OptionError("max_functions",
                      std::to_string(settings.max_functions) + " is absurd (> 10^8)");
  if (!(settings.alpha > 0 && settings.alpha <= 10))
    throw OptionError("alpha", "must be in (0, 10], got " + std::to_string(settings.alpha));
  if (settings.gof < 1 || settings.gof > 1000000)
    throw OptionError("gof", "must be in 1..10^6, got " + std::to_string(settings.gof));
  if (pframe_joint_neighbours < 0 || pframe_joint_neighbours > 64)
    throw OptionError("pframe_joint_neighbours",
                      "must be in 0..64, got " + std::to_string(pframe_joint_neighbours));
  if (axis_scale) {
    const Vec3 w = *axis_scale;
    for (int a = 0; a < 3; ++a)
      if (!(w[a] > 0) || !std::isfinite(w[a]))
        throw OptionError("axis_scale", fmt::format("must be finite and > 0 on every axis, got "
                                                    "{:g},{:g},{:g}",
                                                    w.x, w.y, w.z));
    if (std::max({w.x, w.y, w.z}) > 1e12 * std::min({w.x, w.y, w.z}))
      throw OptionError("axis_scale", fmt::format("{:g},{:g},{:g} is absurd (axes weighed more "
                                                  "than 10^12 apart)",
                                                  w.x, w.y, w.z));
  }
  if (!(min_points_per_function >= 0) || !std::isfinite(min_points_per_function))
    throw OptionError("min_points_per_function", "must be a finite number ≥ 0, got " +
                                                     std::to_string(min_points_per_function));
  if (gradients.neighbours < 4 || gradients.neighbours > 256)
    throw OptionError("gradients.neighbours",
                      "must be in 4..256, got " + std::to_string(gradients.neighbours));
}

FitOptions EncodeOptions::fit_options() const {
  FitOptions f;
  f.e_th = settings.e_th;
  f.norm = settings.norm;
  f.cutoff = settings.cutoff;
  f.max_functions = settings.max_functions;
  f.coarse_levels = settings.coarse_levels;
  f.basis = settings.basis;
  f.quant_budget = settings.quant_budget;
  f.rotated_steps = quant_rules_for(settings).steps;
  f.tuning = tuning;
  return f;
}

ValueScaling value_scaling_of(std::span<const float> values, Normalize mode) {
  float lo = values.empty() ? 0.f : values[0], hi = lo;
  for (float v : values) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  ValueScaling n;
  if (mode == Normalize::Max) {
    // Paper §3.1: errors relative to Y_max. Data that is never positive falls back to max |Y|.
    n.offset = 0;
    n.scale = hi > 0 ? hi : std::max(std::abs(lo), std::abs(hi));
  } else {
    n.offset = lo;
    n.scale = double(hi) - double(lo);
  }
  if (!(n.scale > 0)) n.scale = 1;  // constant field: nothing to fit, any scale will do
  return n;
}

ErrorMeasure measure_errors(std::span<const float> values, std::span<const double> decoded,
                            double scale) {
  struct Acc {
    double max = 0, sum = 0;
  };
  Acc acc = parallel_reduce(
      values.size(), Acc{},
      [&](std::size_t b0, std::size_t b1) {
        Acc a;
        for (std::size_t i = b0; i < b1; ++i) {
          const double e = double(values[i]) - decoded[i];
          a.max = std::max(a.max, std::abs(e));
          a.sum += e * e;
        }
        return a;
      },
      [](Acc a, Acc b) {
        return Acc{std::max(a.max, b.max), a.sum + b.sum};
      });
  ErrorMeasure m;
  m.e_max = acc.max / scale;
  m.e_rms = values.empty() ? 0 : std::sqrt(acc.sum / double(values.size())) / scale;
  m.sum_sq_data = acc.sum;
  return m;
}

Frame encode_independent(Samples samples, const Domain& domain, const EncodeOptions& options,
                         StepReport* report, FitProfile* profile) {
  EncodeOptions ie = options;
  ie.settings.temporal = Temporal::IE;
  TemporalEncoder encoder(domain, ie);
  return encoder.encode(std::move(samples), report, profile);
}

std::string EncodeSummary::brief(std::uint64_t file_bytes) const {
  // e_max is printed to 6 digits: it sits just under e_th and must not round up to it.
  return fmt::format(
      "steps={} functions={} bytes={} ratio={:.4g} emax={:.6g} emax_abs={:.6g} rms={:.4g} "
      "psnr={:.4g} s={:.4g} peak_mb={:.1f}",
      steps, functions, file_bytes, file_bytes ? double(input_bytes) / double(file_bytes) : 0.0,
      e_max, e_max_abs, e_rms, psnr, seconds, double(peak_memory) / (1 << 20));
}

void SummaryTally::add(const Frame& frame, const StepReport& report) {
  const std::uint64_t n = frame.stats.points;
  s_.functions += frame.functions.size();
  s_.points += n;
  s_.input_bytes += n * 4;
  s_.e_max = std::max(s_.e_max, frame.stats.e_max_curr);
  s_.e_max_abs = std::max(s_.e_max_abs, report.e_max_abs);
  sum_sq_unit_ += frame.stats.e_rms_curr * frame.stats.e_rms_curr * double(n);
  sum_sq_data_ += report.sum_sq_data;
  lo_ = std::min(lo_, report.value_min);
  hi_ = std::max(hi_, report.value_max);
  if (!frame.stats.met_threshold) ++s_.steps_over_threshold;
  ++s_.steps;
}

EncodeSummary SummaryTally::summary(double seconds, std::uint64_t peak_memory) const {
  EncodeSummary s = s_;
  if (s.points > 0) {
    s.e_rms = std::sqrt(sum_sq_unit_ / double(s.points));
    const double rms_data = std::sqrt(sum_sq_data_ / double(s.points));
    s.psnr = rms_data > 0 ? 20 * std::log10((hi_ - lo_) / rms_data) : 999;
  }
  s.seconds = seconds;
  s.peak_memory = peak_memory;
  return s;
}

SequenceInfo sequence_info(const Series& series, const Samples& first,
                           const EncodeOptions& options) {
  SequenceInfo info;
  info.world_bounds = first.points->bounds();
  info.domain = Domain::fit(info.world_bounds, options.axis_scale.value_or(Vec3{1, 1, 1}));
  info.settings = options.settings;
  info.source = series.description();
  info.points_per_step = first.size();
  if (first.points->grid) info.grids.push_back(*first.points->grid);
  info.program_version = FUNCVOL_VERSION;
  info.input_bytes = std::uint64_t(first.size()) * 4 * series.step_count();
  return info;
}

void warn_of_axis_spacing(const Samples& first, const SequenceInfo& info,
                          const EncodeOptions& options, const EncodeCallbacks& callbacks) {
  if (options.axis_scale || !callbacks.warning) return;  // weights given: the user's choice
  if (const std::string w = axis_spacing(*first.points, info.domain).warning(); !w.empty())
    callbacks.warning(first.source + ": " + w);
}

EncodeSummary encode_series(Series& series, const EncodeOptions& options,
                            const EncodeCallbacks& callbacks) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t steps = series.step_count();
  if (steps == 0) throw Error(series.description() + ": the series has no steps");
  std::unique_ptr<TemporalEncoder> encoder;
  SummaryTally tally;
  for (std::size_t t = 0; t < steps; ++t) {
    Samples samples = series.read_step(t);
    samples.validate();
    if (t == 0) {
      const SequenceInfo info = sequence_info(series, samples, options);
      if (callbacks.begin) callbacks.begin(info);
      warn_of_axis_spacing(samples, info, options, callbacks);
      encoder = std::make_unique<TemporalEncoder>(info.domain, options);
    }
    StepReport report;
    const std::string source = samples.source;
    Frame frame;
    try {
      frame = encoder->encode(std::move(samples), &report);
    } catch (const OptionError&) {
      throw;  // an option the data cannot meet: its message names the step itself
    } catch (const Error& e) {
      // A problem of this step's data: say which step and file it came from.
      throw Error((source.empty() ? series.description() : source) + ": step " + std::to_string(t) +
                  ": " + e.what());
    }
    tally.add(frame, report);
    if (callbacks.frame) callbacks.frame(frame, report);
  }
  return tally.summary(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                       peak_resident_bytes());
}

}  // namespace funcvol
