// funcvol verify FILE INPUT: re-reads the original data and recomputes e_max and e_RMS of every
// step from the file alone; exits non-zero if any step exceeds e_th.
#include <fmt/format.h>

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
    const double e_th = info.settings.e_th;
    std::size_t failed = 0;
    double worst = 0;
    Progress progress("verify", series->step_count());
    std::printf("%5s %9s %10s %10s %s\n", "step", "functions", "e_max", "e_rms", "");
    for (std::size_t t = 0; t < series->step_count(); ++t) {
      const Sequence& sequence = cursor.advance(t);
      Samples s = series->read_step(t);
      // The step's own normalisation, recomputed from the data (not trusted from the file).
      const ValueScaling norm = value_scaling_of(s.values, info.settings.normalize);
      const auto decoded = sequence.evaluate(t, s.points->positions);
      const ErrorMeasure m = measure_errors(s.values, decoded, norm.scale);
      worst = std::max(worst, m.e_max);
      const bool ok = m.e_max < e_th;
      failed += !ok;
      progress.update(t + 1);
      std::printf("%5zu %9zu %10.6f %10.6f %s\n", t, sequence.functions_for(t).size(), m.e_max,
                  m.e_rms, ok ? "ok" : "OVER e_th");
    }
    progress.done();
    std::printf("verify: %zu steps, worst e_max %.6f, e_th %g: %s\n", series->step_count(), worst,
                e_th, failed ? "FAILED" : "ok");
    if (failed)
      throw Error(fmt::format("{}: {} of {} steps exceed e_th = {}", args->file, failed,
                              series->step_count(), e_th));
  });
}

}  // namespace funcvol::cli
