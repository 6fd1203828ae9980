#include "funcvol/io/point_files.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "funcvol/core/error.h"
#include "funcvol/io/atomic_file.h"

namespace funcvol {

namespace {

bool has_extension(const std::filesystem::path& p, const char* ext) { return p.extension() == ext; }

std::vector<Vec3f> read_points_f32(const std::filesystem::path& file) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(file, ec);
  if (ec) throw Error(file.string() + ": cannot read (" + ec.message() + ")");
  if (bytes % 12 != 0)
    throw Error(
        fmt::format("{}: {} bytes is not a whole number of points (12 bytes each: x y z "
                    "float32)",
                    file.string(), bytes));
  std::vector<Vec3f> points(bytes / 12);
  std::ifstream in(file, std::ios::binary);
  in.read(reinterpret_cast<char*>(points.data()), std::streamsize(bytes));
  if (!in) throw Error(file.string() + ": read failed");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z))
      throw Error(fmt::format("{}: point {} is not finite", file.string(), i));
  return points;
}

std::vector<Vec3f> read_points_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw Error(file.string() + ": empty file (expected header x,y,z)");
  std::vector<Vec3f> points;
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    std::stringstream ss(line);
    std::string cell;
    float xyz[3];
    int n = 0;
    while (std::getline(ss, cell, ',') && n < 4) {
      const char* b = cell.data();
      while (*b == ' ') ++b;
      auto [ptr, err] = std::from_chars(b, cell.data() + cell.size(), xyz[std::min(n, 2)]);
      if (err != std::errc() || !std::isfinite(xyz[std::min(n, 2)]))
        throw Error(fmt::format("{}:{}: '{}' is not a finite number", file.string(), number, cell));
      ++n;
    }
    if (n != 3)
      throw Error(fmt::format("{}:{}: expected 3 columns x,y,z, got {}", file.string(), number, n));
    points.push_back({xyz[0], xyz[1], xyz[2]});
  }
  return points;
}

}  // namespace

std::vector<Vec3f> read_points(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw Error(file.string() + ": no such file");
  std::vector<Vec3f> points;
  if (has_extension(file, ".f32"))
    points = read_points_f32(file);
  else if (has_extension(file, ".csv"))
    points = read_points_csv(file);
  else
    throw Error(file.string() + ": points must be .f32 (N×3 float32) or .csv (x,y,z)");
  if (points.empty()) throw Error(file.string() + ": no points");
  return points;
}

void write_point_values(const std::filesystem::path& file, std::span<const Vec3f> points,
                        std::span<const double> values, bool overwrite) {
  if (has_extension(file, ".f32")) {
    std::vector<float> out(values.begin(), values.end());
    AtomicFile f(file, overwrite);
    f.write({reinterpret_cast<const std::uint8_t*>(out.data()), out.size() * 4});
    f.commit();
  } else if (has_extension(file, ".csv")) {
    std::string text = "x,y,z,value\n";
    for (std::size_t i = 0; i < points.size(); ++i)
      text += fmt::format("{},{},{},{}\n", points[i].x, points[i].y, points[i].z, values[i]);
    write_text_file(file, text, overwrite);
  } else {
    throw Error(file.string() + ": output must be .f32 or .csv");
  }
}

void write_text_file(const std::filesystem::path& file, const std::string& text, bool overwrite) {
  AtomicFile f(file, overwrite);
  f.write({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  f.commit();
}

}  // namespace funcvol
