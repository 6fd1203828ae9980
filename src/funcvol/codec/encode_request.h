// codec/encode_request: the encoder's options as a user names them — the CLI's flags and the
// Python module's keywords — and the one translation into EncodeOptions with every check: the
// choices by name, the layouts' rules (format 1 holds the axis basis, 2 the oriented, 3 and 4
// quantise with β), the paper's modes by default before version 4, and EncodeOptions::validate.
// Problems are OptionError naming the option ("quant_budget must be > 0 …"), which the CLI shows
// as its flag and Python raises as ValueError.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "funcvol/codec/encoder.h"

namespace funcvol {

struct EncodeRequest {
  // e_th, relative (paper §3.1); none: 0.05, or no relative bound where abs_error is given.
  std::optional<double> error;
  std::optional<double> abs_error;  // |f̂ − f| ≤ abs_error in data units (zfp's and SZ's bound)
  std::string normalize = "range", norm = "h1", pframe_norm = "l2", temporal = "de";
  std::optional<std::string> modes;  // none: rate, or paper with format versions 1–3
  double alpha = 0.6;
  int gof = 16;
  std::uint32_t max_functions = 0;
  int coarse_levels = 0;
  std::string basis = "axis";
  std::optional<std::uint32_t>
      format_version;                  // none: the newest for the basis (7 axis, 8 oriented)
  std::optional<double> quant_budget;  // β; none: kDefault(Oriented)QuantBudget in versions 3–9
  // Axis weights x, y, z (EncodeOptions::axis_scale); version 7, 6 or 5 (version 4 with them).
  std::optional<std::array<double, 3>> axis_scale;
  double min_points_per_function = EncodeOptions{}.min_points_per_function;
  bool economise_codes = EncodeOptions{}.economise_codes;  // formats 3–8 (codec/code_economy)
  bool smooth_iframes = EncodeOptions{}.smooth_iframes;    // codec/iframe_smoothing

  // Throws OptionError (or Error for a name that is not a choice) on the first problem.
  EncodeOptions options() const;
};

}  // namespace funcvol
