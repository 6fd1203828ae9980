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

// Decoded values of one step on the user's own mesh (export --mesh).
struct MeshValues {
  // The VTK file the step was read from (Samples::mesh_file): its points and cells are written,
  // its own arrays are not. Empty: `positions` are written as a point cloud (.vtp, vertex cells).
  std::string mesh_file;
  bool cell_data = false;  // the values belong to the file's cells (positions: cell centres)
  std::span<const Vec3> positions;
  std::span<const float> decoded;  // one per position, named `name`
  std::span<const float> error;    // empty, or decoded − input, named NAME_error
  std::string name;
};

// A whole export: out.pvd plus out/out_0000.vti (or .vtu, .vtp, … for meshes), out/out_0001…
// Written to temporaries and moved into place by finish() (the folder first, then the .pvd);
// without finish() nothing is left.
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
  // A step on a mesh, in the mesh file's own XML type (.vtu, .vtp, .vts, .vtr, .vti; a legacy
  // .vtk file's dataset type decides). Throws Error naming the mesh file when its point (or cell)
  // count is not the number of values. Returns the file written, relative to the .pvd.
  std::string add_mesh_step(double time, const MeshValues& step);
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
