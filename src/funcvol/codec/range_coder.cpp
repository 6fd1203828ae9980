#include "funcvol/codec/range_coder.h"

#include <algorithm>
#include <bit>

namespace funcvol {

namespace {

constexpr std::uint32_t kTop = 1u << 24;

// A model is p (bits 0–11, the probability of a 0 in 2048ths) and n (bits 12–14, how many times
// it has adapted, up to limit − 1). The k-th update moves p by 1/2^k of the way (k = n + 1 ≤
// limit), so a fresh model learns about as fast as a count would, then settles to 1/2^limit.
std::uint16_t probability(std::uint16_t model) { return std::uint16_t(model & 0x0FFF); }

void adapt(std::uint16_t& model, int b, int limit) {
  const unsigned n = model >> 12;
  const unsigned shift = std::min<unsigned>(n + 1, unsigned(limit));
  unsigned p = probability(model);
  if (b)
    p -= p >> shift;
  else
    p += ((1u << kProbBits) - p) >> shift;
  model = std::uint16_t(p | (std::min(n + 1, unsigned(limit) - 1) << 12));
}

}  // namespace

RangeEncoder::RangeEncoder(int adapt_shift)
    : adapt_shift_(std::clamp(adapt_shift, 1, kMaxAdaptShift)) {}

void RangeEncoder::shift_low() {
  if (std::uint32_t(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const std::uint8_t carry = std::uint8_t(low_ >> 32);
    std::uint8_t temp = cache_;
    do {
      out_.push_back(std::uint8_t(temp + carry));
      temp = 0xFF;
    } while (--cache_size_ != 0);
    cache_ = std::uint8_t(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void RangeEncoder::encode(std::uint32_t bound, int b) {
  if (b) {
    low_ += bound;
    range_ -= bound;
  } else {
    range_ = bound;
  }
  while (range_ < kTop) {
    range_ <<= 8;
    shift_low();
  }
}

void RangeEncoder::bit(std::uint16_t& prob, int b) {
  encode((range_ >> kProbBits) * probability(prob), b);
  adapt(prob, b, adapt_shift_);
}

void RangeEncoder::direct_bit(int b) { encode((range_ >> kProbBits) * kProbHalf, b); }

void RangeEncoder::integer(IntModel& m, std::int64_t v) {
  bit(m.zero, v == 0);
  if (v == 0) return;
  bit(m.sign, v < 0);
  const std::uint64_t mag = v < 0 ? std::uint64_t(-(v + 1)) + 1 : std::uint64_t(v);
  const int n = std::bit_width(mag);  // 1 … 63
  for (int i = 1; i < n; ++i) bit(m.length[std::size_t(i)], 1);
  if (n < IntModel::kMaxLength) bit(m.length[std::size_t(n)], 0);
  int context = 0;
  for (int b = n - 2; b >= 0; --b) {
    const int x = int((mag >> b) & 1);
    const int rank = n - 2 - b;  // 0 for the bit under the leading one
    if (rank < 2) {
      bit(m.top[std::size_t(n)][std::size_t(rank == 0 ? 0 : 1 + context)], x);
      context = x;
    } else {
      direct_bit(x);
    }
  }
}

std::vector<std::uint8_t> RangeEncoder::finish() {
  // Any value in [low, low + range) decodes the same: take the one with the most trailing zero
  // bits, flush, and drop the trailing zero bytes (the decoder reads zeros past the end). The
  // first byte is always 0 (LZMA's scheme: nothing carries into it), so it is not stored.
  for (int k = 32; k >= 0; --k) {
    const std::uint64_t mask = (std::uint64_t(1) << k) - 1;
    const std::uint64_t v = (low_ + mask) & ~mask;
    if (v - low_ < range_) {
      low_ = v;
      break;
    }
  }
  for (int i = 0; i < 5; ++i) shift_low();
  // At most the 4 flushed bytes of low, so that a decoder never reads more than 4 past the end.
  for (int trimmed = 0; trimmed < 4 && out_.size() > 1 && out_.back() == 0; ++trimmed)
    out_.pop_back();
  out_.erase(out_.begin());
  return std::move(out_);
}

RangeDecoder::RangeDecoder(std::span<const std::uint8_t> bytes, int adapt_shift)
    : bytes_(bytes), adapt_shift_(std::clamp(adapt_shift, 1, kMaxAdaptShift)) {
  for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next();
}

std::uint8_t RangeDecoder::next() {
  if (pos_ < bytes_.size()) return bytes_[pos_++];
  ++overrun_;
  return 0;
}

int RangeDecoder::decode(std::uint32_t bound) {
  int b;
  if (code_ < bound) {
    range_ = bound;
    b = 0;
  } else {
    code_ -= bound;
    range_ -= bound;
    b = 1;
  }
  while (range_ < kTop) {
    range_ <<= 8;
    code_ = (code_ << 8) | next();
  }
  return b;
}

int RangeDecoder::bit(std::uint16_t& prob) {
  const int b = decode((range_ >> kProbBits) * probability(prob));
  adapt(prob, b, adapt_shift_);
  return b;
}

int RangeDecoder::direct_bit() { return decode((range_ >> kProbBits) * kProbHalf); }

std::int64_t RangeDecoder::integer(IntModel& m) {
  if (bit(m.zero)) return 0;
  const bool negative = bit(m.sign);
  int n = 1;
  while (n < IntModel::kMaxLength && bit(m.length[std::size_t(n)])) ++n;
  std::uint64_t mag = 1;
  int context = 0;
  for (int b = n - 2; b >= 0; --b) {
    const int rank = n - 2 - b;
    int x;
    if (rank < 2) {
      x = bit(m.top[std::size_t(n)][std::size_t(rank == 0 ? 0 : 1 + context)]);
      context = x;
    } else {
      x = direct_bit();
    }
    mag = (mag << 1) | std::uint64_t(x);
  }
  // |v| ≤ 2⁶³ − 1 by construction of n ≤ 63.
  return negative ? -std::int64_t(mag - 1) - 1 : std::int64_t(mag);
}

}  // namespace funcvol
