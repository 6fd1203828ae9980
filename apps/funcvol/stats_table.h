// Per-step statistics of an encode, as CSV or JSON (written atomically).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "funcvol/codec/frame.h"
#include "funcvol/fit/fitter.h"

namespace funcvol::cli {

struct StatsRow {
  std::size_t step;
  Frame frame;  // functions are not written, only counts
  FitReport fit;
  std::uint64_t bytes = 0;  // the frame's section in the file (header and checksum included)
};

bool stats_format_known(const std::string& path);
void write_stats(const std::string& path, const std::vector<StatsRow>& rows,
                 const std::string& summary, bool overwrite);

}  // namespace funcvol::cli
