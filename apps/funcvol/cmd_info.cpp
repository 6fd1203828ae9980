// funcvol info FILE [--json]: per-frame table and totals (functions, bytes, ratio), both from one
// reading of the file (io/file_report.h), as the Python module's `info` is.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "commands.h"
#include "funcvol/io/file_report.h"

namespace funcvol::cli {

void add_info(CLI::App& app, const Globals& /*globals*/) {
  struct Args {
    std::string file;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("info", "describe an .fvol file: frames, functions, errors");
  sub->add_option("file", args->file, ".fvol file")->required();
  sub->add_flag("--json", args->json, "one JSON object instead of a table");
  sub->callback([args] {
    const FileReport r = report_file(args->file);
    if (args->json) {
      std::printf("%s\n", to_json(r).dump(1).c_str());
      return;
    }
    const SequenceInfo& info = r.info;
    const bool rotated = info.settings.basis == Basis::Oriented;
    std::printf("%s: %s\n", args->file.c_str(), info.source.c_str());
    std::printf(
        "%s (normalize %s), norm %s, basis %s (format version %u), temporal %s (modes %s, "
        "GOF %d), cutoff %g, %llu points per step\n",
        info.settings.bound_text().c_str(), to_string(info.settings.normalize),
        to_string(info.settings.norm), to_string(info.settings.basis), r.format_version,
        to_string(info.settings.temporal), to_string(info.settings.modes), info.settings.gof,
        info.settings.cutoff, static_cast<unsigned long long>(info.points_per_step));
    if (info.domain.weighted())
      std::printf("axes weighted by %g, %g, %g before the unit scale (--axis-scale)\n",
                  info.domain.axis_scale.x, info.domain.axis_scale.y, info.domain.axis_scale.z);
    if (r.format_version >= 3)
      std::printf(
          "quantised: budget b = %g·e_th per function (Δλ = 2b/%d; Δ ln σ, Δμ and the rotation's "
          "step follow from b, |λ| and σ: docs/FORMAT.md%s)%s\n",
          info.settings.quant_budget, rotated ? 10 : 7,
          rotated && r.format_version >= 8 ? "; a rotated function's μ on its own axes" : "",
          r.format_version >= 7
              ? "; a P-frame keeps its group's last b where its own is within 10 %"
              : "");
    std::printf("%s", fmt::format("{:>5} {:>10} {:>2} {:>4} {:>11} {:>9} {:>7} {:>7} {:>9} {:>7} "
                                  "{:>6} {:>10} {:>10} {:>9} {:>9} {:>8}\n",
                                  "step", "time", "IP", "mode", "kind", "functions", "updated",
                                  "removed", "evaluated", "bytes", "B/fn", "e_max_prev",
                                  "e_rms_prev", "e_max", "e_rms", "seconds")
                          .c_str());
    // e^prev is "-" where the step was not measured against f(t−1) (forced I-frames).
    auto prev = [](const std::optional<double>& v) {
      return v ? fmt::format("{:.5f}", *v) : std::string("-");
    };
    for (const FrameReport& f : r.frames) {
      const std::string per_function =
          f.functions == 0 ? "-"
                           : fmt::format("{:.2f}", double(f.function_bytes) / double(f.functions));
      std::printf(
          "%s", fmt::format("{:>5} {:>10.4g} {:>2} {:>4} {:>11} {:>9} {:>7} {:>7} {:>9} {:>7} "
                            "{:>6} {:>10} {:>10} {:>9.5f} {:>9.5f} {:>8.3f}{}\n",
                            f.step, f.time, f.type == FrameType::I ? "I" : "P", int(f.mode), f.kind,
                            f.functions, f.updated, f.removed, f.evaluated, f.bytes, per_function,
                            prev(f.e_max_prev), prev(f.e_rms_prev), f.e_max, f.e_rms, f.seconds,
                            f.met_threshold ? "" : "  over e_th")
                    .c_str());
    }
    std::printf(
        "functions: %llu bytes, %.2f per function; frames: %.1f bytes each besides their "
        "functions; header, META and index%s: %llu bytes\n",
        static_cast<unsigned long long>(r.function_bytes), r.bytes_per_function(),
        r.bytes_per_frame(), r.format_version >= 7 ? " (and the groups' section framing)" : "",
        static_cast<unsigned long long>(r.bytes - r.frame_bytes));
    std::printf(
        "steps=%zu functions=%llu bytes=%llu input_bytes=%llu ratio=%.4g emax=%.6g "
        "emax_abs=%.6g\n",
        r.frames.size(), static_cast<unsigned long long>(r.functions),
        static_cast<unsigned long long>(r.bytes), static_cast<unsigned long long>(info.input_bytes),
        r.ratio(), r.e_max, r.e_max_abs);
  });
}

}  // namespace funcvol::cli
