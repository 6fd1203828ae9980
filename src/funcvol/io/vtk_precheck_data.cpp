// What of a VTK XML file's data the precheck decodes (vtk_precheck_checker.h): binary headers,
// base64 streams, zlib blocks and a cell block's last offset — never a whole array.
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <zlib.h>

#include "funcvol/core/error.h"
#include "funcvol/io/vtk_precheck_checker.h"

namespace funcvol::vtk_precheck_detail {

void Checker::binary_header(const std::vector<std::uint8_t>& head, std::uint64_t available,
                            std::uint64_t expected, bool expected_known, bool base64) {
  const std::size_t w = std::size_t(header_bytes_);
  auto word = [&](std::size_t i) {
    std::uint64_t v = 0;
    for (std::size_t b = 0; b < w; ++b) {
      const std::size_t at = i * w + (little_endian_ ? b : w - 1 - b);
      v |= std::uint64_t(head[at]) << (8 * b);
    }
    return v;
  };
  // Encoded bytes per decoded byte: base64 text is 4/3 as long.
  const std::uint64_t room = base64 ? available / 4 * 3 + 3 : available;
  if (!compressed_) {
    if (head.size() < w) fail("a data array's header runs past the end of the file");
    const std::uint64_t n = word(0);
    if (n > room)
      fail("a data array declares " + std::to_string(n) + " bytes; the file has " +
           std::to_string(room) + " after it");
    if (expected_known && n != expected)
      fail("a data array holds " + std::to_string(n) + " bytes, its tuples need " +
           std::to_string(expected));
    return;
  }
  if (head.size() < 3 * w) fail("a compressed data array's header runs past the end of the file");
  const std::uint64_t blocks = word(0), block_size = word(1), last = word(2);
  const auto header = checked_mul(checked_add(blocks, 3).value_or(UINT64_MAX), w);
  if (!header || *header > room)
    fail("a compressed data array declares " + std::to_string(blocks) +
         " blocks; their header alone is larger than the file");
  std::optional<std::uint64_t> decoded = 0;
  if (blocks > 0) {
    decoded = checked_mul(blocks - 1, block_size);
    if (decoded) decoded = checked_add(*decoded, last == 0 ? block_size : last);
  }
  if (!decoded || *decoded > checked_mul(bytes_.size(), expansion_).value_or(UINT64_MAX))
    fail("a compressed data array claims " + (decoded ? std::to_string(*decoded) : "2⁶⁴+") +
         " bytes, more than its compressor can make of a " + std::to_string(bytes_.size()) +
         "-byte file");
  if (expected_known && *decoded != expected)
    fail("a compressed data array decodes to " + std::to_string(*decoded) +
         " bytes, its tuples need " + std::to_string(expected));
  if (head.size() >= *header) {
    std::uint64_t sum = 0;
    for (std::uint64_t b = 0; b < blocks; ++b)
      sum = checked_add(sum, word(std::size_t(3 + b))).value_or(UINT64_MAX);
    if (checked_add(sum, *header).value_or(UINT64_MAX) > room)
      fail("a compressed data array's blocks (" + std::to_string(sum) +
           " bytes) run past the end of the file");
  }
}

// Up to `wanted` bytes decoded from the base64 text at `at`, chunk after chunk: VTK encodes a
// compressed array's header and its data as separate base64 streams, each with its own padding.
std::vector<std::uint8_t> Checker::base64_prefix(std::size_t at, std::size_t wanted) const {
  std::vector<std::uint8_t> out;
  std::size_t i = at;
  std::uint32_t acc = 0;
  int bits = 0;
  for (; i < bytes_.size() && out.size() < wanted; ++i) {
    const char c = bytes_[i];
    int v = -1;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    if (c == '=') {
      acc = 0, bits = 0;  // padding ends a chunk; the next one starts afresh
      continue;
    }
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (v < 0) break;
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(std::uint8_t(acc >> bits));
    }
  }
  return out;
}

