// Format version 4 read by hand from docs/FORMAT.md ("Version 4"): an update frame's header, its
// change stream and its function stream decoded by the page's independent reading
// (codec/format_page.h), the changed functions rebuilt from the page's rules and compared bit for
// bit with what was encoded. Also: skip frames are as small as the page says, the statistics are
// rounded up, and a cut or flipped frame is one clear error or another valid frame.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "codec/format_page.h"
#include "funcvol/codec/frame_bytes.h"
#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"
#include "funcvol/core/quantiser.h"

namespace funcvol {
namespace {

using namespace page;  // NOLINT: the test reads the page

constexpr std::uint64_t kPoints = 4096;  // META's points_per_step in these frames
const FrameFormat kAxis{4, false, kPoints};

bool same(const Gaussian& a, const Gaussian& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// An update frame on a list of 12: functions 2, 3 and 9 refitted (moved a little), 5 removed,
// three appended.
struct UpdateCase {
  float budget = 0.025f;
  Quantiser q{budget, QuantRules{}};
  std::vector<Gaussian> before = random_functions(1, 12, q);
  std::vector<Gaussian> now = before;  // what L(t) is, by construction
  Frame frame;
  UpdateCase() {
    frame.type = FrameType::P;
    frame.mode = Mode::Update;
    frame.time = 7;  // the step index it is encoded as: not stored
    frame.offset = double(0.25f);
    frame.scale = double(3.5f);
    frame.budget = budget;
    frame.base = 12;
    frame.stats = {0.07, 0.02, 0.049, 0.012, 1.5, kPoints, 0, true};
    for (std::uint32_t j : {2u, 3u, 9u}) {
      Gaussian g = before[j];
      g.center.x += 0.013f, g.sigma.y *= 1.1f, g.weight *= 0.9f;
      g = q.snap(g);
      frame.changes.push_back(replacement(j, before[j], g, q));
      now[j] = g;
    }
    FunctionChange removal;
    removal.index = 5;
    removal.removed = true;
    frame.changes.insert(frame.changes.begin() + 2, removal);  // keeps indices increasing
    now.erase(now.begin() + 5);
    frame.functions = random_functions(2, 3, q);
    now.insert(now.end(), frame.functions.begin(), frame.functions.end());
    frame.stats.evaluated = std::uint32_t(now.size());
  }
};

TEST(FormatV4, AnUpdateFrameDecodedByHandFromTheFormatPage) {
  const UpdateCase c;
  const Bytes payload = encode_frame(c.frame, 7, kAxis);
  Cursor r{payload};
  const std::uint8_t flags = r.u8();
  EXPECT_EQ(flags & 1, 1);         // P
  EXPECT_EQ((flags >> 1) & 7, 4);  // mode 4
  EXPECT_EQ(flags & 16, 16);       // met_threshold
  EXPECT_EQ(flags & 32, 0);        // time = step index: not stored
  EXPECT_EQ(flags & 64, 64);       // e^prev stored
  EXPECT_EQ(flags & 128, 0);       // points = META's points_per_step: not stored
  EXPECT_EQ(r.varint(), 7u);
  EXPECT_EQ(r.f32(), 0.25f);
  EXPECT_EQ(r.f32(), 3.5f);
  // e_max_curr: the float32 at or just above; the rest bfloat16 at or just above (8 bits).
  const float e_max = r.f32();
  EXPECT_GE(double(e_max), 0.049);
  EXPECT_LT(double(std::nextafter(e_max, 0.f)), 0.049);
  auto bf16 = [&](double measured) {
    const std::uint32_t high = std::uint32_t(r.u8()) | std::uint32_t(r.u8()) << 8;
    const double v = double(std::bit_cast<float>(high << 16));
    EXPECT_GE(v, measured);
    EXPECT_LT(v, measured * (1 + 1.0 / 128));
  };
  bf16(0.012);                          // e_rms_curr
  bf16(0.07);                           // e_max_prev
  bf16(0.02);                           // e_rms_prev
  EXPECT_EQ(r.varint(), 1500u);         // milliseconds
  EXPECT_EQ(r.varint(), c.now.size());  // evaluated = |L(t)|
  EXPECT_EQ(r.varint(), 3u);            // n
  EXPECT_EQ(r.varint(), 12u);           // base M
  EXPECT_EQ(r.f32(), c.budget);
  const std::uint64_t length = r.varint();
  ASSERT_LE(r.at + length, payload.size());
  const Bytes changes(payload.begin() + std::ptrdiff_t(r.at),
                      payload.begin() + std::ptrdiff_t(r.at + length));
  const Bytes functions(payload.begin() + std::ptrdiff_t(r.at + length), payload.end());

  // The change stream: per function of L(t−1), changed (by whether the one before changed),
  // removed, then the seven deltas of the axis basis, each kind with its own model.
  PageDecoder d(changes);
  PageModel::P changed[2], removed;
  PageModel delta[7];
  std::vector<Gaussian> list;
  int previous = 0;
  for (std::size_t j = 0; j < 12; ++j) {
    const int ch = d.bit(changed[previous].p, changed[previous].seen);
    previous = ch;
    if (!ch) {
      list.push_back(c.before[j]);
      continue;
    }
    if (d.bit(removed.p, removed.seen)) continue;
    std::int64_t k[7];
    for (int col = 0; col < 7; ++col) k[col] = delta[col].read(d);
    list.push_back(page_change(c.before[j], k, c.budget));
  }
  for (const Gaussian& g : page_functions(functions, 3, c.budget)) list.push_back(g);
  ASSERT_EQ(list.size(), c.now.size());
  for (std::size_t j = 0; j < list.size(); ++j) EXPECT_TRUE(same(list[j], c.now[j])) << j;

  // And the library builds the same L(t) from its own decode.
  const Frame back = decode_frame(payload, 7, kAxis, "frame");
  ASSERT_EQ(back.changes.size(), 4u);
  EXPECT_TRUE(back.changes[2].removed);
  const std::vector<Gaussian> built = next_list(c.before, back, QuantRules{}, "frame");
  ASSERT_EQ(built.size(), c.now.size());
  for (std::size_t j = 0; j < built.size(); ++j) EXPECT_TRUE(same(built[j], c.now[j])) << j;
}

TEST(FormatV4, ASkipFrameIs19To23BytesAndWhatItLeavesOutComesFromMeta) {
  Frame skip;
  skip.type = FrameType::P;
  skip.mode = Mode::Residual;
  skip.offset = 0, skip.scale = 1;
  skip.time = 3;
  skip.stats.points = kPoints;
  skip.stats.evaluated = 40;
  skip.stats.e_max_prev = -1;
  skip.stats.e_rms_prev = -1;
  EXPECT_EQ(encode_frame(skip, 3, kAxis).size(), kMinFrameBytesV4);
  skip.stats.e_max_prev = skip.stats.e_max_curr = 0.03;
  skip.stats.e_rms_prev = skip.stats.e_rms_curr = 0.01;
  const Bytes bytes = encode_frame(skip, 3, kAxis);
  EXPECT_EQ(bytes.size(), kMinFrameBytesV4 + 4);
  const Frame back = decode_frame(bytes, 3, kAxis, "skip");
  EXPECT_EQ(back.stats.points, kPoints);
  EXPECT_EQ(back.time, 3.0);
  EXPECT_EQ(std::string(frame_kind(back)), "skip");
  // A point count other than META's, and a time other than the index, are stored and kept.
  skip.stats.points = 17;
  skip.time = 3.25;
  const Frame other = decode_frame(encode_frame(skip, 3, kAxis), 3, kAxis, "skip");
  EXPECT_EQ(other.stats.points, 17u);
  EXPECT_EQ(other.time, 3.25);
}

TEST(FormatV4, StatisticsAreRoundedUpToTheNearestStoredValue) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> exponent(-40, 38.5);  // to the largest bfloat16
  for (int i = 0; i < 20000; ++i) {
    const double v = std::pow(10.0, exponent(rng));
    const std::uint16_t h = bfloat16_up(v);
    EXPECT_GE(from_bfloat16(h), v);
    EXPECT_LT(from_bfloat16(std::uint16_t(h - 1)), v) << v;  // the smallest that is ≥ v
    const float f = float32_up(v);
    EXPECT_GE(double(f), v);
    EXPECT_LT(double(std::nextafter(f, 0.f)), v);
  }
  EXPECT_EQ(bfloat16_up(0), 0);
  EXPECT_EQ(bfloat16_up(1e39), 0x7F7F);  // past float32: the largest finite, as the page says
  EXPECT_EQ(from_bfloat16(bfloat16_up(1.0)), 1.0);            // exact values stay
  EXPECT_EQ(from_bfloat16(bfloat16_up(101325.0)), 101376.0);  // a pressure in Pa: no clamp
}

TEST(FormatV4, EveryCutAndFlipOfAnUpdateFrameIsOneErrorOrAnotherValidFrame) {
  const UpdateCase c;
  const Bytes payload = encode_frame(c.frame, 7, kAxis);
  // As in version 3, the last four bytes of the function stream may be zeros the decoder
  // supplies; every longer cut is refused.
  for (std::size_t n = 0; n + 4 < payload.size(); ++n) {
    const Bytes cut(payload.begin(), payload.begin() + std::ptrdiff_t(n));
    EXPECT_THROW((void)decode_frame(cut, 7, kAxis, "cut"), Error) << n << " bytes";
  }
  std::size_t valid = 0;
  for (std::size_t i = 0; i < payload.size() * 8; ++i) {
    Bytes b = payload;
    b[i / 8] ^= std::uint8_t(1u << (i % 8));
    try {
      const Frame f = decode_frame(b, 7, kAxis, "flip");
      // A frame that decodes either builds a list from L(t−1) or says why it cannot.
      (void)next_list(c.before, f, QuantRules{}, "flip");
      ++valid;
    } catch (const Error&) {
    }
  }
  EXPECT_LT(valid, payload.size() * 8);
}

TEST(FormatV4, TheFrameRulesOfMode4) {
  const UpdateCase c;
  EXPECT_EQ(frame_problem(c.frame, 7, kAxis), "");
  auto problem = [&](auto edit) {
    Frame f = c.frame;
    edit(f);
    return frame_problem(f, 7, kAxis);
  };
  auto has = [](const std::string& s, const char* what) {
    return s.find(what) != std::string::npos;
  };
  EXPECT_TRUE(has(problem([](Frame& f) { f.type = FrameType::I; }), "cannot have mode 4"));
  EXPECT_TRUE(has(problem([](Frame& f) { f.changes.clear(); }), "changes no function"));
  EXPECT_TRUE(
      has(problem([](Frame& f) { std::swap(f.changes[0], f.changes[1]); }), "increasing index"));
  EXPECT_TRUE(has(problem([](Frame& f) { f.changes.back().index = 12; }), "below the base 12"));
  EXPECT_TRUE(has(problem([](Frame& f) { f.budget = 0; }), "budget"));
  EXPECT_TRUE(has(problem([](Frame& f) { f.mode = Mode::Residual; }), "holds changes"));
  Frame v3 = c.frame;
  EXPECT_TRUE(has(frame_problem(v3, 7, {3, false}), "mode 4 is not 1 to 3 (format version 3)"));
  // A list of another length than the base is refused when the list is built.
  Frame wrong = c.frame;
  wrong.base = 11;
  try {
    (void)next_list(c.before, wrong, QuantRules{}, "frame 1");
    ADD_FAILURE() << "a base of 11 applied to a list of 12";
  } catch (const Error& e) {
    EXPECT_TRUE(has(e.what(), "changes a list of 11 functions, but the step before has 12"))
        << e.what();
  }
}

}  // namespace
}  // namespace funcvol
