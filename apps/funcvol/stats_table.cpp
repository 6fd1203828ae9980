#include "stats_table.h"

#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"
#include "funcvol/io/point_files.h"

namespace funcvol::cli {

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// e^prev is stored as −1 where a step was not measured against f(t − 1) (a forced I-frame):
// null in JSON, an empty field in CSV.
nlohmann::json previous(double v) { return v < 0 ? nlohmann::json(nullptr) : nlohmann::json(v); }
std::string previous_text(double v) { return v < 0 ? std::string() : fmt::format("{:.6g}", v); }
}  // namespace

bool stats_format_known(const std::string& path) {
  return ends_with(path, ".csv") || ends_with(path, ".json");
}

void write_stats(const std::string& path, const std::vector<StatsRow>& rows,
                 const std::string& summary, bool overwrite) {
  std::string text;
  if (ends_with(path, ".json")) {
    nlohmann::json j;
    j["summary"] = summary;
    for (const StatsRow& r : rows) {
      const FrameStats& s = r.frame.stats;
      const ListChange c = list_change(r.frame);
      j["steps"].push_back({{"step", r.step},
                            {"time", r.frame.time},
                            {"frame", r.frame.type == FrameType::I ? "I" : "P"},
                            {"mode", int(r.frame.mode)},
                            {"new_functions", r.frame.functions.size()},
                            {"evaluated_functions", s.evaluated},
                            {"one_point_functions", r.fit.spikes},
                            {"e_max_prev", previous(s.e_max_prev)},
                            {"e_rms_prev", previous(s.e_rms_prev)},
                            {"e_max_curr", s.e_max_curr},
                            {"e_rms_curr", s.e_rms_curr},
                            {"points", s.points},
                            {"met_threshold", s.met_threshold},
                            {"seconds", s.seconds},
                            {"kind", frame_kind(r.frame)},
                            {"updated", c.updated},
                            {"removed", c.removed},
                            {"bytes", r.bytes}});
    }
    text = j.dump(1) + "\n";
  } else {
    text =
        "step,time,frame,mode,new_functions,evaluated_functions,one_point_functions,"
        "e_max_prev,e_rms_prev,e_max_curr,e_rms_curr,points,met_threshold,seconds,kind,updated,"
        "removed,bytes\n";
    for (const StatsRow& r : rows) {
      const FrameStats& s = r.frame.stats;
      const ListChange c = list_change(r.frame);
      text += fmt::format("{},{},{},{},{},{},{},{},{},{:.6g},{:.6g},{},{},{:.4f},{},{},{},{}\n",
                          r.step, r.frame.time, r.frame.type == FrameType::I ? "I" : "P",
                          int(r.frame.mode), r.frame.functions.size(), s.evaluated, r.fit.spikes,
                          previous_text(s.e_max_prev), previous_text(s.e_rms_prev), s.e_max_curr,
                          s.e_rms_curr, s.points, s.met_threshold ? 1 : 0, s.seconds,
                          frame_kind(r.frame), c.updated, c.removed, r.bytes);
    }
  }
  write_text_file(path, text, overwrite);
}

}  // namespace funcvol::cli
