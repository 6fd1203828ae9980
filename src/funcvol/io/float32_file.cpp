#include "funcvol/io/float32_file.h"

#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "funcvol/core/error.h"
#include "funcvol/core/size_limits.h"

namespace funcvol {
namespace fs = std::filesystem;

namespace {

void swap_bytes_if_big_endian(std::span<float> values) {
  if constexpr (std::endian::native == std::endian::big) {
    for (float& v : values) {
      std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
      bits = (bits >> 24) | ((bits >> 8) & 0xff00u) | ((bits << 8) & 0xff0000u) | (bits << 24);
      v = std::bit_cast<float>(bits);
    }
  }
}

}  // namespace

void check_float32_file(const fs::path& file, std::uint64_t float_count) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw Error(file.string() + ": no such file");
  const std::uint64_t bytes = fs::file_size(file, ec);
  if (ec) throw Error(file.string() + ": cannot read its size: " + ec.message());
  const std::optional<std::uint64_t> size = checked_mul(float_count, sizeof(float));
  if (!size)
    throw Error(file.string() + ": " + std::to_string(float_count) +
                " float32 values overflow a 64-bit size");
  const std::uint64_t expected = *size;
  if (bytes != expected)
    throw Error(file.string() + ": " + std::to_string(bytes) + " bytes, expected " +
                std::to_string(expected) + " (" + std::to_string(float_count) + " float32 values)");
}

std::vector<float> read_float32_file(const fs::path& file, std::uint64_t float_count) {
  check_float32_file(file, float_count);
  std::vector<float> values(static_cast<std::size_t>(float_count));
  std::ifstream in(file, std::ios::binary);
  in.read(reinterpret_cast<char*>(values.data()),
          static_cast<std::streamsize>(values.size() * sizeof(float)));
  if (!in || static_cast<std::uint64_t>(in.gcount()) != float_count * sizeof(float))
    throw Error(file.string() + ": read failed after " + std::to_string(in.gcount()) + " bytes");
  swap_bytes_if_big_endian(values);
  return values;
}

void write_float32_file(const fs::path& file, std::span<const float> values) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(file.string() + ": cannot create: " + std::strerror(errno));
  if constexpr (std::endian::native == std::endian::big) {
    std::vector<float> swapped(values.begin(), values.end());
    swap_bytes_if_big_endian(swapped);
    out.write(reinterpret_cast<const char*>(swapped.data()),
              static_cast<std::streamsize>(swapped.size() * sizeof(float)));
  } else {
    out.write(reinterpret_cast<const char*>(values.data()),
              static_cast<std::streamsize>(values.size() * sizeof(float)));
  }
  out.close();
  if (!out) throw Error(file.string() + ": write failed (disk full?)");
}

}  // namespace funcvol
