// io/raw_series: funcvol's own uncompressed series format, for generators and converters — a
// directory with a series.json and flat little-endian float32 files:
//
//   {"format": "funcvol-raw-series", "version": 1, "count": N, "field": "T",
//    "points": "points.f32",                                     N×3 floats, x y z interleaved
//    "grid": {"dims": [nx,ny,nz], "origin": [x,y,z], "spacing": [sx,sy,sz]},          optional
//    "steps": [{"time": 0.0, "values": "T_0000.f32"},                            N floats each
//              {"time": 0.1, "values": "T_0001.f32", "points": "points_0001.f32"}, …]}
//
// "points" may be left out when "grid" is given (positions are the grid's, x fastest); a step's
// own "points" (moving points) overrides the series' for that step. Reading is open_series
// (io/series_reader.h); this header is the writer. The writer never leaves partial output: it
// writes into a temporary directory beside the target and renames it at finish().
#pragma once
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "funcvol/data/samples.h"
#include "funcvol/data/series.h"
#include "funcvol/io/atomic_path.h"

namespace funcvol {

inline constexpr const char* kRawSeriesFormat = "funcvol-raw-series";
inline constexpr int kRawSeriesVersion = 1;

class RawSeriesWriter {
 public:
  // points: the positions of every step (with a grid: only the grid is stored). Throws Error
  // "DIR: exists; use --force to overwrite" when dir exists and !overwrite.
  RawSeriesWriter(std::filesystem::path dir, std::string field,
                  std::shared_ptr<const PointSet> points, bool overwrite);
  // Without finish(), removes everything written so far.
  ~RawSeriesWriter() = default;
  RawSeriesWriter(const RawSeriesWriter&) = delete;
  RawSeriesWriter& operator=(const RawSeriesWriter&) = delete;

  // values.size() must equal the point count.
  void write_step(double time, std::span<const float> values);
  // Moving points: a step whose positions differ from the series' gets its own points file
  // (written once for consecutive steps that share one PointSet). Same point count throughout.
  void write_step(double time, std::span<const float> values,
                  const std::shared_ptr<const PointSet>& points);
  // Writes series.json and moves the directory into place. Throws Error when no step was written.
  void finish();

  std::size_t steps_written() const { return steps_.size(); }

 private:
  struct StepEntry {
    double time;
    std::string values_file;
    std::string points_file;  // "" = the series' points
  };
  AtomicPath output_;
  std::string field_;
  std::string file_stem_;  // field with anything but [A-Za-z0-9_-] replaced by '_'
  std::shared_ptr<const PointSet> points_;
  std::shared_ptr<const PointSet> last_step_points_;
  std::string last_step_points_file_;
  std::vector<StepEntry> steps_;
  bool finished_ = false;
};

// Copies every step of series into a raw series at dir (moving points kept), one step in memory
// at a time. field names the values in series.json.
void write_raw_series(const std::filesystem::path& dir, Series& series, const std::string& field,
                      bool overwrite);

}  // namespace funcvol
