// Format version 7 read and written by hand from docs/FORMAT.md ("Version 7"): the version-6 file
// of the fuzz corpus (12 steps in two groups: skip, residual and update frames) written again as
// version 7 holds exactly its FRAM payloads, a group's one after another in a GRUP section, and
// INDX gives their lengths; the frames read back bit for bit. Files put together by hand (valid
// checksums) whose groups do not start with their I-frame, or whose INDX disagrees with them, are
// refused with one line naming the frame or the section. Version 9 ("Version 9"), the same way:
// t5v7.fvol's frames rewritten by hand with each P-frame's scale and statistics as differences
// are what the writer writes for version 9, they read back as the same numbers, and a difference
// that leaves its bit pattern's range is refused.
#include <gtest/gtest.h>
#include <xxhash.h>

#include <cstring>
#include <functional>

#include "codec/format_page.h"
#include "io/container_fixture.h"

namespace funcvol::test {
namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Version 3's framing, by hand: tag, LEB128 length, payload, XXH32.
struct Compact {
  std::uint32_t tag = 0;
  Bytes payload;
};

// A varint at `at` (moved past it), read as the format page's own reading does.
std::uint64_t read_varint(const Bytes& b, std::size_t& at) {
  page::Cursor c{b, at};
  const std::uint64_t v = c.varint();
  at = c.at;
  return v;
}

void put_varint(Bytes& b, std::uint64_t v) {
  for (; v >= 0x80; v >>= 7) b.push_back(std::uint8_t(v | 0x80));
  b.push_back(std::uint8_t(v));
}

std::uint32_t tag(const char (&name)[5]) {
  return std::uint32_t(std::uint8_t(name[0])) | std::uint32_t(std::uint8_t(name[1])) << 8 |
         std::uint32_t(std::uint8_t(name[2])) << 16 | std::uint32_t(std::uint8_t(name[3])) << 24;
}

// The sections between the 12-byte header and the 16-byte footer, each checksum checked.
std::vector<Compact> compact_sections(const Bytes& b) {
  std::vector<Compact> out;
  std::size_t at = 12;
  while (at + 16 < b.size()) {
    Compact s;
    s.tag = load_u32(b, at);
    at += 4;
    const std::uint64_t length = read_varint(b, at);
    s.payload.assign(b.begin() + std::ptrdiff_t(at), b.begin() + std::ptrdiff_t(at + length));
    at += length;
    EXPECT_EQ(load_u32(b, at), XXH32(s.payload.data(), s.payload.size(), 0));
    at += 4;
    out.push_back(std::move(s));
  }
  EXPECT_EQ(at + 16, b.size());
  return out;
}

// A whole file: header of `version`, the sections, the footer (INDX is the last section).
Bytes file_of(std::uint32_t version, const std::vector<Compact>& sections) {
  Bytes b = {'F', 'V', 'O', 'L', '\r', '\n', 0x1a, '\n', 0, 0, 0, 0};
  store_le(b, 8, version, 4);
  std::uint64_t index_at = 0;
  for (const Compact& s : sections) {
    index_at = b.size();
    for (int k = 0; k < 4; ++k) b.push_back(std::uint8_t(s.tag >> (8 * k)));
    put_varint(b, s.payload.size());
    b.insert(b.end(), s.payload.begin(), s.payload.end());
    const std::uint32_t h = XXH32(s.payload.data(), s.payload.size(), 0);
    for (int k = 0; k < 4; ++k) b.push_back(std::uint8_t(h >> (8 * k)));
  }
  for (int k = 0; k < 8; ++k) b.push_back(std::uint8_t(index_at >> (8 * k)));
  for (char c : std::string("FVOLEND\n")) b.push_back(std::uint8_t(c));
  return b;
}

// Where a version-6 FRAM payload stores its budget (docs/FORMAT.md, "FRAM — one frame (version
// 6)"), or npos where it quantises nothing and stores none.
std::size_t budget_at(const Bytes& f) {
  const std::uint8_t flags = f.at(0);
  std::size_t at = 1;
  if (flags & 8) at += 8;                    // time
  if (flags & 64) at += 4;                   // offset
  at += 4 + 4 + 2;                           // scale, e_max_curr, e_rms_curr
  if (flags & 16) at += 4;                   // e^prev
  (void)read_varint(f, at);                  // milliseconds
  if (flags & 32) (void)read_varint(f, at);  // points
  const std::uint64_t n = read_varint(f, at);
  const bool update = (flags & 1) && (flags & 2);
  return n > 0 || update ? at : std::string::npos;
}

// A group's version-6 payloads as version 7 holds them: a P-frame's budget left out where it
// equals the group's last (bit for bit), else flagged by bit 7.
std::vector<Bytes> as_version7(std::vector<Bytes> frames) {
  std::uint32_t last = 0;
  bool have = false;
  for (Bytes& f : frames) {
    const std::size_t at = budget_at(f);
    if (at == std::string::npos) continue;
    const std::uint32_t budget = load_u32(f, at);
    if (f[0] & 1) {
      if (have && budget == last)
        f.erase(f.begin() + std::ptrdiff_t(at), f.begin() + std::ptrdiff_t(at + 4));
      else
        f[0] |= 0x80;
    }
    last = budget;
    have = true;
  }
  return frames;
}

// Groups of frame payloads as a version-7 file: META, a GRUP per group, INDX.
Bytes version7(const Bytes& meta, const std::vector<std::vector<Bytes>>& groups) {
  std::vector<Compact> sections = {{tag("META"), meta}};
  Compact index{tag("INDX"), {}};
  put_varint(index.payload, groups.size());
  for (const std::vector<Bytes>& frames : groups) {
    Compact g{tag("GRUP"), {}};
    put_varint(index.payload, frames.size());
    for (const Bytes& f : frames) {
      g.payload.insert(g.payload.end(), f.begin(), f.end());
      put_varint(index.payload, f.size());
    }
    sections.push_back(std::move(g));
  }
  sections.push_back(std::move(index));
  return file_of(7, sections);
}

// A version-7 or -9 file's frame payloads, group by group, cut out of its GRUP sections at the
// lengths its INDX (the last section) gives.
std::vector<std::vector<Bytes>> grouped_frames(const std::vector<Compact>& s) {
  std::vector<std::vector<Bytes>> groups;
  const Bytes& index = s.back().payload;
  std::size_t at = 0;
  const std::uint64_t group_count = read_varint(index, at);
  for (std::uint64_t g = 0; g < group_count; ++g) {
    std::vector<Bytes>& frames = groups.emplace_back();
    const std::uint64_t count = read_varint(index, at);
    std::size_t start = 0;
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::uint64_t length = read_varint(index, at);
      const Bytes& group = s.at(1 + g).payload;
      frames.emplace_back(group.begin() + std::ptrdiff_t(start),
                          group.begin() + std::ptrdiff_t(start + length));
      start += length;
    }
  }
  return groups;
}

