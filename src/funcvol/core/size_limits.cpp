#include "funcvol/core/size_limits.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "funcvol/core/error.h"

namespace funcvol {

std::optional<std::uint64_t> checked_mul(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
  return r;
}

std::optional<std::uint64_t> checked_add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) return std::nullopt;
  return r;
}

std::uint64_t grid_node_count(const std::array<int, 3>& dims, const std::string& what) {
  std::optional<std::uint64_t> n = 1;
  for (int d : dims) {
    if (d < 0) throw Error(what + ": dimension " + std::to_string(d) + " is negative");
    if (n) n = checked_mul(*n, std::uint64_t(d));
  }
  if (!n)
    throw Error(what + ": " + std::to_string(dims[0]) + "×" + std::to_string(dims[1]) + "×" +
                std::to_string(dims[2]) + " nodes overflow 64 bits");
  return *n;
}

std::string byte_size_text(std::uint64_t bytes) {
  static const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  double v = double(bytes);
  int u = -1;
  while (v >= 1024 && u < 5) v /= 1024, ++u;
  char text[32];
  // Three significant digits, so that a need just above a limit does not print as the limit.
  std::snprintf(text, sizeof text,
                v < 10    ? "%.2f %s"
                : v < 100 ? "%.1f %s"
                          : "%.0f %s",
                v, units[u]);
  return text;
}

std::optional<std::uint64_t> parse_byte_size(const std::string& text) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::string suffix = text.substr(used);
  double scale = 1;
  if (!suffix.empty()) {
    const char* letters = "KMGT";
    const char c = char(std::toupper(static_cast<unsigned char>(suffix[0])));
    bool found = false;
    for (int i = 0; i < 4; ++i)
      if (c == letters[i]) scale = std::pow(1024.0, i + 1), found = true;
    if (!found) return std::nullopt;
    const std::string rest = suffix.substr(1);
    if (!rest.empty() && rest != "B" && rest != "iB") return std::nullopt;
  }
  const double bytes = value * scale;
  if (!(bytes >= 1) || bytes > 9.2e18) return std::nullopt;  // NaN, ≤ 0, or beyond int64
  return std::uint64_t(bytes);
}

std::uint64_t MemoryBudget::machine_default() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const std::uint64_t floor = 256ull << 20;
  if (pages <= 0 || page <= 0) return 4ull << 30;
  const std::uint64_t half = std::uint64_t(pages) / 2 * std::uint64_t(page);
  return half > floor ? half : floor;
}

void MemoryBudget::require(std::optional<std::uint64_t> bytes, const std::string& what) const {
  const std::uint64_t cap = limit();
  if (bytes && *bytes <= cap) return;
  const std::string need = bytes ? byte_size_text(*bytes) : "more than 2⁶⁴ bytes";
  throw Error(what + " needs " + need + ", more than the memory limit of " + byte_size_text(cap) +
              " (" + source + ")");
}

}  // namespace funcvol
