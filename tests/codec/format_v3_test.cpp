// Format version 3 read by hand from docs/FORMAT.md ("Version 3"): a frame's header fields and its
// function stream are decoded here by an independent range decoder and binarisation written from
// that page, and the functions compared bit for bit with what was encoded. Also: the range coder
// round-trips, a short or corrupt stream is one clear error, and the frame's rules are enforced.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <random>

#include "funcvol/codec/frame_bytes.h"
#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/range_coder.h"
#include "funcvol/core/error.h"
#include "funcvol/core/quantiser.h"

namespace funcvol {
namespace {

using Bytes = std::vector<std::uint8_t>;

// --- An independent reading of the page -------------------------------------------------------

struct Cursor {
  const Bytes& b;
  std::size_t at = 0;
  std::uint8_t u8() { return b.at(at++); }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0;; shift += 7) {
      const std::uint8_t x = u8();
      v |= std::uint64_t(x & 0x7f) << shift;
      if (!(x & 0x80)) return v;
    }
  }
  float f32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(u8()) << (8 * i);
    return std::bit_cast<float>(v);
  }
  double f64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(u8()) << (8 * i);
    return std::bit_cast<double>(v);
  }
};

// "A decoder starts with code = the first four bytes and reads zero bytes past the stream's end."
class PageDecoder {
 public:
  explicit PageDecoder(const Bytes& s) : s_(s) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next();
  }
  // "k is 1, 2, 3 for a model's first three decisions and 4 from then on": the count lives in
  // the model beside p.
  int bit(std::uint16_t& p, int& seen) {
    const std::uint32_t bound = (range_ >> 11) * p;
    const int k = std::min(seen + 1, 4);
    ++seen;
    int b;
    if (code_ < bound) {
      range_ = bound, p = std::uint16_t(p + ((2048 - p) >> k)), b = 0;
    } else {
      code_ -= bound, range_ -= bound, p = std::uint16_t(p - (p >> k)), b = 1;
    }
    while (range_ < (1u << 24)) range_ <<= 8, code_ = (code_ << 8) | next();
    return b;
  }
  int half() {
    std::uint16_t p = 1024;
    int seen = 0;
    return bit(p, seen);  // adapts only the copy
  }

 private:
  std::uint8_t next() { return pos_ < s_.size() ? s_[pos_++] : 0; }
  const Bytes& s_;
  std::size_t pos_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu, code_ = 0;
};

// "v = 0 (one decision); if not, its sign; then the bit length n of |v| in unary (n − 1 ones, then
// a zero unless n = 63, each with its own probability by position); then the bits under the leading
// one, the first with a probability per n, the second with one per n and the first bit, the rest
// at ½."
struct PageModel {
  struct P {
    std::uint16_t p = 1024;
    int seen = 0;
  };
  P zero, sign, length[64], top[64][3];
  static int bit(PageDecoder& d, P& m) { return d.bit(m.p, m.seen); }
  std::int64_t read(PageDecoder& d) {
    if (bit(d, zero)) return 0;
    const bool negative = bit(d, sign);
    int n = 1;
    while (n < 63 && bit(d, length[n])) ++n;
    std::uint64_t mag = 1;
    int first = 0;
    for (int k = 0; k < n - 1; ++k) {
      int x;
      if (k == 0)
        x = first = bit(d, top[n][0]);
      else if (k == 1)
        x = bit(d, top[n][1 + first]);
      else
        x = d.half();
      mag = (mag << 1) | std::uint64_t(x);
    }
    return negative ? -std::int64_t(mag) : std::int64_t(mag);
  }
};

// The quantisation table of the page, for the axis basis, with s = b/7.
struct PageSteps {
  double s;
  explicit PageSteps(float b) : s(double(b) / 7) {}
  double lambda() const { return 2 * s; }
  double sigma(double l) const {
    return std::clamp(3 * 2.718281828459045 * s / l, 1.0 / 65536, 0.25);
  }
  double centre(double l, double sigma_a) const {
    const double c = std::min(1.0, 6 * 1.6487212707001282 * s / (1.7320508075688772 * l));
    return std::max(c * sigma_a, 1.0 / 1048576);
  }
};