class FormatV7 : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path v6 = fs::path(FUNCVOL_SOURCE_DIR) / "fuzz/corpus/container/t5v6.fvol";
    const Bytes b6 = read_bytes(v6);
    ASSERT_EQ(load_u32(b6, 8), 6u);
    for (Compact& s : compact_sections(b6)) {
      if (s.tag == tag("META")) meta = s.payload;
      if (s.tag != tag("FRAM")) continue;
      // A group starts at each I-frame (flags bit 0 clear).
      if ((s.payload.at(0) & 1) == 0) groups.emplace_back();
      groups.back().push_back(std::move(s.payload));
    }
    ASSERT_EQ(groups.size(), 2u);
    for (std::vector<Bytes>& g : groups) g = as_version7(g);
    original = read_sequence(v6);
    Sequence again = original;
    again.info.settings.format_version = 7;
    write_sequence(dir / "v7.fvol", again, false);
  }
  TempDir dir;
  Bytes meta;
  std::vector<std::vector<Bytes>> groups;  // the version-6 file's FRAM payloads as version 7's
  Sequence original;
};

TEST_F(FormatV7, AGroupIsItsFramePayloadsInOneSectionAndIndexGivesTheirLengths) {
  const Bytes b = read_bytes(dir / "v7.fvol");
  EXPECT_EQ(load_u32(b, 8), 7u);
  const std::vector<Compact> s = compact_sections(b);
  ASSERT_EQ(s.size(), 1 + groups.size() + 1);
  EXPECT_EQ(s[0].tag, tag("META"));
  EXPECT_EQ(s[0].payload, meta);  // META does not change with the version
  for (std::size_t g = 0; g < groups.size(); ++g) {
    EXPECT_EQ(s[1 + g].tag, tag("GRUP"));
    Bytes joined;
    for (const Bytes& f : groups[g]) joined.insert(joined.end(), f.begin(), f.end());
    EXPECT_EQ(s[1 + g].payload, joined) << "group " << g;
  }
  const Compact& index = s.back();
  EXPECT_EQ(index.tag, tag("INDX"));
  std::size_t at = 0;
  EXPECT_EQ(read_varint(index.payload, at), groups.size());
  for (const std::vector<Bytes>& frames : groups) {
    EXPECT_EQ(read_varint(index.payload, at), frames.size());
    for (const Bytes& f : frames) EXPECT_EQ(read_varint(index.payload, at), f.size());
  }
  EXPECT_EQ(at, index.payload.size());
  // The footer points at INDX.
  EXPECT_EQ(load_u64(b, b.size() - 16), b.size() - 16 - 4 - 1 - index.payload.size() - 4);
  // What a file built by hand from the page holds is what the writer wrote.
  EXPECT_EQ(version7(meta, groups), b);
  // 10 bytes or more of framing per frame, less a section per group: smaller.
  EXPECT_LT(b.size() + 8 * (original.frames.size() - groups.size()),
            read_bytes(fs::path(FUNCVOL_SOURCE_DIR) / "fuzz/corpus/container/t5v6.fvol").size());
}

