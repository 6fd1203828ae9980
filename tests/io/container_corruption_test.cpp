// io/container on hostile input: every cut, every single-bit flip, foreign files and counts
// patched past their checksums must end in one funcvol::Error naming the file — never a crash, a
// silent success or an allocation sized by a corrupt number.
#include <gtest/gtest.h>

#include "funcvol/io/container.h"
#include "io/allocation_tracker.h"
#include "io/container_fixture.h"

namespace funcvol::test {
namespace {

// Reads `p` with allocation tracking on; returns the Error message ("" if none).
std::string read_error_tracked(const fs::path& p, std::size_t* largest) {
  LargestAllocation tracker;
  std::string message = read_error(p);
  *largest = tracker.bytes();
  return message;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

class ContainerCorruption : public ::testing::Test {
 protected:
  void SetUp() override {
    write_sequence(good_path(), awkward_sequence(), false);
    good = read_bytes(good_path());
    sections = sections_of(good);
    ASSERT_EQ(sections.size(), awkward_sequence().frames.size() + 2);
  }
  fs::path good_path() const { return dir / "good.fvol"; }
  // Writes `bytes` as bad.fvol and returns the reader's message, asserting it names the file.
  std::string reject(const Bytes& bytes) {
    write_bytes(bad, bytes);
    std::string message = read_error(bad);
    EXPECT_NE(message, "") << "accepted a corrupt file";
    EXPECT_EQ(message.rfind(bad.string() + ": ", 0), 0u) << message;
    return message;
  }

  TempDir dir;
  fs::path bad = dir / "bad.fvol";
  Bytes good;
  std::vector<Section> sections;
};

TEST_F(ContainerCorruption, GoodFileIsAccepted) { EXPECT_EQ(read_error(good_path()), ""); }

TEST_F(ContainerCorruption, EveryTruncationIsRejectedAsTruncated) {
  std::size_t cuts = 0;
  for (std::size_t cut = 0; cut < good.size(); cut += cut < 200 ? 1 : 7, ++cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(good.size()));
    const std::string message = reject(Bytes(good.begin(), good.begin() + std::ptrdiff_t(cut)));
    EXPECT_TRUE(contains(message, cut == 0 ? "empty file" : "truncated")) << message;
  }
  EXPECT_GT(cuts, 300u);
  // The message says where: a cut inside frame 3's payload names that section and the shortfall.
  const Section& frame3 = sections[4];
  const std::size_t cut = frame3.payload() + 10;
  EXPECT_EQ(reject(Bytes(good.begin(), good.begin() + std::ptrdiff_t(cut))),
            bad.string() + ": truncated: section FRAM 3 needs " +
                std::to_string(frame3.length + 8) + " bytes, 10 left");
}

TEST_F(ContainerCorruption, EverySingleBitFlipIsRejected) {
  std::size_t accepted = 0;
  write_bytes(bad, good);
  // Patched in place, one byte at a time: rewriting the whole file per flip made this the
  // slowest test on a busy disk.
  std::fstream file(bad, std::ios::in | std::ios::out | std::ios::binary);
  auto put = [&](std::size_t at, std::uint8_t value) {
    file.seekp(std::streamoff(at));
    file.put(char(value));
    file.flush();
  };
  for (std::size_t byte = 0; byte < good.size(); ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      put(byte, good[byte] ^ std::uint8_t(1u << bit));
      const std::string message = read_error(bad);
      put(byte, good[byte]);
      if (message.rfind(bad.string() + ": ", 0) != 0) {
        ++accepted;
        ADD_FAILURE() << "flip of bit " << bit << " in byte " << byte << " gave \"" << message
                      << "\"";
      }
    }
  EXPECT_EQ(accepted, 0u) << "of " << 8 * good.size() << " flips";
}

TEST_F(ContainerCorruption, FlippedPayloadBitReportsChecksumOfThatSection) {
  Bytes b = good;
  b[sections[4].payload() + 40] ^= 0x10;
  EXPECT_EQ(reject(b), bad.string() + ": checksum mismatch in section FRAM 3 (file corrupt)");
  b = good;
  b[sections[0].payload() + 5] ^= 0x01;
  EXPECT_EQ(reject(b), bad.string() + ": checksum mismatch in section META (file corrupt)");
}

TEST_F(ContainerCorruption, ForeignFilesAreNotContainers) {
  const Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D',
                     'R',  0,   0,   0,   1,    0,    0,    0,    1, 8, 6, 0,  0,   0};
  EXPECT_TRUE(contains(reject(png), "not a funcvol container (bad magic)"));
  EXPECT_TRUE(contains(reject({}), "not a funcvol container (empty file)"));
  const std::string text = "time,x,y,z,value\n0,0,0,0,1\n";
  EXPECT_TRUE(contains(reject(Bytes(text.begin(), text.end())), "bad magic"));
  EXPECT_TRUE(contains(reject({'F', 'V'}), "truncated: header"));

