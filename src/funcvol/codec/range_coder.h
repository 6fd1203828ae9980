// codec/range_coder: an adaptive binary range coder (the carry-less scheme of LZMA: 32-bit range,
// 11-bit probabilities, moved 1/2, 1/4, 1/8 and then 1/16 of the way after each bit, so that a
// model fresh in every frame learns fast) and on top of it a coder
// of signed integers with one adaptive model per stream (IntModel: zero flag, sign, bit length in
// unary, the two bits under the leading one; lower bits are coded at probability ½). It codes
// format version 3's functions (codec/function_coding, docs/FORMAT.md "Function stream"): a frame
// holds tens to thousands of small integers per parameter, too few for zstd's tables to pay (bench/
// bench_frame_coding measures both on the same codes). The decoder reads past the end as zero
// bytes and reports how far it went, so a truncated or corrupt stream cannot read out of bounds;
// the caller checks overrun() (at most 4 for a whole stream: the encoder drops trailing zeros).
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace funcvol {

inline constexpr int kProbBits = 11;
inline constexpr std::uint16_t kProbHalf = 1 << (kProbBits - 1);
inline constexpr int kAdaptShift = 4;  // the final rate 1/16 (format versions 3–5)
inline constexpr int kMaxAdaptShift = 7;

// Adaptive models for one stream of signed integers (|v| < 2⁶²).
struct IntModel {
  static constexpr int kMaxLength = 63;
  std::uint16_t zero = kProbHalf;
  std::uint16_t sign = kProbHalf;
  std::array<std::uint16_t, kMaxLength + 1> length;
  std::array<std::array<std::uint16_t, 3>, kMaxLength + 1> top;  // bit 1, then bit 2 given bit 1
  IntModel() {
    length.fill(kProbHalf);
    for (auto& t : top) t.fill(kProbHalf);
  }
};

class RangeEncoder {
 public:
  // Models settle to moving 1/2^adapt_shift of the way (1 ≤ adapt_shift ≤ kMaxAdaptShift).
  explicit RangeEncoder(int adapt_shift = kAdaptShift);
  void bit(std::uint16_t& prob, int b);
  void direct_bit(int b);  // probability ½, not adapted
  void integer(IntModel& m, std::int64_t v);
  // Flushes the coder and returns its bytes; the encoder is spent afterwards.
  std::vector<std::uint8_t> finish();

 private:
  void shift_low();
  void encode(std::uint32_t bound, int b);
  std::uint64_t low_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint8_t cache_ = 0;
  std::uint64_t cache_size_ = 1;
  std::vector<std::uint8_t> out_;
  int adapt_shift_;
};

class RangeDecoder {
 public:
  explicit RangeDecoder(std::span<const std::uint8_t> bytes, int adapt_shift = kAdaptShift);
  int bit(std::uint16_t& prob);
  int direct_bit();
  std::int64_t integer(IntModel& m);
  // Bytes read beyond the stream's end (as zeros); > 0 after decoding means the stream was short.
  std::uint64_t overrun() const { return overrun_; }

 private:
  std::uint8_t next();
  int decode(std::uint32_t bound);  // the mirror of RangeEncoder::encode
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  std::uint64_t overrun_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint32_t code_ = 0;
  int adapt_shift_;
};

}  // namespace funcvol