// The encoder quantises a P-frame with its group's last budget where its own is near it, so the
// file leaves most P-frames' budgets out: t5v7.fvol, written by `funcvol encode`.
TEST_F(FormatV7, TheEncoderCarriesTheBudgetAndItReadsBack) {
  const fs::path file = fs::path(FUNCVOL_SOURCE_DIR) / "fuzz/corpus/container/t5v7.fvol";
  const Bytes b = read_bytes(file);
  ASSERT_EQ(load_u32(b, 8), 7u);
  const std::vector<Compact> s = compact_sections(b);
  const std::vector<std::vector<Bytes>> groups = grouped_frames(s);
  ASSERT_EQ(s.size(), groups.size() + 2);
  const Sequence seq = read_sequence(file);
  std::size_t t = 0, carried = 0;
  for (const std::vector<Bytes>& frames : groups) {
    for (std::size_t k = 0; k < frames.size(); ++k, ++t) {
      const Bytes& f = frames[k];
      const Frame& frame = seq.frames.at(t);
      const bool quantises = !frame.functions.empty() || frame.mode == Mode::Update;
      if (!(f[0] & 1) || !quantises) {
        EXPECT_EQ(f[0] & 0x80, 0) << "frame " << t;
        continue;
      }
      if (f[0] & 0x80) continue;  // stored: a budget of its own
      ++carried;                  // its budget is the one of the frame before that quantised
      std::size_t before = t;
      while (seq.frames[--before].functions.empty() && seq.frames[before].mode != Mode::Update) {
      }
      EXPECT_EQ(frame.budget, seq.frames[before].budget) << "frame " << t;
    }
  }
  EXPECT_GT(carried, 0u);
  EXPECT_EQ(t, seq.frames.size());
}

