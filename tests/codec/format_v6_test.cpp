// Format version 6 read by hand from docs/FORMAT.md ("Version 6"): a group of frames — an
// I-frame, two update frames, a skip frame with a new offset, then a second I-frame — whose
// headers are read field by field and whose streams are decoded by the page's independent
// reading (codec/format_page.h) with models carried from frame to frame, the final shift 5 and
// σ's and μ's models chosen by λ;
// the lists they build are compared bit for bit with what was encoded. Also: what the header
// leaves out comes back from the context, a frame cannot be decoded without its group, and a
// cut or flipped frame is one clear error or another valid frame.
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
const FrameFormat kV6{6, false, kPoints};

bool same(const Gaussian& a, const Gaussian& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The group: frames 0–3 and the I-frame 4, with the list L(t) each leaves.
struct Group {
  float budget = 0.025f;
  Quantiser q{budget, QuantRules{}};
  std::vector<Frame> frames;
  std::vector<std::vector<Gaussian>> lists;

  Frame stats_frame(FrameType type, Mode mode, double offset, double scale) const {
    Frame f;
    f.type = type;
    f.mode = mode;
    f.offset = offset;
    f.scale = scale;
    f.budget = budget;
    f.stats = {0.07, 0.02, 0.049, 0.012, 1.5, kPoints, 0, true};
    return f;
  }
  // An update of the last list: `moved` refitted (moved a little), `gone` removed, `added` new.
  void update(std::vector<std::uint32_t> moved, std::uint32_t gone, std::size_t added,
              std::uint32_t seed) {
    const std::vector<Gaussian> before = lists.back();
    Frame f = stats_frame(FrameType::P, Mode::Update, double(0.25f), double(3.0f));
    f.base = std::uint32_t(before.size());
    std::vector<Gaussian> now = before;
    std::vector<bool> removed(before.size(), false);
    for (std::uint32_t j = 0; j < before.size(); ++j) {
      if (j == gone) {
        FunctionChange c;
        c.index = j;
        c.removed = true;
        f.changes.push_back(c);
        removed[j] = true;
      } else if (std::find(moved.begin(), moved.end(), j) != moved.end()) {
        Gaussian g = before[j];
        g.center.x += 0.013f, g.sigma.y *= 1.1f, g.weight *= 0.9f;
        g = q.snap(g);
        f.changes.push_back(replacement(j, before[j], g, q));
        now[j] = g;
      }
    }
    std::vector<Gaussian> kept;
    for (std::size_t j = 0; j < now.size(); ++j)
      if (!removed[j]) kept.push_back(now[j]);
    f.functions = random_functions(seed, added, q);
    kept.insert(kept.end(), f.functions.begin(), f.functions.end());
    f.stats.evaluated = std::uint32_t(kept.size());
    frames.push_back(f);
    lists.push_back(kept);
  }
  Group() {
    Frame i0 = stats_frame(FrameType::I, Mode::Independent, double(0.25f), double(3.5f));
    i0.stats.e_max_prev = i0.stats.e_rms_prev = -1;
    i0.functions = random_functions(1, 6, q);
    i0.stats.evaluated = 6;
    frames.push_back(i0);
    lists.push_back(i0.functions);
    update({1, 4}, 2, 2, 2);  // 6 → 7
    update({0}, 99, 1, 3);    // 7 → 8
    Frame skip = stats_frame(FrameType::P, Mode::Residual, double(0.5f), double(3.0f));
    skip.budget = 0;
    skip.stats.evaluated = 8;
    frames.push_back(skip);
    lists.push_back(lists.back());
    Frame i4 = stats_frame(FrameType::I, Mode::Reoptimise, double(0.5f), double(3.0f));
    i4.functions = random_functions(4, 5, q);
    i4.stats.evaluated = 5;
    frames.push_back(i4);
    lists.push_back(i4.functions);
    for (std::size_t t = 0; t < frames.size(); ++t) frames[t].time = double(t);  // not stored
  }
  std::vector<Bytes> encode() const {
    FrameContext context;
    std::vector<Bytes> out;
    for (std::size_t t = 0; t < frames.size(); ++t)
      out.push_back(encode_frame(frames[t], std::uint32_t(t), kV6, &context));
    return out;
  }
};

// The page's change-stream models (carried from update to update within a group).
struct PageChangeModels {
  PageModel::P changed[2], removed;
  PageModel delta[7];
};

constexpr int kLimit = 5;  // "the final adaptation shift 5"

TEST(FormatV6, AGroupDecodedByHandFromTheFormatPage) {
  const Group g;
  const std::vector<Bytes> payloads = g.encode();
  PageFunctionModels functions;  // the group's: fresh at frames 0 and 4
  PageChangeModels changes;
  std::vector<Gaussian> list;
  for (std::size_t t = 0; t < payloads.size(); ++t) {
    SCOPED_TRACE("frame " + std::to_string(t));
    const Frame& f = g.frames[t];
    const Bytes& payload = payloads[t];
    Cursor r{payload};
    const std::uint8_t flags = r.u8();
    const bool p = f.type == FrameType::P;
    EXPECT_EQ(flags & 1, p ? 1 : 0);
    EXPECT_EQ((flags >> 1) & 1, f.mode == Mode::Update || f.mode == Mode::Independent ? 1 : 0);
    EXPECT_EQ(flags & 4, 4);                 // met_threshold
    EXPECT_EQ(flags & 8, 0);                 // time = the index: not stored
    EXPECT_EQ(flags & 16, t == 0 ? 0 : 16);  // e^prev
    EXPECT_EQ(flags & 32, 0);                // points = META's
    EXPECT_EQ(flags & 128, 0);
    // No step index. The offset: always in I-frames, in P-frames where it changed (frame 3).
    const bool offset = !p || t == 3;
    EXPECT_EQ(flags & 64, offset ? 64 : 0);
    if (offset) EXPECT_EQ(r.f32(), float(f.offset));
    EXPECT_EQ(r.f32(), float(f.scale));
    EXPECT_GE(double(r.f32()), 0.049);  // e_max_curr, rounded up
    r.u8(), r.u8();                     // e_rms_curr
    if (t > 0) r.u8(), r.u8(), r.u8(), r.u8();
    EXPECT_EQ(r.varint(), 1500u);  // milliseconds
    const std::uint64_t n = r.varint();
    EXPECT_EQ(n, f.functions.size());
    // No `evaluated` and no base M.
    if (!p) {
      functions = PageFunctionModels{};
      changes = PageChangeModels{};
      list.clear();
    }
    if (n > 0 || f.mode == Mode::Update) EXPECT_EQ(r.f32(), g.budget);
    Bytes change_stream;
    if (f.mode == Mode::Update) {
      const std::uint64_t length = r.varint();
      ASSERT_LE(r.at + length, payload.size());
      change_stream.assign(payload.begin() + std::ptrdiff_t(r.at),
                           payload.begin() + std::ptrdiff_t(r.at + length));
      r.at += length;
      PageDecoder d(change_stream, kLimit);
      std::vector<Gaussian> next;
      int previous = 0;
      for (std::size_t j = 0; j < list.size(); ++j) {
        PageModel::P& c = changes.changed[previous];
        const int ch = d.bit(c.p, c.seen);
        previous = ch;
        if (!ch) {
          next.push_back(list[j]);
          continue;
        }
        if (d.bit(changes.removed.p, changes.removed.seen)) continue;
        std::int64_t k[7];
        for (int col = 0; col < 7; ++col) k[col] = changes.delta[col].read(d);
        next.push_back(page_change(list[j], k, g.budget));
      }
      list = next;
    }
    const Bytes stream(payload.begin() + std::ptrdiff_t(r.at), payload.end());
    if (n == 0) EXPECT_TRUE(stream.empty());
    if (n > 0) {
      if (t == 1) {
        // The carried models matter: fresh ones read the stream otherwise.
        PageFunctionModels fresh_models;
        const auto fresh = page_functions(stream, n, g.budget, &fresh_models);
        bool all_same = true;
        for (std::size_t j = 0; j < n; ++j) all_same = all_same && same(fresh[j], f.functions[j]);
        EXPECT_FALSE(all_same) << "fresh models decode the stream too: nothing is carried";
      }
      for (const Gaussian& x : page_functions(stream, n, g.budget, &functions)) list.push_back(x);
    }
    ASSERT_EQ(list.size(), g.lists[t].size());
    for (std::size_t j = 0; j < list.size(); ++j) EXPECT_TRUE(same(list[j], g.lists[t][j])) << j;
  }

  // The library, in order with one context, gives back every frame and what the header left out.
  FrameContext context;
  std::vector<Gaussian> built;
  for (std::size_t t = 0; t < payloads.size(); ++t) {
    const Frame back = decode_frame(payloads[t], t, kV6, "frame", &context);
    EXPECT_EQ(back.stats.evaluated, g.frames[t].stats.evaluated) << t;
    EXPECT_EQ(back.base, g.frames[t].base) << t;
    EXPECT_EQ(back.offset, g.frames[t].offset) << t;
    EXPECT_EQ(back.mode, g.frames[t].mode) << t;
    built = t == 0 || back.type == FrameType::I ? back.functions
                                                : next_list(built, back, QuantRules{}, "f");
    ASSERT_EQ(built.size(), g.lists[t].size());
    for (std::size_t j = 0; j < built.size(); ++j) EXPECT_TRUE(same(built[j], g.lists[t][j]));
  }
}

TEST(FormatV6, AFrameNeedsItsGroupAndTheContextItSays) {
  const Group g;
  const std::vector<Bytes> payloads = g.encode();
  auto has = [](const std::string& s, const char* what) {
    return s.find(what) != std::string::npos;
  };
  // A P-frame without the frames before it.
  FrameContext fresh;
  try {
    (void)decode_frame(payloads[1], 1, kV6, "frame 1", &fresh);
    ADD_FAILURE() << "a P-frame decoded without its group";
  } catch (const Error& e) {
    EXPECT_TRUE(has(e.what(), "no frame of its group was decoded before it")) << e.what();
  }
  EXPECT_FALSE(fresh.started);  // a failed decode leaves the context as it was
  // An I-frame decodes alone, whatever came before.
  FrameContext other;
  (void)decode_frame(payloads[0], 0, kV6, "frame 0", &other);
  const Frame i4 = decode_frame(payloads[4], 4, kV6, "frame 4", &other);
  ASSERT_EQ(i4.functions.size(), 5u);
  for (std::size_t j = 0; j < 5; ++j) EXPECT_TRUE(same(i4.functions[j], g.frames[4].functions[j]));
  // The writer refuses what the context contradicts.
  FrameContext context;
  (void)encode_frame(g.frames[0], 0, kV6, &context);
  Frame wrong = g.frames[1];
  wrong.stats.evaluated = 3;
  try {
    (void)encode_frame(wrong, 1, kV6, &context);
    ADD_FAILURE() << "a wrong evaluated count was written";
  } catch (const Error& e) {
    EXPECT_TRUE(has(e.what(), "says 3 functions are evaluated, but L(t) holds 7")) << e.what();
  }
  wrong = g.frames[1];
  wrong.base = 5;
  EXPECT_THROW((void)encode_frame(wrong, 1, kV6, &context), Error);
  EXPECT_EQ(context.list_size, 6u);  // unchanged by the refusals
  // A P-frame that stores its offset though it did not change is refused.
  Bytes stored = payloads[3];
  FrameContext before;
  for (std::size_t t = 0; t < 3; ++t) (void)decode_frame(payloads[t], t, kV6, "f", &before);
  FrameContext same_offset = before;
  same_offset.offset = double(0.5f);
  try {
    (void)decode_frame(stored, 3, kV6, "frame 3", &same_offset);
    ADD_FAILURE() << "an offset equal to the previous frame's was read";
  } catch (const Error& e) {
    EXPECT_TRUE(has(e.what(), "offset equal to the previous frame's")) << e.what();
  }
  // A skip frame: 17 bytes of payload with e^prev and its offset unchanged, 21 with a new offset
  // (one more for its 1500 ms, which take two varint bytes).
  EXPECT_EQ(payloads[3].size(), kMinFrameBytesV6 + 4 + 4 + 1);
  Frame skip = g.frames[3];
  skip.offset = double(0.25f);
  skip.stats.seconds = 0.1;
  FrameContext again = before;
  EXPECT_EQ(encode_frame(skip, 3, kV6, &again).size(), kMinFrameBytesV6 + 4);
}

TEST(FormatV6, EveryCutAndFlipOfAnUpdateFrameIsOneErrorOrAnotherValidFrame) {
  const Group g;
  const std::vector<Bytes> payloads = g.encode();
  FrameContext after0;
  (void)decode_frame(payloads[0], 0, kV6, "frame 0", &after0);
  const Bytes& payload = payloads[1];
  for (std::size_t n = 0; n + 4 < payload.size(); ++n) {
    const Bytes cut(payload.begin(), payload.begin() + std::ptrdiff_t(n));
    FrameContext c = after0;
    EXPECT_THROW((void)decode_frame(cut, 1, kV6, "cut", &c), Error) << n << " bytes";
  }
  std::size_t valid = 0;
  for (std::size_t i = 0; i < payload.size() * 8; ++i) {
    Bytes b = payload;
    b[i / 8] ^= std::uint8_t(1u << (i % 8));
    FrameContext c = after0;
    try {
      const Frame f = decode_frame(b, 1, kV6, "flip", &c);
      if (f.type == FrameType::P) (void)next_list(g.lists[0], f, QuantRules{}, "flip");
      ++valid;
    } catch (const Error&) {
    }
  }
  EXPECT_LT(valid, payload.size() * 8);
}

}  // namespace
}  // namespace funcvol
