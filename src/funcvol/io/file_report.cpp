#include "funcvol/io/file_report.h"

#include <algorithm>

#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/io/container.h"

namespace funcvol {

FileReport report_file(const std::string& path) {
  ContainerReader reader(path);
  FileReport r;
  r.file = path;
  r.info = reader.info();
  r.format_version = reader.format_version();
  r.bytes = reader.file_size();
  const bool rotated = r.info.settings.basis == Basis::Oriented;
  const QuantRules rules = quant_rules_for(r.info.settings);  // settings.format_version: the file's
  FrameContext group;
  for (std::size_t t = 0; t < reader.frame_count(); ++t) {
    const Frame f = reader.read_frame(t);
    FrameReport fr;
    fr.step = t;
    fr.time = f.time;
    fr.type = f.type;
    fr.mode = f.mode;
    fr.kind = frame_kind(f);
    fr.functions = f.functions.size();
    const ListChange change = list_change(f);
    fr.updated = change.updated;
    fr.removed = change.removed;
    fr.evaluated = f.stats.evaluated;
    fr.bytes = reader.frame_bytes(t);
    // Raw floats (versions 1–2) or the coded streams, re-coded here (the coder is deterministic;
    // version 6 codes with the models the group's frames before left: changes, then functions).
    if (f.type == FrameType::I) group = FrameContext{};
    StreamModels* models = reader.format_version() >= 6 ? &group.models : nullptr;
    fr.change_bytes =
        f.mode == Mode::Update ? encode_changes(f.changes, f.base, rotated, models).size() : 0;
    fr.function_bytes =
        reader.format_version() >= 3
            ? (f.functions.empty()
                   ? 0
                   : encode_functions(f.functions, Quantiser(f.budget, rules), models).size())
            : reader.bytes_per_function() * f.functions.size();
    fr.budget = f.budget;
    fr.lambda_step = f.budget <= 0 ? 0.0 : Quantiser(f.budget, rules).lambda_step();
    fr.offset = f.offset;
    fr.scale = f.scale;
    fr.e_max = f.stats.e_max_curr;
    fr.e_rms = f.stats.e_rms_curr;
    if (f.mode != Mode::Reoptimise) fr.e_max_abs = f.stats.e_max_curr * f.scale;
    // The file writes −1 where a step was not measured against f(t − 1) (forced I-frames).
    if (f.stats.e_max_prev >= 0) fr.e_max_prev = f.stats.e_max_prev;
    if (f.stats.e_rms_prev >= 0) fr.e_rms_prev = f.stats.e_rms_prev;
    fr.seconds = f.stats.seconds;
    fr.met_threshold = f.stats.met_threshold;
    r.functions += fr.functions;
    r.frame_bytes += fr.bytes;
    r.function_bytes += fr.function_bytes + fr.change_bytes;
    r.e_max = std::max(r.e_max, fr.e_max);
    r.e_max_abs = std::max(r.e_max_abs, fr.e_max_abs.value_or(0.0));
    r.frames.push_back(std::move(fr));
  }
  return r;
}

nlohmann::json to_json(const FileReport& r) {
  auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json frames = nlohmann::json::array();
  for (const FrameReport& f : r.frames)
    frames.push_back({{"step", f.step},
                      {"time", f.time},
                      {"frame", f.type == FrameType::I ? "I" : "P"},
                      {"mode", int(f.mode)},
                      {"kind", f.kind},
                      {"functions", f.functions},
                      {"updated", f.updated},
                      {"removed", f.removed},
                      {"change_bytes", f.change_bytes},
                      {"evaluated_functions", f.evaluated},
                      {"e_max_prev", optional(f.e_max_prev)},
                      {"e_rms_prev", optional(f.e_rms_prev)},
                      {"bytes", f.bytes},
                      {"function_bytes", f.function_bytes},
                      {"budget", f.budget},
                      {"lambda_step", f.lambda_step},
                      {"e_max", f.e_max},
                      {"e_max_abs", optional(f.e_max_abs)},
                      {"offset", f.offset},
                      {"scale", f.scale},
                      {"e_rms", f.e_rms},
                      {"seconds", f.seconds},
                      {"met_threshold", f.met_threshold}});
  const SequenceInfo& i = r.info;
  const Box3& b = i.world_bounds;
  return {{"file", r.file},
          {"source", i.source},
          {"field", i.field},
          {"steps", r.frames.size()},
          {"functions", r.functions},
          {"bytes", r.bytes},
          {"input_bytes", i.input_bytes},
          {"ratio", r.ratio()},
          {"e_th", i.settings.e_th},
          {"abs_error", i.settings.abs_error > 0 ? nlohmann::json(i.settings.abs_error)
                                                 : nlohmann::json(nullptr)},
          {"normalize", to_string(i.settings.normalize)},
          {"norm", to_string(i.settings.norm)},
          {"basis", to_string(i.settings.basis)},
          {"temporal", to_string(i.settings.temporal)},
          {"modes", to_string(i.settings.modes)},
          {"gof", i.settings.gof},
          {"cutoff", i.settings.cutoff},
          {"format_version", r.format_version},
          {"quant_budget", i.settings.quant_budget},
          {"frame_bytes", r.frame_bytes},
          {"function_bytes", r.function_bytes},
          {"bytes_per_function", r.bytes_per_function()},
          {"bytes_per_frame", r.bytes_per_frame()},
          {"e_max", r.e_max},
          {"e_max_abs", r.e_max_abs},
          {"points_per_step", i.points_per_step},
          {"world_bounds", {{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}}},
          {"axis_scale", {i.domain.axis_scale.x, i.domain.axis_scale.y, i.domain.axis_scale.z}},
          {"program_version", i.program_version},
          {"frames", frames}};
}

}  // namespace funcvol