TEST_F(FormatV7, FramesReadBackBitForBitInAnyOrder) {
  ContainerReader reader(dir / "v7.fvol");
  ASSERT_EQ(reader.frame_count(), original.frames.size());
  EXPECT_EQ(reader.format_version(), 7u);
  std::vector<std::size_t> order;
  for (std::size_t t = 0; t < original.frames.size(); ++t) order.push_back(t);
  for (std::size_t t = original.frames.size(); t-- > 0;) order.push_back(t);
  for (std::size_t t : {7u, 3u, 9u, 10u, 0u, 11u}) order.push_back(t);
  for (std::size_t t : order) {
    const Frame f = reader.read_frame(t);
    const Frame& want = original.frames[t];
    EXPECT_EQ(f.type, want.type) << t;
    EXPECT_EQ(f.mode, want.mode) << t;
    EXPECT_EQ(f.stats.evaluated, want.stats.evaluated) << t;
    EXPECT_EQ(f.changes.size(), want.changes.size()) << t;
    ASSERT_EQ(f.functions.size(), want.functions.size()) << t;
    for (std::size_t j = 0; j < f.functions.size(); ++j)
      EXPECT_EQ(std::memcmp(&f.functions[j], &want.functions[j], sizeof(Gaussian)), 0) << t;
  }
  // frame_bytes: each frame's payload.
  std::size_t at = 0;
  for (const std::vector<Bytes>& frames : groups)
    for (const Bytes& payload : frames) EXPECT_EQ(reader.frame_bytes(at++), payload.size());
}

TEST_F(FormatV7, GroupsThatDoNotStartAtTheirIFrameOrDisagreeWithTheIndexAreRefused) {
  auto message = [&](const Bytes& b) {
    write_bytes(dir / "bad.fvol", b);
    std::string m = read_error(dir / "bad.fvol");
    EXPECT_TRUE(m.empty() || m.rfind((dir / "bad.fvol").string() + ": ", 0) == 0) << m;
    return m;
  };
  // The two groups in one section: the second I-frame is inside it.
  std::vector<std::vector<Bytes>> one = {groups[0]};
  one[0].insert(one[0].end(), groups[1].begin(), groups[1].end());
  const std::size_t second = groups[0].size();
  EXPECT_TRUE(contains(message(version7(meta, one)),
                       "frame " + std::to_string(second) + " is an I-frame inside GRUP 0"));
  // The first group cut after its I-frame: the next section opens with a P-frame.
  std::vector<std::vector<Bytes>> cut = {
      {groups[0][0]}, {groups[0].begin() + 1, groups[0].end()}, groups[1]};
  EXPECT_TRUE(contains(message(version7(meta, cut)), "frame 1 opens GRUP 1 but is a P-frame"));
  // INDX (checksum made right) with a frame's length one byte short, and with a group too many.
  const Bytes good = read_bytes(dir / "v7.fvol");
  const std::vector<Compact> s = compact_sections(good);
  ASSERT_EQ(message(good), "");
  auto with_index = [&](std::uint64_t group_count, std::uint64_t first_length_less) {
    std::vector<Compact> patched = s;
    Bytes& index = patched.back().payload;
    index.clear();
    put_varint(index, group_count);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      put_varint(index, groups[g].size());
      for (std::size_t k = 0; k < groups[g].size(); ++k)
        put_varint(index, groups[g][k].size() - (g == 0 && k == 0 ? first_length_less : 0));
    }
    return file_of(7, patched);
  };
  EXPECT_EQ(with_index(groups.size(), 0), good);
  EXPECT_TRUE(contains(message(with_index(groups.size(), 1)),
                       "section INDX gives GRUP 0 frames of " +
                           std::to_string(s[1].payload.size() - 1) + " bytes, its payload is " +
                           std::to_string(s[1].payload.size())));
  EXPECT_TRUE(contains(message(with_index(3, 0)),
                       "section INDX lists 3 groups of frames, the file holds 2"));
  // A FRAM section in a version-7 file, and a GRUP section in a version-6 one.
  {
    std::vector<Compact> patched = s;
    patched[1].tag = tag("FRAM");
    EXPECT_TRUE(contains(message(file_of(7, patched)), "unexpected section 'FRAM'"));
    EXPECT_TRUE(contains(message(file_of(6, s)), "unexpected section 'GRUP'"));
  }
  // Version 8 is version 7 for the oriented basis only: this axis-aligned file called 8 is refused.
  EXPECT_TRUE(
      contains(message(file_of(8, s)), "settings.basis is axis but the file is format version 8"));
}

