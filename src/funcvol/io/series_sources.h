// io/series_sources: internal to io/. The concrete Series behind open_series, one maker per input
// family, so series_reader.cpp only decides which family a spec names. No VTK types here.
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "funcvol/data/series.h"
#include "funcvol/io/series_reader.h"

namespace funcvol {

// One time step of a VTK input: one file, or several parts (a .pvd with part="…") whose samples
// are concatenated.
struct VtkStep {
  std::vector<std::filesystem::path> files;
  double time = 0;
  bool has_time = false;  // false: take a "TimeValue" field array if the file has one, else index
};

bool is_vtk_data_file(const std::filesystem::path& path);  // .vti .vtu .vtp .vts .vtr .vtk
// .pvtu .pvtp .pvti .pvts .pvtr (parallel pieces) and .vtm (multiblock): one step in several files.
bool is_partitioned_vtk_file(const std::filesystem::path& path);
// The serial files of a partitioned file, relative to it, in order (nested ones expanded).
// Throws Error naming the file when it is not valid XML or names no pieces.
std::vector<std::filesystem::path> partitioned_pieces(const std::filesystem::path& file);
// A step's files: a partitioned file's pieces, or the file itself.
std::vector<std::filesystem::path> step_files(const std::filesystem::path& file);
bool is_csv_file(const std::filesystem::path& path);

// The DataSet entries of a .pvd, grouped by timestep, in increasing timestep order; file paths are
// made relative to the .pvd's directory. Throws Error naming the .pvd.
std::vector<VtkStep> read_pvd(const std::filesystem::path& pvd);

std::unique_ptr<Series> open_vtk_series(std::vector<VtkStep> steps, const ReadOptions& options,
                                        std::string description);
// json: the series.json file.
std::unique_ptr<Series> open_raw_series(const std::filesystem::path& json,
                                        const ReadOptions& options);
// One file: one step, or one step per distinct value of a "t" column. Several files: one step each.
std::unique_ptr<Series> open_csv_series(std::vector<std::filesystem::path> files,
                                        const ReadOptions& options, std::string description);

// Shares positions between steps: returns `previous` when `next` has the same grid or the same
// positions, else a new shared PointSet made from `next`.
std::shared_ptr<const PointSet> share_points(const std::shared_ptr<const PointSet>& previous,
                                             PointSet next);

// "1 step", "3 steps": for descriptions.
inline std::string step_count_text(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " step" : " steps");
}

}  // namespace funcvol
