// data/series: a time series read one step at a time (streaming: only the step asked for is in
// memory). Readers in io/ implement it; generators in data/ too.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "funcvol/data/samples.h"

namespace funcvol {

class Series {
 public:
  virtual ~Series() = default;
  virtual std::size_t step_count() const = 0;
  // Reads step i (0-based). Throws Error naming the file on any problem.
  virtual Samples read_step(std::size_t i) = 0;
  // One line: what this series is ("raw series out/tornado/series.json, field magnitude").
  virtual std::string description() const = 0;
  // The field being read, as a --field value that selects it again ("" = the input's default).
  virtual std::string field_name() const { return {}; }
  // The files it reads, so that a writer can refuse to overwrite one of them (none: generated).
  virtual std::vector<std::string> input_files() const { return {}; }
};

}  // namespace funcvol
