// io/file_report: what `funcvol info` says of an .fvol file, read once: per frame (kind, counts,
// bytes, quantisation step, errors) and in total (bytes per function and per frame, ratio). The
// CLI's table and JSON and the Python module's `info` and `frames` are this one reading, so they
// use the same names and values. Reading re-codes each frame's functions to count their bytes
// (the file stores no per-stream length): cost ∝ the file's functions.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "funcvol/codec/sequence.h"

namespace funcvol {

struct FrameReport {
  std::size_t step = 0;
  double time = 0;
  FrameType type = FrameType::I;
  Mode mode = Mode::Independent;
  std::string kind;  // frame_kind(): independent, residual, update, skip, …
  std::size_t functions = 0, updated = 0, removed = 0, evaluated = 0;
  std::uint64_t bytes = 0;           // the frame's whole section (version 7: its payload)
  std::uint64_t function_bytes = 0;  // of it, the coded functions
  std::uint64_t change_bytes = 0;    // of it, an update frame's change stream
  double budget = 0, lambda_step = 0, offset = 0, scale = 1;
  double e_max = 0, e_rms = 0;  // relative to the step's value scale (its frame's `scale`)
  // e_max · the step's value scale: the largest |f̂ − f| in the data's units. None for a mode-2
  // (re-optimised) I-frame, whose stored scale is its group's, not the step's own.
  std::optional<double> e_max_abs;
  std::optional<double> e_max_prev, e_rms_prev;  // none where not measured against f(t − 1)
  double seconds = 0;
  bool met_threshold = true;
};

struct FileReport {
  std::string file;
  SequenceInfo info;
  unsigned format_version = 0;
  std::uint64_t bytes = 0;  // the file's size
  std::uint64_t functions = 0, frame_bytes = 0, function_bytes = 0;
  double e_max = 0;
  double e_max_abs = 0;  // over the frames that know it (see FrameReport::e_max_abs)
  std::vector<FrameReport> frames;

  double ratio() const { return bytes ? double(info.input_bytes) / double(bytes) : 0; }
  // Coded functions (and change streams) per function stored.
  double bytes_per_function() const {
    return functions ? double(function_bytes) / double(functions) : 0.0;
  }
  // A frame's bytes besides its functions: headers, statistics, offsets.
  double bytes_per_frame() const {
    return frames.empty() ? 0.0 : double(frame_bytes - function_bytes) / double(frames.size());
  }
};

// Reads `path` (Error naming the file on any problem).
FileReport report_file(const std::string& path);
// The `info --json` object; e_max_prev / e_rms_prev are null where not measured.
nlohmann::json to_json(const FileReport& report);

}  // namespace funcvol