// The array's binary stream (its header, then its data) up to `max_bytes`: the bytes themselves
// for raw appended data, else decoded from base64.
std::vector<std::uint8_t> Checker::array_bytes(const ArrayRef& a, std::size_t max_bytes) const {
  std::vector<std::uint8_t> out;
  if (a.format == "appended" && !appended_base64_) {
    const std::size_t start = appended_ + std::size_t(a.offset);
    if (start > bytes_.size()) return out;
    const std::size_t n = std::min(max_bytes, bytes_.size() - start);
    out.assign(bytes_.begin() + std::ptrdiff_t(start), bytes_.begin() + std::ptrdiff_t(start + n));
    return out;
  }
  return base64_prefix(a.format == "appended" ? appended_ + std::size_t(a.offset) : a.text,
                       max_bytes);
}

std::optional<std::int64_t> Checker::last_value(const ArrayRef& a) const {
  if (a.size != 4 && a.size != 8) return std::nullopt;
  if (a.format == "ascii") {
    const std::size_t close = bytes_.find('<', a.text);
    std::string_view text =
        bytes_.substr(a.text, (close == std::string_view::npos ? bytes_.size() : close) - a.text);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
      text.remove_suffix(1);
    const std::size_t space = text.find_last_of(" \t\r\n");
    text = space == std::string_view::npos ? text : text.substr(space + 1);
    if (text.empty()) return std::nullopt;
    return integer(text, "a cell offset");
  }
  const std::size_t w = std::size_t(header_bytes_);
  auto word = [&](const std::vector<std::uint8_t>& b, std::size_t at, std::size_t width) {
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < width; ++k)
      v |= std::uint64_t(b[at + (little_endian_ ? k : width - 1 - k)]) << (8 * k);
    return v;
  };
  const std::size_t limit = std::size_t(std::min<std::uint64_t>(bytes_.size(), budget_.limit()));
  std::vector<std::uint8_t> data;
  if (!compressed_) {
    const std::vector<std::uint8_t> head = array_bytes(a, w);
    if (head.size() < w) return std::nullopt;
    const std::uint64_t n = word(head, 0, w);
    if (n < std::uint64_t(a.size) || n > limit) return std::nullopt;  // the header check says why
    if (a.format == "appended" && !appended_base64_) {
      // Raw: the last value in place, nothing copied.
      const std::uint64_t at = appended_ + a.offset + w + n - std::uint64_t(a.size);
      if (at + std::uint64_t(a.size) > bytes_.size()) return std::nullopt;
      data.assign(bytes_.begin() + std::ptrdiff_t(at),
                  bytes_.begin() + std::ptrdiff_t(at + a.size));
    } else {
      const std::vector<std::uint8_t> s = array_bytes(a, std::size_t(w + n));
      if (s.size() < w + n) return std::nullopt;
      data.assign(s.end() - a.size, s.end());
    }
  } else {
    if (!zlib_) return std::nullopt;  // LZ4 / LZMA: not decoded here
    const std::vector<std::uint8_t> s = array_bytes(a, limit);
    if (s.size() < 3 * w) return std::nullopt;
    const std::uint64_t blocks = word(s, 0, w), block = word(s, w, w), last = word(s, 2 * w, w);
    if (blocks == 0 || (3 + blocks) * w > s.size()) return std::nullopt;
    std::uint64_t at = (3 + blocks) * w;
    for (std::uint64_t b = 0; b + 1 < blocks && at <= s.size(); ++b)
      at = checked_add(at, word(s, std::size_t((3 + b) * w), w)).value_or(UINT64_MAX);
    const std::uint64_t csize = word(s, std::size_t((2 + blocks) * w), w);
    const std::uint64_t usize = last == 0 ? block : last;
    if (at > s.size() || csize > s.size() - at || usize < std::uint64_t(a.size) ||
        usize > (64u << 20))
      return std::nullopt;
    data.resize(std::size_t(usize));
    uLongf got = uLongf(usize);
    if (::uncompress(data.data(), &got, s.data() + at, uLong(csize)) != Z_OK || got != usize)
      fail("a compressed cell-offsets block does not decompress");
    data.erase(data.begin(), data.end() - a.size);
  }
  const std::uint64_t raw = word(data, 0, std::size_t(a.size));
  if (a.size == 4)
    return a.is_signed ? std::int64_t(std::int32_t(std::uint32_t(raw))) : std::int64_t(raw);
  return std::int64_t(raw);
}

}  // namespace funcvol::vtk_precheck_detail
