// io/vtk_writer: exports decoded volumes for ParaView — a regular grid as a .vti (VTK XML image
// data, binary appended, zlib) and a time series as a .pvd collection of such files. Every file
// appears complete or not at all (io/atomic_path.h). Knows nothing of decoding; no VTK types here.
#pragma once
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "funcvol/data/samples.h"
#include "funcvol/io/atomic_path.h"

namespace funcvol {

// values: one per grid point, x fastest; name: the point-data array's name. Throws Error
// "PATH: exists; use --force to overwrite" when path exists and !overwrite.
void write_vti(const std::filesystem::path& path, const Grid& grid, std::span<const float> values,
               const std::string& name, bool overwrite = true);
// A ParaView collection: one <DataSet timestep="…" file="…"/> per entry, in the order given, files
// relative to the .pvd's directory.
void write_pvd(const std::filesystem::path& path,
               const std::vector<std::pair<double, std::string>>& time_and_relative_file,
               bool overwrite = true);

// A whole export: out.pvd plus out/out_0000.vti, out/out_0001.vti, … Written to temporaries and
// moved into place by finish() (the folder first, then the .pvd); without finish() nothing is left.
class PvdExport {
 public:
  // Throws Error "PATH: exists; use --force to overwrite" when the .pvd or its folder exists and
  // !overwrite.
  PvdExport(std::filesystem::path pvd, bool overwrite);
  ~PvdExport() = default;
  PvdExport(const PvdExport&) = delete;
  PvdExport& operator=(const PvdExport&) = delete;

  void add_step(double time, const Grid& grid, std::span<const float> values,
                const std::string& name);
  void finish();

  std::size_t steps() const { return entries_.size(); }
  const std::filesystem::path& folder() const { return folder_.target(); }

 private:
  std::string stem_;
  AtomicPath folder_;
  AtomicPath pvd_;
  std::vector<std::pair<double, std::string>> entries_;
  bool finished_ = false;
};

}  // namespace funcvol