// Version 9 by hand: a P-frame's scale (f32), e_max_curr (f32), e_rms_curr and e^prev (bf16) as
// zigzag varints of their bit patterns' differences from the frame before's (e^prev: 0 where it
// stored none); I-frames as in version 7.
std::uint32_t load_u16(const Bytes& b, std::size_t at) {
  return std::uint32_t(b.at(at)) | std::uint32_t(b.at(at + 1)) << 8;
}

void put_difference(Bytes& b, std::uint32_t now, std::uint32_t before) {
  const std::int64_t d = std::int64_t(now) - std::int64_t(before);
  put_varint(b, d >= 0 ? std::uint64_t(d) * 2 : std::uint64_t(-d) * 2 - 1);
}

std::vector<Bytes> as_version9(const std::vector<Bytes>& frames) {
  std::vector<Bytes> out;
  std::uint32_t before[5] = {};  // scale, e_max_curr, e_rms_curr, e_max_prev, e_rms_prev
  for (const Bytes& f : frames) {
    const std::uint8_t flags = f.at(0);
    std::size_t at = 1;
    if (flags & 8) at += 8;   // time
    if (flags & 64) at += 4;  // offset
    std::uint32_t now[5] = {load_u32(f, at), load_u32(f, at + 4), load_u16(f, at + 8), 0, 0};
    std::size_t stats_end = at + 10;
    if (flags & 16) {  // e^prev
      now[3] = load_u16(f, at + 10);
      now[4] = load_u16(f, at + 12);
      stats_end += 4;
    }
    Bytes g(f.begin(), f.begin() + std::ptrdiff_t(at));
    if (flags & 1) {
      for (int k = 0; k < ((flags & 16) ? 5 : 3); ++k) put_difference(g, now[k], before[k]);
    } else {
      g.insert(g.end(), f.begin() + std::ptrdiff_t(at), f.begin() + std::ptrdiff_t(stats_end));
    }
    g.insert(g.end(), f.begin() + std::ptrdiff_t(stats_end), f.end());
    std::copy(now, now + 5, before);
    out.push_back(std::move(g));
  }
  return out;
}

class FormatV9 : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path v7 = fs::path(FUNCVOL_SOURCE_DIR) / "fuzz/corpus/container/t5v7.fvol";
    const Bytes b7 = read_bytes(v7);
    ASSERT_EQ(load_u32(b7, 8), 7u);
    const std::vector<Compact> s = compact_sections(b7);
    meta = s.front().payload;
    groups = grouped_frames(s);
    original = read_sequence(v7);
    Sequence again = original;
    again.info.settings.format_version = 9;
    write_sequence(dir / "v9.fvol", again, false);
  }
  // The groups as version 9 holds them, in a file put together by hand.
  Bytes by_hand() const {
    std::vector<std::vector<Bytes>> v9;
    for (const std::vector<Bytes>& g : groups) v9.push_back(as_version9(g));
    Bytes b = version7(meta, v9);
    store_le(b, 8, 9, 4);
    return b;
  }
  TempDir dir;
  Bytes meta;
  std::vector<std::vector<Bytes>> groups;  // t5v7.fvol's frame payloads
  Sequence original;
};

TEST_F(FormatV9, APFramesStatisticsAreDifferencesFromTheFrameBefore) {
  const Bytes b = read_bytes(dir / "v9.fvol");
  EXPECT_EQ(load_u32(b, 8), 9u);
  EXPECT_EQ(by_hand(), b);
  // ~6 bytes fewer per P-frame (12 steps in two groups).
  const std::size_t v7 =
      read_bytes(fs::path(FUNCVOL_SOURCE_DIR) / "fuzz/corpus/container/t5v7.fvol").size();
  std::printf("[ measured ] t5v7.fvol: %zu bytes in version 7, %zu in version 9\n", v7, b.size());
  EXPECT_LT(b.size() + 4 * (original.frames.size() - groups.size()), v7);
}

