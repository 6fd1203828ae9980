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

#include "codec/format_page.h"
#include "funcvol/codec/frame_bytes.h"
#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/range_coder.h"
#include "funcvol/core/error.h"
#include "funcvol/core/quantiser.h"

namespace funcvol {
namespace {

using namespace page;  // NOLINT: the test reads the page

Frame quantised_frame(std::uint32_t seed, std::size_t n, float budget) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const Quantiser q(budget, QuantRules{});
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
  const Quantiser q(f.budget, QuantRules{});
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
