// funcvol verify FILE INPUT: re-reads the original data and recomputes e_max and e_RMS of every
// step from the file alone, relative (e_max, e_rms), absolute (e_max_abs, in data units) and as
// PSNR; exits non-zero if any step exceeds the file's bound (e_th, the absolute bound, or both).
// Also the temporal-difference
// error D(t) = max |(f̂(t) − f̂(t−1)) − (f(t) − f(t−1))| / scale(t) (where steps t−1 and t share
// their points), and its mean over I- and P-frames: an I-frame that jumps ("pops") shows there.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "funcvol/codec/encoder.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/series_reader.h"
#include "funcvol/io/step_cursor.h"
#include "progress.h"

namespace funcvol::cli {

void add_verify(CLI::App& app, const Globals& /*globals*/) {
  struct Args {
    std::string file, input, field;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "verify", "check an .fvol file against its input: e_max < e_th on every point of every step");
  sub->add_option("file", args->file, ".fvol file")->required();
  sub->add_option("input", args->input, "the series it was encoded from")->required();
  sub->add_option("--field", args->field, "array (default: the one stored in the file)");
  sub->callback([args] {
    StepCursor cursor(args->file);
    const SequenceInfo& info = cursor.info();
    auto series =
        open_series(args->input, ReadOptions{args->field.empty() ? info.field : args->field});
    if (series->step_count() != cursor.steps())
      throw Error(fmt::format("{}: {} steps, but {} has {}", args->file, cursor.steps(),
                              args->input, series->step_count()));
    const EncoderSettings& bound = info.settings;
    std::size_t failed = 0;
    double worst = 0, worst_abs = 0, sum_sq = 0, lo = 0, hi = 0;
    std::uint64_t points = 0;
    // D(t) by frame type (I, P): sum and count.
    double d_sum[2] = {0, 0};
    std::size_t d_count[2] = {0, 0};
    Samples previous;
    std::vector<double> previous_decoded;
    Progress progress("verify", series->step_count());
    std::printf("%5s %2s %9s %10s %10s %12s %8s %10s %s\n", "step", "IP", "functions", "e_max",
                "e_rms", "e_max_abs", "psnr", "D(t)", "");
    for (std::size_t t = 0; t < series->step_count(); ++t) {
      const Sequence& sequence = cursor.advance(t);
      Samples s = series->read_step(t);
      // The step's own normalisation, recomputed from the data (not trusted from the file).
      const ValueScaling norm = value_scaling_of(s.values, info.settings.normalize);
      const auto decoded = sequence.evaluate(t, s.points->positions);
      const ErrorMeasure m = measure_errors(s.values, decoded, norm.scale);
      const auto [min, max] = std::minmax_element(s.values.begin(), s.values.end());
      lo = t == 0 ? *min : std::min(lo, double(*min));
      hi = t == 0 ? *max : std::max(hi, double(*max));
      const double e_abs = m.e_max * norm.scale;
      const double range = double(*max) - double(*min);
      const double rms_data = std::sqrt(m.sum_sq_data / double(s.size()));
      sum_sq += m.sum_sq_data;
      points += s.size();
      worst = std::max(worst, m.e_max);
      worst_abs = std::max(worst_abs, e_abs);
      const bool ok = m.e_max < bound.e_th_for(norm.scale);
      failed += !ok;
      const bool p_frame = sequence.frames[t].type == FrameType::P;
      std::string d_text = "-";
      if (t > 0 && previous.points->positions == s.points->positions) {
        double d = 0;
        for (std::size_t i = 0; i < s.size(); ++i)
          d = std::max(d, std::abs((decoded[i] - previous_decoded[i]) -
                                   (double(s.values[i]) - double(previous.values[i]))));
        d /= norm.scale;
        d_sum[p_frame] += d;
        ++d_count[p_frame];
        d_text = fmt::format("{:.6f}", d);
      }
      const std::string psnr = rms_data > 0 && range > 0
                                   ? fmt::format("{:.2f}", 20 * std::log10(range / rms_data))
                                   : "-";
      progress.clear();
      std::printf("%5zu %2s %9zu %10.6f %10.6f %12.6g %8s %10s %s\n", t, p_frame ? "P" : "I",
                  sequence.functions_for(t).size(), m.e_max, m.e_rms, e_abs, psnr.c_str(),
                  d_text.c_str(), ok ? "ok" : "OVER the bound");
      std::fflush(stdout);
      progress.update(t + 1);
      previous = std::move(s);
      previous_decoded = decoded;
    }
    progress.done();
    auto mean = [&](int k) {
      return d_count[k] ? fmt::format("{:.6f} over {}", d_sum[k] / double(d_count[k]), d_count[k])
                        : std::string("-");
    };
    const double rms_all = points ? std::sqrt(sum_sq / double(points)) : 0;
    std::printf("D(t) mean: I-frames %s, P-frames %s\n", mean(0).c_str(), mean(1).c_str());
    std::printf("verify: %zu steps, emax=%.6f emax_abs=%.6g psnr=%.4g, %s: %s\n",
                series->step_count(), worst, worst_abs,
                rms_all > 0 && hi > lo ? 20 * std::log10((hi - lo) / rms_all) : 999.0,
                bound.bound_text().c_str(), failed ? "FAILED" : "ok");
    if (failed)
      throw Error(fmt::format("{}: {} of {} steps exceed {}", args->file, failed,
                              series->step_count(), bound.bound_text()));
  });
}

}  // namespace funcvol::cli