  EXPECT_TRUE(contains(read_error(dir / "missing.fvol"),
                       (dir / "missing.fvol").string() + ": cannot open"));
  EXPECT_TRUE(contains(read_error(dir.path()), "is a directory"));
}

TEST_F(ContainerCorruption, TextModeCopyIsRecognised) {
  Bytes crlf_to_lf(good.begin(), good.begin() + 4);
  crlf_to_lf.insert(crlf_to_lf.end(), good.begin() + 5, good.end());  // drops the '\r'
  EXPECT_TRUE(contains(reject(crlf_to_lf), "text-mode copy"));
  Bytes lf_to_crlf(good.begin(), good.begin() + 7);
  lf_to_crlf.push_back('\r');
  lf_to_crlf.insert(lf_to_crlf.end(), good.begin() + 7, good.end());
  EXPECT_TRUE(contains(reject(lf_to_crlf), "text-mode copy"));
}

TEST_F(ContainerCorruption, NewerFormatVersionIsNamed) {
  Bytes b = good;
  store_le(b, 8, 10, 4);
  EXPECT_TRUE(contains(reject(b), "format version 10 is newer than this funcvol reads (up to 9)"));
  // Versions 3 to 9 frame their sections differently: the version-1 META does not read as one.
  for (std::uint64_t v : {3, 4, 5, 6, 7, 8, 9}) {
    store_le(b, 8, v, 4);
    EXPECT_TRUE(contains(reject(b), "section META")) << "version " << v;
  }
  // Version 2 is the oriented basis; an axis-aligned file claiming it is corrupt.
  store_le(b, 8, 2, 4);
  EXPECT_TRUE(contains(reject(b), "settings.basis is axis but the file is format version 2"));
  store_le(b, 8, 0, 4);
  EXPECT_TRUE(contains(reject(b), "unsupported format version 0"));
}

TEST_F(ContainerCorruption, HugeFunctionCountIsRefusedBeforeAllocating) {
  for (std::uint32_t count : {0x7fffffffu, 0xffffffffu, 4u}) {
    Bytes b = good;
    const Section& frame0 = sections[1];
    store_le(b, frame0.payload() + 84, count, 4);
    refresh_checksum(b, frame0);
    write_bytes(bad, b);
    std::size_t largest = 0;
    const std::string message = read_error_tracked(bad, &largest);
    EXPECT_TRUE(contains(message, "section FRAM 0: function count " + std::to_string(count) +
                                      " needs " + std::to_string(28ull * count) + " bytes"))
        << message;
    EXPECT_LT(largest, std::size_t(1) << 20) << "allocated " << largest << " bytes";
  }
}

TEST_F(ContainerCorruption, HugeLengthsAndCountsAreRefusedBeforeAllocating) {
  struct Patch {
    std::size_t at;
    int bytes;
    std::uint64_t value;
    bool refresh;  // recompute the checksum of the section it lands in
    std::string expected;
  };
  const Section& meta = sections.front();
  const Section& frame2 = sections[3];
  const Section& index = sections.back();
  const Patch patches[] = {
      {meta.offset + 4, 8, 1ull << 40, false, "truncated: section META needs"},
      {meta.offset + 4, 8, ~0ull, false, "truncated: section META needs"},
      {frame2.offset + 4, 8, 88 + 28 * (1ull << 35), false, "truncated: section FRAM 2 needs"},
      {frame2.offset + 4, 8, ~0ull - 3, false, "section FRAM 2 is"},
      {index.offset + 4, 8, 8 + 8 * (1ull << 40), false, "truncated: section INDX needs"},
      {index.payload(), 8, 1ull << 60, true, "section INDX lists"},
  };
  for (const Patch& p : patches) {
    SCOPED_TRACE(p.expected);
    Bytes b = good;
    store_le(b, p.at, p.value, p.bytes);
    if (p.refresh) refresh_checksum(b, index);
    write_bytes(bad, b);
    std::size_t largest = 0;
    const std::string message = read_error_tracked(bad, &largest);
    EXPECT_TRUE(contains(message, p.expected)) << message;
    EXPECT_LT(largest, std::size_t(1) << 20) << "allocated " << largest << " bytes";
  }
}

// Patches inside a FRAM payload with a recomputed checksum: only the decoder's checks remain.
TEST_F(ContainerCorruption, OutOfRangeFieldsAreRejectedEvenWithValidChecksum) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  struct Patch {
    std::size_t frame, at;
    int bytes;
    std::uint64_t value;
    std::string expected;
  };
  const std::size_t sigma_y_of_1 = 88 + 28 + 20, lambda_of_0 = 88;
  const Patch patches[] = {
      {0, 0, 1, 2, "frame type 2 is neither"},
      {0, 1, 1, 0, "mode 0 is not 1 to 3 (format version 1)"},
      {0, 1, 1, 4, "mode 4 is not 1 to 3 (format version 1)"},
      {0, 0, 2, 0x0101, "the first frame is a P-frame"},
      {1, 1, 1, 3, "a P-frame cannot have mode 3"},
      {0, 2, 1, 2, "met_threshold is 2"},
      {0, 3, 1, 7, "reserved byte is 7"},
      {3, 4, 4, 9, "says it is step 9, but it is frame 3"},
      {0, 8, 8, std::bit_cast<std::uint64_t>(std::numeric_limits<double>::quiet_NaN()),
       "time is nan"},
      {0, 24, 8, std::bit_cast<std::uint64_t>(-std::numeric_limits<double>::infinity()),
       "scale is -inf"},
      {0, sigma_y_of_1, 4, 0, "function 1: σ"},
      {0, sigma_y_of_1, 4, std::bit_cast<std::uint32_t>(-1.0f), "function 1: σ"},
      {0, sigma_y_of_1, 4, std::bit_cast<std::uint32_t>(nan), "function 1: σ"},
      {0, sigma_y_of_1, 4, std::bit_cast<std::uint32_t>(inf), "function 1: σ"},
      {0, lambda_of_0, 4, std::bit_cast<std::uint32_t>(inf), "function 0: λ"},
      {0, lambda_of_0 + 8, 4, std::bit_cast<std::uint32_t>(nan), "function 0: λ"},
  };
  for (const Patch& p : patches) {
    SCOPED_TRACE(p.expected);
    const Section& s = sections[p.frame + 1];
    Bytes b = good;
    store_le(b, s.payload() + p.at, p.value, p.bytes);
    refresh_checksum(b, s);
    const std::string message = reject(b);
    EXPECT_TRUE(contains(message, "section FRAM " + std::to_string(p.frame) + ": " + p.expected))
        << message;
  }
}