std::vector<Gaussian> page_functions(const Bytes& stream, std::uint64_t n, float budget) {
  PageDecoder d(stream);
  PageModel lambda, s1, s2, s3, mx, my, mz;
  PageModel* centre[3] = {&mx, &my, &mz};
  const PageSteps steps(budget);
  std::vector<Gaussian> out;
  double prev_l = 0, prev_mu[3] = {0.5, 0.5, 0.5};
  auto round = [](double v) { return std::int64_t(std::nearbyint(v)); };
  for (std::uint64_t j = 0; j < n; ++j) {
    Gaussian g;
    const std::int64_t kl = lambda.read(d);
    g.weight = float(double(kl) * steps.lambda());
    if (kl == 0) {
      out.push_back(g);
      continue;
    }
    const double l = double(std::abs(kl)) * steps.lambda();
    const double ds = steps.sigma(l);
    const std::int64_t k1 = round(prev_l / ds) + s1.read(d);
    const std::int64_t k2 = k1 + s2.read(d);
    const std::int64_t k3 = k2 + s3.read(d);
    prev_l = double(k1) * ds;
    const std::int64_t ks[3] = {k1, k2, k3};
    for (int a = 0; a < 3; ++a) g.sigma[a] = float(std::exp(double(ks[a]) * ds));
    for (int a = 0; a < 3; ++a) {
      const double dm = steps.centre(l, g.sigma[a]);
      const std::int64_t k = round(prev_mu[a] / dm) + centre[a]->read(d);
      g.center[a] = float(double(k) * dm);
      prev_mu[a] = g.center[a];
    }
    out.push_back(g);
  }
  return out;
}

// --------------------------------------------------------------------------------------------

Frame quantised_frame(std::uint32_t seed, std::size_t n, float budget) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const Quantiser q(budget, false);
  Frame f;
  f.type = FrameType::P;
  f.mode = Mode::Residual;
  f.time = 7;  // the step index: not stored
  f.offset = double(float(0.25));
  f.scale = double(float(3.5));
  f.budget = budget;
  f.stats = {0.04, 0.01, 0.049, 0.012, 1.5, 4096, 77, true};
  for (std::size_t i = 0; i < n; ++i) {
    Gaussian g;
    const double w = 0.05 + u(rng);  // none rounds to λ = 0, which is never stored
    g.weight = float(u(rng) < 0.5 ? -w : w);
    for (int a = 0; a < 3; ++a) {
      g.center[a] = float(u(rng));
      g.sigma[a] = float(0.01 + 0.2 * u(rng));
    }
    f.functions.push_back(q.snap(g));
  }
  return f;
}

TEST(FormatV3, AFrameDecodedByHandFromTheFormatPage) {
  const float budget = 0.025f;
  const Frame f = quantised_frame(1, 40, budget);
  const Bytes payload = encode_frame(f, 7, FrameFormat{3, false});
  Cursor c{payload};
  const std::uint8_t flags = c.u8();
  EXPECT_EQ(flags & 1, 1);         // P
  EXPECT_EQ((flags >> 1) & 3, 1);  // mode 1
  EXPECT_EQ(flags & 8, 8);         // met_threshold
  EXPECT_EQ(flags & 16, 0);        // time = step index: not stored
  EXPECT_EQ(flags & 32, 32);       // e^prev stored
  EXPECT_EQ(flags & 0xC0, 0);
  EXPECT_EQ(c.varint(), 7u);
  EXPECT_EQ(c.f32(), 0.25f);
  EXPECT_EQ(c.f32(), 3.5f);
  EXPECT_EQ(c.f32(), float(0.049));
  EXPECT_EQ(c.f32(), float(0.012));
  EXPECT_EQ(c.f32(), float(0.04));
  EXPECT_EQ(c.f32(), float(0.01));
  EXPECT_EQ(c.f32(), 1.5f);
  EXPECT_EQ(c.varint(), 4096u);
  EXPECT_EQ(c.varint(), 77u);
  EXPECT_EQ(c.varint(), 40u);
  EXPECT_EQ(c.f32(), budget);
  const Bytes stream(payload.begin() + std::ptrdiff_t(c.at), payload.end());
  const std::vector<Gaussian> by_hand = page_functions(stream, 40, budget);
  ASSERT_EQ(by_hand.size(), f.functions.size());
  for (std::size_t j = 0; j < by_hand.size(); ++j) {
    EXPECT_EQ(std::memcmp(&by_hand[j], &f.functions[j], sizeof(Gaussian)), 0) << "function " << j;
  }
  // And the library's own decoder gives the same frame back.
  const Frame back = decode_frame(payload, 7, FrameFormat{3, false}, "frame");
  EXPECT_EQ(back.functions.size(), 40u);
  EXPECT_EQ(back.time, 7.0);
  EXPECT_EQ(back.stats.evaluated, 77u);
  for (std::size_t j = 0; j < back.functions.size(); ++j)
    EXPECT_EQ(std::memcmp(&back.functions[j], &f.functions[j], sizeof(Gaussian)), 0);
}

