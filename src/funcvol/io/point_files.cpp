#include "funcvol/io/point_files.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "funcvol/core/error.h"
#include "funcvol/io/atomic_file.h"
#include "funcvol/io/npy_file.h"
#include "funcvol/io/series_reader.h"
#include "funcvol/io/series_sources.h"

namespace funcvol {

namespace {

bool has_extension(const std::filesystem::path& p, const char* ext) { return p.extension() == ext; }

std::vector<Vec3> read_points_f32(const std::filesystem::path& file) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(file, ec);
  if (ec) throw Error(file.string() + ": cannot read (" + ec.message() + ")");
  if (bytes % 12 != 0)
    throw Error(
        fmt::format("{}: {} bytes is not a whole number of points (12 bytes each: x y z "
                    "float32)",
                    file.string(), bytes));
  std::vector<Vec3f> stored(bytes / 12);
  std::ifstream in(file, std::ios::binary);
  in.read(reinterpret_cast<char*>(stored.data()), std::streamsize(bytes));
  if (!in) throw Error(file.string() + ": read failed");
  std::vector<Vec3> points(stored.size());
  for (std::size_t i = 0; i < stored.size(); ++i) {
    const Vec3f& p = stored[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error(fmt::format("{}: point {} is not finite", file.string(), i));
    points[i] = to_double(p);
  }
  return points;
}

}  // namespace

std::vector<Vec3> read_points(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw Error(file.string() + ": no such file");
  std::vector<Vec3> points;
  if (has_extension(file, ".f32")) {
    points = read_points_f32(file);
  } else if (has_extension(file, ".npy")) {
    points = read_npy_points(file);
  } else if (has_extension(file, ".csv") || is_vtk_data_file(file) ||
             is_partitioned_vtk_file(file)) {
    // The reader `encode` uses: columns by their header names (any order, quoted, with # comment
    // lines), or a VTK file's points.
    ReadOptions options;
    options.points_only = true;
    const auto series = open_series(file.string(), options);
    if (series->step_count() != 1)
      throw Error(fmt::format("{}: {} steps (a t column?); give one set of points", file.string(),
                              series->step_count()));
    points = series->read_step(0).points->positions;
  } else {
    throw Error(file.string() +
                ": points must be .f32 (N×3 float32), .npy ((N, 3) float32 or float64), .csv "
                "(columns x, y, z) or a VTK file");
  }
  if (points.empty()) throw Error(file.string() + ": no points");
  return points;
}

void write_point_values(const std::filesystem::path& file, std::span<const Vec3> points,
                        std::span<const double> values, bool overwrite) {
  if (has_extension(file, ".f32")) {
    std::vector<float> out(values.begin(), values.end());
    AtomicFile f(file, overwrite);
    f.write({reinterpret_cast<const std::uint8_t*>(out.data()), out.size() * 4});
    f.commit();
  } else if (has_extension(file, ".npy")) {
    write_npy_values(file, values, overwrite);
  } else if (has_extension(file, ".csv")) {
    // Each number as the shortest text that reads back to the same float64 (or float32 point).
    std::string text = "x,y,z,value\n";
    for (std::size_t i = 0; i < points.size(); ++i)
      text += fmt::format("{},{},{},{}\n", points[i].x, points[i].y, points[i].z, values[i]);
    write_text_file(file, text, overwrite);
  } else {
    throw Error(file.string() + ": output must be .f32 (float32), .npy (float64) or .csv");
  }
}

void write_text_file(const std::filesystem::path& file, const std::string& text, bool overwrite) {
  AtomicFile f(file, overwrite);
  f.write({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  f.commit();
}

}  // namespace funcvol