TEST_F(ContainerCorruption, BadMetadataIsRejectedEvenWithValidChecksum) {
  const Section& meta = sections.front();
  const std::string json(good.begin() + std::ptrdiff_t(meta.payload()),
                         good.begin() + std::ptrdiff_t(meta.payload() + meta.length));
  const std::pair<std::string, std::string> edits[] = {
      {"\"gof\":8", "\"gof\":\"8\""},
      {"\"norm\":\"l2\"", "\"norm\":\"l3\""},
      {"\"scale\":3.0000000000000004", "\"scale\":-3.000000000000004"},
      {"\"field\":", "\"fielx\":"},
      {"{", "["},
      // 2²¹·2²¹·2²² wraps a 64-bit node count to 0 (render and export wrote out of bounds).
      {"\"dims\":[32,16,1]", "\"dims\":[2097152,2097152,4194304]"},
      // Axis weights: not > 0, not numbers, not three; and good ones in a version-1 file (only
      // version 5 has them: a reader must not decode them at unweighted places, or drop them).
      {"\"scale\":3.0000000000000004", "\"scale\":3.0000000000000004,\"axis_scale\":[1,0,1]"},
      {"\"scale\":3.0000000000000004", "\"scale\":3.0000000000000004,\"axis_scale\":[1,\"a\",1]"},
      {"\"scale\":3.0000000000000004", "\"scale\":3.0000000000000004,\"axis_scale\":[1,1]"},
      {"\"scale\":3.0000000000000004", "\"scale\":3.0000000000000004,\"axis_scale\":[1,1,2]"},
  };
  for (const auto& [from, to] : edits) {
    SCOPED_TRACE(to);
    std::string edited = json;
    const std::size_t at = edited.find(from);
    ASSERT_NE(at, std::string::npos) << json;
    edited.replace(at, from.size(), to);
    // Rebuild the file around the edited META (its length may change): header, META, the rest.
    Bytes b(good.begin(), good.begin() + 12);
    Bytes payload(edited.begin(), edited.end());
    b.insert(b.end(), {'M', 'E', 'T', 'A', 0, 0, 0, 0, 0, 0, 0, 0});
    store_le(b, 16, payload.size(), 8);
    b.insert(b.end(), payload.begin(), payload.end());
    b.resize(b.size() + 8);
    store_le(b, b.size() - 8, XXH64(payload.data(), payload.size(), 0), 8);
    b.insert(b.end(), good.begin() + std::ptrdiff_t(meta.end()), good.end());
    EXPECT_TRUE(contains(reject(b), "section META: ")) << edited;
  }
}

