// core/byte_buffer: little-endian fixed-width encoding into a byte vector, and a bounds-checked
// cursor that decodes it. For binary formats: the .fvol container (io/) and the frame messages
// between ranks (codec/frame_message). It knows nothing of sections or files; byte order is
// spelled out with shifts rather than memcpy so that a file is the same bytes whatever the host's
// endianness.
#pragma once
#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "funcvol/core/error.h"

namespace funcvol {

class ByteWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  // Floats travel as their bit patterns, so NaN payloads, −0 and denormals survive exactly.
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  // LEB128: 7 bits per byte, low first, high bit set on every byte but the last.
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      bytes_.push_back(static_cast<std::uint8_t>(v | 0x80));
      v >>= 7;
    }
    bytes_.push_back(static_cast<std::uint8_t>(v));
  }
  void raw(std::span<const std::uint8_t> b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }
  void reserve(std::size_t n) { bytes_.reserve(n); }

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  void put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> bytes_;
};

class ByteReader {
 public:
  // `context` starts the Error thrown when a read runs past the end ("x.fvol: section FRAM 3"),
  // so a short buffer is reported, never read out of bounds.
  ByteReader(std::span<const std::uint8_t> bytes, std::string context)
      : bytes_(bytes), context_(std::move(context)) {}

  std::uint8_t u8() { return take(1)[0]; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  // LEB128 as ByteWriter::varint writes it; refuses more than 10 bytes, a value past 2⁶⁴ and a
  // padded (non-minimal) encoding, so that each value has one encoding.
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int i = 0; i < 10; ++i) {
      const std::uint8_t b = u8();
      if (i == 9 && b > 1) break;
      v |= std::uint64_t(b & 0x7F) << (7 * i);
      if (!(b & 0x80)) {
        if (b == 0 && i > 0) break;
        return v;
      }
    }
    throw Error(context_ + ": malformed variable-length integer before byte " +
                std::to_string(position_));
  }

  std::size_t position() const { return position_; }
  std::size_t remaining() const { return bytes_.size() - position_; }
  // The bytes not read yet, all of them (a nested payload that runs to the end).
  std::span<const std::uint8_t> rest() { return take(remaining()); }
  // The next n bytes (a nested payload of stated length).
  std::span<const std::uint8_t> bytes(std::size_t n) { return take(n); }

 private:
  std::span<const std::uint8_t> take(std::size_t n) {
    if (remaining() < n)
      throw Error(context_ + ": ends early (needs " + std::to_string(n) + " more bytes at byte " +
                  std::to_string(position_) + ", " + std::to_string(remaining()) + " left)");
    auto s = bytes_.subspan(position_, n);
    position_ += n;
    return s;
  }
  std::uint64_t get(int n) {
    auto b = take(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t(b[static_cast<std::size_t>(i)]) << (8 * i);
    return v;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t position_ = 0;
  std::string context_;
};

}  // namespace funcvol
