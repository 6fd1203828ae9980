#include "funcvol/io/npy_file.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <regex>
#include <string>

#include "funcvol/core/error.h"
#include "funcvol/io/atomic_file.h"

namespace funcvol {

namespace {

constexpr char kMagic[] = "\x93NUMPY";

}  // namespace

std::vector<Vec3> read_npy_points(const std::filesystem::path& file) {
  const std::string where = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(where + ": cannot open");
  char head[10] = {};
  in.read(head, 8);
  if (!in || std::memcmp(head, kMagic, 6) != 0) throw Error(where + ": not a .npy file");
  const int major = static_cast<unsigned char>(head[6]);
  std::uint32_t header_length = 0;
  if (major == 1) {
    unsigned char n[2];
    in.read(reinterpret_cast<char*>(n), 2);
    header_length = n[0] | (std::uint32_t(n[1]) << 8);
  } else if (major == 2 || major == 3) {
    unsigned char n[4];
    in.read(reinterpret_cast<char*>(n), 4);
    header_length = n[0] | (std::uint32_t(n[1]) << 8) | (std::uint32_t(n[2]) << 16) |
                    (std::uint32_t(n[3]) << 24);
  } else {
    throw Error(
        fmt::format("{}: .npy version {} is not one numpy writes (1, 2 or 3)", where, major));
  }
  if (!in || header_length > (1u << 20)) throw Error(where + ": truncated or corrupt .npy header");
  std::string header(header_length, '\0');
  in.read(header.data(), header_length);
  if (!in) throw Error(where + ": truncated .npy header");
  std::smatch m;
  static const std::regex descr(R"('descr'\s*:\s*'([<>|=]?)([fiu])(\d+)')");
  static const std::regex order(R"('fortran_order'\s*:\s*(True|False))");
  static const std::regex shape(R"('shape'\s*:\s*\(\s*(\d+)\s*,\s*(\d+)\s*,?\s*\))");
  if (!std::regex_search(header, m, descr)) throw Error(where + ": .npy header without 'descr'");
  const std::string endian = m[1], kind = m[2], bytes = m[3];
  if (kind != "f" || (bytes != "4" && bytes != "8") || endian == ">")
    throw Error(where + ": points must be float32 or float64 (little-endian), not '" + endian +
                kind + bytes + "'");
  const bool doubles = bytes == "8";
  if (!std::regex_search(header, m, order) || m[1] == "True")
    throw Error(where + ": a Fortran-order array; save np.ascontiguousarray(points)");
  if (!std::regex_search(header, m, shape) || m[2] != "3")
    throw Error(where + ": points must be an (N, 3) array");
  std::size_t n = 0;
  try {
    n = std::stoull(m[1]);
  } catch (const std::exception&) {
    throw Error(where + ": the shape's N is not a number");
  }
  const std::uint64_t data_bytes = std::uint64_t(n) * 3 * (doubles ? 8 : 4);
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(file, ec);
  const std::uint64_t offset = std::uint64_t(in.tellg());
  if (ec || n > (std::uint64_t(1) << 40) || size < offset + data_bytes)
    throw Error(fmt::format("{}: {} points declared, the file holds fewer", where, n));
  std::vector<Vec3> points(n);
  std::vector<double> row(3);
  for (std::size_t i = 0; i < n; ++i) {
    if (doubles) {
      in.read(reinterpret_cast<char*>(row.data()), 24);
    } else {
      float f[3];
      in.read(reinterpret_cast<char*>(f), 12);
      row = {f[0], f[1], f[2]};
    }
    if (!std::isfinite(row[0]) || !std::isfinite(row[1]) || !std::isfinite(row[2]))
      throw Error(fmt::format("{}: point {} is not finite", where, i));
    points[i] = {row[0], row[1], row[2]};  // float64 kept
  }
  if (!in) throw Error(where + ": read failed");
  return points;
}

void write_npy_values(const std::filesystem::path& file, std::span<const double> values,
                      bool overwrite) {
  std::string header =
      fmt::format("{{'descr': '<f8', 'fortran_order': False, 'shape': ({},), }}", values.size());
  // Magic (6) + version (2) + length (2) + header + '\n', padded with spaces to 64 bytes.
  const std::size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out(kMagic, 6);
  out += '\x01';
  out += '\x00';
  out += char(header.size() & 0xff);
  out += char((header.size() >> 8) & 0xff);
  out += header;
  AtomicFile f(file, overwrite);
  f.write({reinterpret_cast<const std::uint8_t*>(out.data()), out.size()});
  f.write({reinterpret_cast<const std::uint8_t*>(values.data()), values.size() * sizeof(double)});
  f.commit();
}

}  // namespace funcvol