TEST_F(ContainerCorruption, TrailingBytesAreRejected) {
  Bytes b = good;
  b.push_back(0);
  EXPECT_TRUE(contains(reject(b), "1 bytes of unexpected data after the footer"));
}

}  // namespace
}  // namespace funcvol::test

namespace funcvol::test {
namespace {

// The same on files the encoder wrote (fuzz/corpus/container/): t4q.fvol, format 3 (3 steps of a
// 4³ tornado, varint framing, XXH32, range-coded functions); t5v6.fvol, format 6 (12 steps of a
// slowed 5³ tornado, two groups with skip, residual and update frames, models carried in each);
// t5v7.fvol, format 7 (the same kind of series, its two groups one GRUP section each; the second
// group's I-frame re-optimises the first's functions); t5o8.fvol, format 8 (oriented); t5v9.fvol,
// format 9 (the t5v7 kind of series again: its P-frames' statistics are differences); t5o9.fvol,
// format 9 of the oriented basis (least-turned rotations, β 0.8).
struct CorpusFile {
  const char* file;
  std::uint32_t version;
  const char* name;  // the test's suffix
};
class ContainerCorruptionV3 : public ::testing::TestWithParam<CorpusFile> {
 protected:
  void SetUp() override {
    good = read_bytes(fs::path(FUNCVOL_SOURCE_DIR) / "fuzz/corpus/container" / GetParam().file);
    ASSERT_GT(good.size(), 100u);
    ASSERT_EQ(load_u32(good, 8), GetParam().version);
  }
  std::string message_for(const Bytes& bytes) {
    write_bytes(bad, bytes);
    return read_error(bad);
  }
  TempDir dir;
  fs::path bad = dir / "bad.fvol";
  Bytes good;
};

TEST_P(ContainerCorruptionV3, GoodFileIsAcceptedAndEveryTruncationIsRejected) {
  EXPECT_EQ(message_for(good), "");
  for (std::size_t cut = 0; cut < good.size(); ++cut) {
    const std::string m = message_for(Bytes(good.begin(), good.begin() + std::ptrdiff_t(cut)));
    EXPECT_EQ(m.rfind(bad.string() + ": ", 0), 0u) << "cut at " << cut << ": " << m;
    EXPECT_TRUE(contains(m, cut == 0 ? "empty file" : "truncated"))
        << "cut at " << cut << ": " << m;
  }
}

TEST_P(ContainerCorruptionV3, EverySingleBitFlipIsRejected) {
  std::size_t accepted = 0;
  for (std::size_t byte = 0; byte < good.size(); ++byte)
    for (int bit = 0; bit < 8; ++bit) {
      Bytes b = good;
      b[byte] ^= std::uint8_t(1u << bit);
      const std::string m = message_for(b);
      if (m.rfind(bad.string() + ": ", 0) != 0) {
        ++accepted;
        ADD_FAILURE() << "flip of bit " << bit << " in byte " << byte << " gave \"" << m << "\"";
      }
    }
  EXPECT_EQ(accepted, 0u) << "of " << 8 * good.size() << " flips";
}

INSTANTIATE_TEST_SUITE_P(Files, ContainerCorruptionV3,
                         ::testing::Values(CorpusFile{"t4q.fvol", 3, "Version3"},
                                           CorpusFile{"t5v6.fvol", 6, "Version6"},
                                           CorpusFile{"t5v7.fvol", 7, "Version7"},
                                           CorpusFile{"t5o8.fvol", 8, "Version8"},
                                           CorpusFile{"t5v9.fvol", 9, "Version9"},
                                           CorpusFile{"t5o9.fvol", 9, "Version9Oriented"}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace funcvol::test
