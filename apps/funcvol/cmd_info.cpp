// funcvol info FILE [--json]: per-frame table and totals (functions, bytes, ratio).
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/io/container.h"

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
    ContainerReader reader(args->file);
    const SequenceInfo& info = reader.info();
    const std::uint64_t bytes = reader.file_size();
    const double ratio = bytes ? double(info.input_bytes) / double(bytes) : 0;
    std::uint64_t functions = 0, frame_bytes = 0, function_bytes = 0;
    const bool rotated = info.settings.basis == Basis::Oriented;
    double e_max = 0;
    nlohmann::json frames = nlohmann::json::array();
    std::string table = fmt::format(
        "{:>5} {:>10} {:>2} {:>4} {:>11} {:>9} {:>7} {:>7} {:>9} {:>7} {:>6} {:>10} {:>10} "
        "{:>9} {:>9} {:>8}\n",
        "step", "time", "IP", "mode", "kind", "functions", "updated", "removed", "evaluated",
        "bytes", "B/fn", "e_max_prev", "e_rms_prev", "e_max", "e_rms", "seconds");
    for (std::size_t t = 0; t < reader.frame_count(); ++t) {
      const Frame f = reader.read_frame(t);
      functions += f.functions.size();
      e_max = std::max(e_max, f.stats.e_max_curr);
      // The frame's whole section, and of it the functions: raw floats (versions 1–2) or the
      // coded stream, re-coded here (the coder is deterministic) since the file stores no length.
      const std::uint64_t bytes_here = reader.frame_bytes(t);
      const std::uint64_t fbytes =
          reader.format_version() >= 3
              ? (f.functions.empty()
                     ? 0
                     : encode_functions(f.functions, Quantiser(f.budget, rotated)).size())
              : reader.bytes_per_function() * f.functions.size();
      frame_bytes += bytes_here;
      function_bytes += fbytes;
      // An update frame's change stream (re-coded as well): bytes of functions too.
      const std::uint64_t cbytes =
          f.mode == Mode::Update ? encode_changes(f.changes, f.base, rotated).size() : 0;
      const ListChange change = list_change(f);
      const std::string per_function =
          f.functions.empty() ? "-"
                              : fmt::format("{:.2f}", double(fbytes) / double(f.functions.size()));
      function_bytes += cbytes;
      // e^prev is −1 where the step was not measured against f(t−1) (forced I-frames).
      auto prev = [](double v) { return v < 0 ? std::string("-") : fmt::format("{:.5f}", v); };
      table += fmt::format(
          "{:>5} {:>10.4g} {:>2} {:>4} {:>11} {:>9} {:>7} {:>7} {:>9} {:>7} {:>6} {:>10} {:>10} "
          "{:>9.5f} {:>9.5f} {:>8.3f}{}\n",
          t, f.time, f.type == FrameType::I ? "I" : "P", int(f.mode), frame_kind(f),
          f.functions.size(), change.updated, change.removed, f.stats.evaluated, bytes_here,
          per_function, prev(f.stats.e_max_prev), prev(f.stats.e_rms_prev), f.stats.e_max_curr,
          f.stats.e_rms_curr, f.stats.seconds, f.stats.met_threshold ? "" : "  over e_th");
      frames.push_back(
          {{"step", t},
           {"time", f.time},
           {"frame", f.type == FrameType::I ? "I" : "P"},
           {"mode", int(f.mode)},
           {"kind", frame_kind(f)},
           {"functions", f.functions.size()},
           {"updated", change.updated},
           {"removed", change.removed},
           {"change_bytes", cbytes},
           {"evaluated_functions", f.stats.evaluated},
           {"e_max_prev", f.stats.e_max_prev},
           {"e_rms_prev", f.stats.e_rms_prev},
           {"bytes", bytes_here},
           {"function_bytes", fbytes},
           {"budget", f.budget},
           {"lambda_step", f.budget <= 0 ? 0.0 : Quantiser(f.budget, rotated).lambda_step()},
           {"e_max", f.stats.e_max_curr},
           {"offset", f.offset},
           {"scale", f.scale},
           {"e_rms", f.stats.e_rms_curr},
           {"seconds", f.stats.seconds},
           {"met_threshold", f.stats.met_threshold}});
    }
    const char* basis = info.settings.basis == Basis::Oriented ? "oriented" : "axis";
    if (args->json) {
      nlohmann::json j = {
          {"file", args->file},
          {"source", info.source},
          {"field", info.field},
          {"steps", reader.frame_count()},
          {"functions", functions},
          {"bytes", bytes},
          {"input_bytes", info.input_bytes},
          {"ratio", ratio},
          {"e_th", info.settings.e_th},
          {"normalize", to_string(info.settings.normalize)},
          {"norm", to_string(info.settings.norm)},
          {"basis", basis},
          {"temporal", to_string(info.settings.temporal)},
          {"modes", to_string(info.settings.modes)},
          {"format_version", reader.format_version()},
          {"quant_budget", info.settings.quant_budget},
          {"frame_bytes", frame_bytes},
          {"function_bytes", function_bytes},
          {"bytes_per_function", functions ? double(function_bytes) / double(functions) : 0.0},
          {"bytes_per_frame", reader.frame_count() ? double(frame_bytes - function_bytes) /
                                                         double(reader.frame_count())
                                                   : 0.0},
          {"e_max", e_max},
          {"points_per_step", info.points_per_step},
          {"frames", frames}};
      std::printf("%s\n", j.dump(1).c_str());
      return;
    }
    std::printf("%s: %s\n", args->file.c_str(), info.source.c_str());
    std::printf(
        "e_th %g (normalize %s), norm %s, basis %s (format version %u), temporal %s (modes %s, "
        "GOF %d), cutoff %g, %llu points per step\n",
        info.settings.e_th, to_string(info.settings.normalize), to_string(info.settings.norm),
        basis, unsigned(reader.format_version()), to_string(info.settings.temporal),
        to_string(info.settings.modes), info.settings.gof, info.settings.cutoff,
        static_cast<unsigned long long>(info.points_per_step));
    if (reader.format_version() >= 3)
      std::printf(
          "quantised: budget b = %g·e_th per function (Δλ = 2b/%d; Δ ln σ, Δμ and the rotation's "
          "step follow from b, |λ| and σ: docs/FORMAT.md)\n",
          info.settings.quant_budget, rotated ? 10 : 7);
    std::printf("%s", table.c_str());
    std::printf(
        "functions: %llu bytes, %.2f per function; frames: %.1f bytes each besides their "
        "functions; header, META and index: %llu bytes\n",
        static_cast<unsigned long long>(function_bytes),
        functions ? double(function_bytes) / double(functions) : 0.0,
        reader.frame_count() ? double(frame_bytes - function_bytes) / double(reader.frame_count())
                             : 0.0,
        static_cast<unsigned long long>(bytes - frame_bytes));
    std::printf("steps=%zu functions=%llu bytes=%llu input_bytes=%llu ratio=%.4g emax=%.5g\n",
                reader.frame_count(), static_cast<unsigned long long>(functions),
                static_cast<unsigned long long>(bytes),
                static_cast<unsigned long long>(info.input_bytes), ratio, e_max);
  });
}

}  // namespace funcvol::cli