TEST(FormatV3, AnEmptyFrameIs25BytesAndAStoredTimeIsKept) {
  Frame f;
  f.offset = 0, f.scale = 1;
  EXPECT_EQ(encode_frame(f, 0, FrameFormat{3, false}).size(), kMinFrameBytesV3);
  f.time = 0.5;
  const Frame back = decode_frame(encode_frame(f, 0, FrameFormat{3, false}), 0, {3, false}, "x");
  EXPECT_EQ(back.time, 0.5);
  EXPECT_EQ(back.stats.e_max_prev, -1);  // no previous step
}

TEST(FormatV3, EveryTruncationAndFlipOfAFrameIsOneErrorOrADifferentValidFrame) {
  const Frame f = quantised_frame(2, 25, 0.05f);
  const Bytes payload = encode_frame(f, 3, FrameFormat{3, false});
  // The decoder reads zeros past the stream's end (the encoder drops up to four trailing zero
  // bytes), so a cut of the last four bytes can decode to the same functions; any longer cut runs
  // past that and is refused. In a file, the section's length and checksum catch the rest.
  for (std::size_t n = 0; n + 4 < payload.size(); ++n) {
    const Bytes cut(payload.begin(), payload.begin() + std::ptrdiff_t(n));
    EXPECT_THROW((void)decode_frame(cut, 3, {3, false}, "cut"), Error) << n << " bytes";
  }
  // A flipped bit either fails a rule (one Error) or decodes to some other valid frame: in a
  // file the section checksum catches the latter (tests/io/container_corruption_test).
  for (std::size_t i = 0; i < payload.size() * 8; ++i) {
    Bytes b = payload;
    b[i / 8] ^= std::uint8_t(1u << (i % 8));
    try {
      (void)decode_frame(b, 3, {3, false}, "flip");
    } catch (const Error&) {
    }
  }
}

TEST(FormatV3, TheWriterRefusesFunctionsOffTheGridAndOffsetsThatAreNotFloat32) {
  Frame f = quantised_frame(3, 5, 0.05f);
  EXPECT_EQ(frame_problem(f, 1, {3, false}), "");
  Frame off = f;
  off.functions[2].center.x = std::nextafter(off.functions[2].center.x, 2.f);
  EXPECT_NE(frame_problem(off, 1, {3, false}).find("not on the quantisation grid"),
            std::string::npos);
  Frame scale = f;
  scale.scale = 0.1;  // not a float32 value
  EXPECT_NE(frame_problem(scale, 1, {3, false}).find("float32"), std::string::npos);
  Frame vanished = f;
  vanished.functions[1].weight = 0;
  EXPECT_NE(frame_problem(vanished, 1, {3, false}).find("λ = 0"), std::string::npos);
  Frame budget = f;
  budget.budget = 0;
  EXPECT_NE(frame_problem(budget, 1, {3, false}).find("budget"), std::string::npos);
}

TEST(RangeCoder, RoundTripsIntegersOfEveryMagnitudeAndBits) {
  std::mt19937_64 rng(5);
  std::vector<std::int64_t> values;
  for (int i = 0; i < 20000; ++i) {
    const int bits = int(rng() % 63);
    std::int64_t v = std::int64_t(rng() >> (64 - std::max(bits, 1)));
    if (bits == 0) v = 0;
    values.push_back(rng() % 2 ? v : -v);
  }
  values.push_back(std::numeric_limits<std::int64_t>::max());
  values.push_back(-std::numeric_limits<std::int64_t>::max());
  RangeEncoder enc;
  IntModel m[3];
  std::uint16_t p = kProbHalf;
  for (std::size_t i = 0; i < values.size(); ++i) {
    enc.integer(m[i % 3], values[i]);
    enc.bit(p, int(values[i] & 1));
  }
  const Bytes bytes = enc.finish();
  RangeDecoder dec(bytes);
  IntModel d[3];
  std::uint16_t q = kProbHalf;
  for (std::size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(dec.integer(d[i % 3]), values[i]) << i;
    ASSERT_EQ(dec.bit(q), int(values[i] & 1)) << i;
  }
  EXPECT_LE(dec.overrun(), 4u);
}

TEST(FunctionStream, AShortStreamOrAnImpossibleCountIsRefused) {
  const Frame f = quantised_frame(4, 200, 0.05f);
  const Quantiser q(f.budget, false);
  const Bytes stream = encode_functions(f.functions, q);
  EXPECT_EQ(decode_functions(stream, 200, q, "s").size(), 200u);
  const Bytes half(stream.begin(), stream.begin() + std::ptrdiff_t(stream.size() / 2));
  EXPECT_THROW((void)decode_functions(half, 200, q, "s"), Error);
  try {
    (void)decode_functions(stream, 1'000'000'000, q, "s");
    FAIL() << "a billion functions from " << stream.size() << " bytes";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot fit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace funcvol