TEST_F(FormatV9, FramesReadBackWithTheSameNumbers) {
  ContainerReader reader(dir / "v9.fvol");
  ASSERT_EQ(reader.frame_count(), original.frames.size());
  EXPECT_EQ(reader.format_version(), 9u);
  for (std::size_t t : {11u, 0u, 7u, 3u, 4u, 5u, 10u}) {
    const Frame f = reader.read_frame(t);
    const Frame& want = original.frames[t];
    EXPECT_EQ(f.scale, want.scale) << t;
    EXPECT_EQ(f.stats.e_max_curr, want.stats.e_max_curr) << t;
    EXPECT_EQ(f.stats.e_rms_curr, want.stats.e_rms_curr) << t;
    EXPECT_EQ(f.stats.e_max_prev, want.stats.e_max_prev) << t;
    EXPECT_EQ(f.stats.e_rms_prev, want.stats.e_rms_prev) << t;
    EXPECT_EQ(f.stats.seconds, want.stats.seconds) << t;
    EXPECT_EQ(reader.function_count(t), want.functions.size()) << t;  // from the header alone
    ASSERT_EQ(f.functions.size(), want.functions.size()) << t;
    for (std::size_t j = 0; j < f.functions.size(); ++j)
      EXPECT_EQ(std::memcmp(&f.functions[j], &want.functions[j], sizeof(Gaussian)), 0) << t;
  }
}

TEST_F(FormatV9, ADifferenceOutsideItsBitPatternIsRefused) {
  auto message = [&](const Bytes& b) {
    write_bytes(dir / "bad.fvol", b);
    return read_error(dir / "bad.fvol");
  };
  ASSERT_EQ(message(by_hand()), "");
  // Frame 1 (a P-frame) with its scale's difference replaced to take the pattern below 0 or
  // past 2³², or e_max_curr's to a NaN: each is one line naming the frame.
  ASSERT_EQ(groups[0][1].at(0) & 1, 1);
  auto with_frame1 = [&](const std::function<void(Bytes&, std::size_t)>& edit) {
    std::vector<std::vector<Bytes>> v9;
    for (const std::vector<Bytes>& g : groups) v9.push_back(as_version9(g));
    Bytes& f = v9[0][1];
    std::size_t at = 1 + ((f[0] & 8) ? 8 : 0) + ((f[0] & 64) ? 4 : 0);
    edit(f, at);
    Bytes b = version7(meta, v9);
    store_le(b, 8, 9, 4);
    return b;
  };
  const std::uint32_t scale0 = load_u32(groups[0][0], 1 + ((groups[0][0][0] & 8) ? 8 : 0) + 4);
  auto replace_first_varint = [&](Bytes& f, std::size_t at, std::uint64_t z) {
    std::size_t end = at;
    (void)read_varint(f, end);
    Bytes v;
    put_varint(v, z);
    f.erase(f.begin() + std::ptrdiff_t(at), f.begin() + std::ptrdiff_t(end));
    f.insert(f.begin() + std::ptrdiff_t(at), v.begin(), v.end());
  };
  const std::string below = message(with_frame1([&](Bytes& f, std::size_t at) {
    replace_first_varint(f, at, 2 * std::uint64_t(scale0) + 1);  // −(scale0 + 1)
  }));
  EXPECT_TRUE(contains(below, "frame 1")) << below;
  EXPECT_TRUE(contains(below, "scale's difference")) << below;
  const std::string wide = message(with_frame1(
      [&](Bytes& f, std::size_t at) { replace_first_varint(f, at, std::uint64_t(1) << 33); }));
  EXPECT_TRUE(contains(wide, "wider than its 32-bit pattern")) << wide;
  const std::string nan = message(with_frame1([&](Bytes& f, std::size_t at) {
    std::size_t next = at;
    (void)read_varint(f, next);  // the scale's
    const std::uint32_t e0 = load_u32(groups[0][0], 1 + ((groups[0][0][0] & 8) ? 8 : 0) + 8);
    replace_first_varint(f, next, 2 * (std::uint64_t(0x7FC00000u) - e0));  // to a NaN
  }));
  EXPECT_TRUE(contains(nan, "e_max_curr nan must be finite and ≥ 0")) << nan;
}

}  // namespace
}  // namespace funcvol::test
