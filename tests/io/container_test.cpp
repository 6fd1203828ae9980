// io/container: what is written is read back bit for bit, the bytes are the layout docs/FORMAT.md
// describes, and the writer never leaves a partial file. Corrupt input: container_corruption_test.
#include "funcvol/io/container.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "io/container_fixture.h"

namespace funcvol::test {
namespace {

template <typename T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

void expect_same_vec(Vec3 a, Vec3 b, const char* what) {
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_bits(a[i], b[i])) << what << "[" << i << "]";
}

void expect_same_info(const SequenceInfo& a, const SequenceInfo& b) {
  expect_same_vec(a.domain.origin, b.domain.origin, "domain.origin");
  EXPECT_TRUE(same_bits(a.domain.scale, b.domain.scale));
  expect_same_vec(a.world_bounds.lo, b.world_bounds.lo, "world_bounds.lo");
  expect_same_vec(a.world_bounds.hi, b.world_bounds.hi, "world_bounds.hi");
  EXPECT_TRUE(same_bits(a.settings.e_th, b.settings.e_th));
  EXPECT_EQ(a.settings.normalize, b.settings.normalize);
  EXPECT_EQ(a.settings.norm, b.settings.norm);
  EXPECT_EQ(a.settings.pframe_norm, b.settings.pframe_norm);
  EXPECT_TRUE(same_bits(a.settings.alpha, b.settings.alpha));
  EXPECT_EQ(a.settings.gof, b.settings.gof);
  EXPECT_EQ(a.settings.temporal, b.settings.temporal);
  EXPECT_TRUE(same_bits(a.settings.cutoff, b.settings.cutoff));
  EXPECT_EQ(a.settings.max_functions, b.settings.max_functions);
  EXPECT_EQ(a.settings.coarse_levels, b.settings.coarse_levels);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.field, b.field);
  EXPECT_EQ(a.input_bytes, b.input_bytes);
  EXPECT_EQ(a.points_per_step, b.points_per_step);
  ASSERT_EQ(a.grids.size(), b.grids.size());
  for (std::size_t i = 0; i < a.grids.size(); ++i) {
    EXPECT_EQ(a.grids[i].dims, b.grids[i].dims);
    expect_same_vec(a.grids[i].origin, b.grids[i].origin, "grid.origin");
    expect_same_vec(a.grids[i].spacing, b.grids[i].spacing, "grid.spacing");
  }
  EXPECT_EQ(a.program_version, b.program_version);
}

void expect_same_frame(const Frame& a, const Frame& b, std::size_t i) {
  SCOPED_TRACE("frame " + std::to_string(i));
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_TRUE(same_bits(a.time, b.time));
  EXPECT_TRUE(same_bits(a.offset, b.offset));
  EXPECT_TRUE(same_bits(a.scale, b.scale));
  EXPECT_TRUE(same_bits(a.stats.e_max_prev, b.stats.e_max_prev));
  EXPECT_TRUE(same_bits(a.stats.e_rms_prev, b.stats.e_rms_prev));
  EXPECT_TRUE(same_bits(a.stats.e_max_curr, b.stats.e_max_curr));
  EXPECT_TRUE(same_bits(a.stats.e_rms_curr, b.stats.e_rms_curr));
  EXPECT_TRUE(same_bits(a.stats.seconds, b.stats.seconds));
  EXPECT_EQ(a.stats.points, b.stats.points);
  EXPECT_EQ(a.stats.evaluated, b.stats.evaluated);
  EXPECT_EQ(a.stats.met_threshold, b.stats.met_threshold);
  ASSERT_EQ(a.functions.size(), b.functions.size());
  // Gaussian is 11 packed floats (7 + the orientation); memcmp compares bit patterns, so −0 ≠ +0
  // and denormals count.
  static_assert(sizeof(Gaussian) == 11 * sizeof(float));
  if (!a.functions.empty()) {
    EXPECT_EQ(0, std::memcmp(a.functions.data(), b.functions.data(),
                             a.functions.size() * sizeof(Gaussian)));
  }
}

TEST(ContainerRoundTrip, ReadsBackEveryFieldBitExact) {
  TempDir dir;
  const Sequence written = awkward_sequence();
  write_sequence(dir / "a.fvol", written, false);
  const Sequence read = read_sequence(dir / "a.fvol");
  expect_same_info(written.info, read.info);
  ASSERT_EQ(written.frames.size(), read.frames.size());
  for (std::size_t i = 0; i < read.frames.size(); ++i)
    expect_same_frame(written.frames[i], read.frames[i], i);
}

TEST(ContainerRoundTrip, WriteReadWriteGivesIdenticalBytes) {
  TempDir dir;
  write_sequence(dir / "a.fvol", awkward_sequence(), false);
  write_sequence(dir / "b.fvol", read_sequence(dir / "a.fvol"), false);
  const Bytes a = read_bytes(dir / "a.fvol");
  EXPECT_GT(a.size(), 100u);
  EXPECT_EQ(a, read_bytes(dir / "b.fvol"));
}

TEST(ContainerRoundTrip, EmptySequenceRoundTrips) {
  TempDir dir;
  Sequence empty;
  empty.info.program_version = "x";
  write_sequence(dir / "e.fvol", empty, false);
  ContainerReader reader(dir / "e.fvol");
  EXPECT_EQ(reader.frame_count(), 0u);
  expect_same_info(empty.info, reader.info());
}

TEST(ContainerRoundTrip, EmptyProgramVersionIsStoredAsThisProgramsVersion) {
  TempDir dir;
  Sequence s = awkward_sequence();
  s.info.program_version.clear();
  write_sequence(dir / "v.fvol", s, false);
  EXPECT_EQ(ContainerReader(dir / "v.fvol").info().program_version, FUNCVOL_VERSION);
}

TEST(ContainerReader, RandomAccessInAnyOrderMatchesSequentialRead) {
  TempDir dir;
  const Sequence written = awkward_sequence();
  write_sequence(dir / "a.fvol", written, false);
  ContainerReader reader(dir / "a.fvol");
  ASSERT_EQ(reader.frame_count(), written.frames.size());
  EXPECT_EQ(reader.file_size(), fs::file_size(dir / "a.fvol"));
  for (std::size_t i = reader.frame_count(); i-- > 0;) {
    EXPECT_EQ(reader.function_count(i), written.frames[i].functions.size());
    expect_same_frame(written.frames[i], reader.read_frame(i), i);
  }
  expect_same_frame(written.frames[2], reader.read_frame(2), 2);  // again, after the others
  EXPECT_THROW(reader.read_frame(reader.frame_count()), Error);
}

// The oracle is docs/FORMAT.md, decoded by hand here, not the library's own decoder.
TEST(ContainerLayout, BytesAreTheDocumentedLayout) {
  TempDir dir;
  const Sequence s = awkward_sequence();
  write_sequence(dir / "a.fvol", s, false);
  const Bytes b = read_bytes(dir / "a.fvol");

  const Bytes magic = {'F', 'V', 'O', 'L', '\r', '\n', 0x1a, '\n'};
  ASSERT_TRUE(std::equal(magic.begin(), magic.end(), b.begin()));
  EXPECT_EQ(load_u32(b, 8), 1u);

  const auto sections = sections_of(b);
  ASSERT_EQ(sections.size(), s.frames.size() + 2);
  EXPECT_EQ(sections.front().tag, "META");
  EXPECT_EQ(sections.back().tag, "INDX");
  for (const Section& sec : sections)
    EXPECT_EQ(load_u64(b, sec.checksum_at()), xxh64(b, sec.payload(), sec.length)) << sec.tag;

  const Section& meta = sections.front();
  auto json = nlohmann::json::parse(b.begin() + std::ptrdiff_t(meta.payload()),
                                    b.begin() + std::ptrdiff_t(meta.payload() + meta.length));
  // Every key of docs/FORMAT.md's META table, with the value it must hold.
  const SequenceInfo& in = s.info;
  auto vec = [](const nlohmann::json& j) {
    return Vec3{j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
  };
  auto same = [](Vec3 a, Vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
  EXPECT_TRUE(same(vec(json["domain"]["origin"]), in.domain.origin));
  EXPECT_EQ(json["domain"]["scale"].get<double>(), in.domain.scale);
  EXPECT_TRUE(same(vec(json["world_bounds"]["lo"]), in.world_bounds.lo));
  EXPECT_TRUE(same(vec(json["world_bounds"]["hi"]), in.world_bounds.hi));
  const auto& set = json["settings"];
  EXPECT_EQ(set["e_th"].get<double>(), in.settings.e_th);
  EXPECT_EQ(set["normalize"], "max");
  EXPECT_EQ(set["norm"], in.settings.norm == Norm::H1 ? "h1" : "l2");
  EXPECT_EQ(set["pframe_norm"], in.settings.pframe_norm == Norm::H1 ? "h1" : "l2");
  EXPECT_EQ(set["alpha"].get<double>(), in.settings.alpha);
  EXPECT_EQ(set["gof"], 8);
  EXPECT_EQ(set["temporal"], to_string(in.settings.temporal));
  EXPECT_EQ(set["cutoff"].get<double>(), in.settings.cutoff);
  EXPECT_EQ(set["max_functions"].get<std::uint64_t>(), in.settings.max_functions);
  EXPECT_EQ(set["coarse_levels"], 3);
  EXPECT_FALSE(set.contains("basis")) << "optional; written for the oriented basis only";
  EXPECT_EQ(json["source"], in.source);
  EXPECT_EQ(json["field"], in.field);
  EXPECT_EQ(json["input_bytes"].get<std::uint64_t>(), in.input_bytes);
  EXPECT_EQ(json["points_per_step"].get<std::uint64_t>(), in.points_per_step);
  ASSERT_EQ(json["grids"].size(), 1u);
  EXPECT_EQ(json["grids"][0]["dims"], nlohmann::json({32, 16, 1}));
  EXPECT_TRUE(same(vec(json["grids"][0]["origin"]), in.grids[0].origin));
  EXPECT_TRUE(same(vec(json["grids"][0]["spacing"]), in.grids[0].spacing));
  EXPECT_EQ(json["program_version"], in.program_version);
  EXPECT_EQ(json.size(), 9u) << json.dump();  // nothing undocumented

  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const Section& sec = sections[i + 1];
    const Frame& f = s.frames[i];
    const std::size_t p = sec.payload();
    ASSERT_EQ(sec.tag, "FRAM");
    ASSERT_EQ(sec.length, 88 + 28 * f.functions.size());
    EXPECT_EQ(b[p], std::uint8_t(f.type));
    EXPECT_EQ(b[p + 1], std::uint8_t(f.mode));
    EXPECT_EQ(b[p + 2], f.stats.met_threshold ? 1 : 0);
    EXPECT_EQ(b[p + 3], 0);
    EXPECT_EQ(load_u32(b, p + 4), i);
    EXPECT_EQ(load_f64(b, p + 8), f.time);
    EXPECT_EQ(load_f64(b, p + 16), f.offset);
    EXPECT_EQ(load_f64(b, p + 24), f.scale);
    EXPECT_EQ(load_f64(b, p + 32), f.stats.e_max_prev);
    EXPECT_EQ(load_f64(b, p + 40), f.stats.e_rms_prev);
    EXPECT_EQ(load_f64(b, p + 48), f.stats.e_max_curr);
    EXPECT_EQ(load_f64(b, p + 56), f.stats.e_rms_curr);
    EXPECT_EQ(load_f64(b, p + 64), f.stats.seconds);
    EXPECT_EQ(load_u64(b, p + 72), f.stats.points);
    EXPECT_EQ(load_u32(b, p + 80), f.stats.evaluated);
    EXPECT_EQ(load_u32(b, p + 84), f.functions.size());
    for (std::size_t j = 0; j < f.functions.size(); ++j) {
      const Gaussian& g = f.functions[j];
      const float expected[7] = {g.weight,  g.center.x, g.center.y, g.center.z,
                                 g.sigma.x, g.sigma.y,  g.sigma.z};
      for (std::size_t k = 0; k < 7; ++k)
        EXPECT_EQ(load_u32(b, p + 88 + 28 * j + 4 * k), std::bit_cast<std::uint32_t>(expected[k]))
            << "frame " << i << " function " << j << " parameter " << k;
    }
  }

  const Section& index = sections.back();
  ASSERT_EQ(index.length, 8 + 8 * s.frames.size());
  EXPECT_EQ(load_u64(b, index.payload()), s.frames.size());
  for (std::size_t i = 0; i < s.frames.size(); ++i)
    EXPECT_EQ(load_u64(b, index.payload() + 8 + 8 * i), sections[i + 1].offset);
  ASSERT_EQ(b.size(), index.end() + 16);
  EXPECT_EQ(load_u64(b, index.end()), index.offset);
  EXPECT_EQ(std::string(b.end() - 8, b.end()), "FVOLEND\n");
}

TEST(ContainerWriter, RefusesExistingFileWithoutOverwriteAndLeavesItUnchanged) {
  TempDir dir;
  const Bytes old = {'o', 'l', 'd', '\n'};
  write_bytes(dir / "out.fvol", old);
  try {
    ContainerWriter writer(dir / "out.fvol", awkward_sequence().info, false);
    FAIL() << "no Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "out.fvol").string() + ": exists; use --force to overwrite");
  }
  EXPECT_EQ(read_bytes(dir / "out.fvol"), old);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.fvol"});
}

TEST(ContainerWriter, OverwriteReplacesExistingFile) {
  TempDir dir;
  write_bytes(dir / "out.fvol", {'o', 'l', 'd'});
  write_sequence(dir / "out.fvol", awkward_sequence(), true);
  EXPECT_EQ(read_sequence(dir / "out.fvol").frames.size(), awkward_sequence().frames.size());
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.fvol"});
}

TEST(ContainerWriter, WritesToHiddenTemporaryBesideTargetUntilFinish) {
  TempDir dir;
  const Sequence s = awkward_sequence();
  ContainerWriter writer(dir / "out.fvol", s.info, false);
  writer.write_frame(s.frames[0]);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{".out.fvol.tmp." + std::to_string(::getpid())});
  writer.finish();
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.fvol"});
  EXPECT_EQ(read_sequence(dir / "out.fvol").frames.size(), 1u);
}

TEST(ContainerWriter, DestroyedWithoutFinishLeavesNothing) {
  TempDir dir;
  {
    const Sequence s = awkward_sequence();
    ContainerWriter writer(dir / "out.fvol", s.info, false);
    writer.write_frame(s.frames[0]);
    writer.write_frame(s.frames[1]);
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ContainerWriter, TargetCreatedMeanwhileIsNotReplacedWithoutOverwrite) {
  TempDir dir;
  const Sequence s = awkward_sequence();
  ContainerWriter writer(dir / "out.fvol", s.info, false);
  writer.write_frame(s.frames[0]);
  const Bytes other = {'o', 't', 'h', 'e', 'r'};
  write_bytes(dir / "out.fvol", other);  // another process got there first
  EXPECT_THROW(writer.finish(), Error);
  EXPECT_EQ(read_bytes(dir / "out.fvol"), other);
}

TEST(ContainerWriter, TwoWritersToOneTargetUseDistinctTemporaries) {
  TempDir dir;
  const Sequence s = awkward_sequence();
  ContainerWriter first(dir / "out.fvol", s.info, true);
  ContainerWriter second(dir / "out.fvol", s.info, true);
  first.write_frame(s.frames[0]);
  second.write_frame(s.frames[0]);
  second.write_frame(s.frames[1]);
  EXPECT_EQ(dir.entries().size(), 2u);
  first.finish();
  second.finish();
  EXPECT_EQ(read_sequence(dir / "out.fvol").frames.size(), 2u);  // the last to finish wins
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.fvol"});
}

TEST(ContainerWriter, RejectsUnreadableFrameAndStaysUsable) {
  TempDir dir;
  const Sequence s = awkward_sequence();
  ContainerWriter writer(dir / "out.fvol", s.info, false);
  Frame bad = s.frames[0];
  bad.functions[1].sigma.y = 0;
  try {
    writer.write_frame(bad);
    FAIL() << "no Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write frame 0: function 1: σ"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(writer.write_frame(s.frames[1]), Error);  // a P-frame cannot come first
  writer.write_frame(s.frames[0]);
  writer.finish();
  EXPECT_EQ(read_sequence(dir / "out.fvol").frames.size(), 1u);
}

TEST(ContainerWriter, RejectsNonFiniteMetadataAndLeavesNothing) {
  TempDir dir;
  SequenceInfo info = awkward_sequence().info;
  info.settings.alpha = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ContainerWriter(dir / "out.fvol", info, false), Error);
  info = awkward_sequence().info;
  info.domain.scale = 0;
  EXPECT_THROW(ContainerWriter(dir / "out.fvol", info, false), Error);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ContainerRoundTrip, CoarseLevelsAreWrittenOnlyWhenUsed) {
  // The optional settings.coarse_levels: absent from files of the default encoder (their bytes
  // stay those of earlier versions), read back as 0 when absent.
  TempDir dir;
  Sequence seq = awkward_sequence();
  seq.info.settings.coarse_levels = 0;
  write_sequence(dir / "a.fvol", seq, false);
  const Bytes a = read_bytes(dir / "a.fvol");
  const std::string text(a.begin(), a.end());
  EXPECT_EQ(text.find("coarse_levels"), std::string::npos);
  EXPECT_EQ(read_sequence(dir / "a.fvol").info.settings.coarse_levels, 0);
  seq.info.settings.coarse_levels = 2;
  write_sequence(dir / "b.fvol", seq, false);
  EXPECT_EQ(read_sequence(dir / "b.fvol").info.settings.coarse_levels, 2);
}

// Format version 2: the oriented basis. Each function is 11 floats (λ, μ, σ, then the quaternion
// w, x, y, z); the file says settings.basis "oriented"; files of the axis-aligned basis stay
// version 1 with 7 floats, and a rotated function cannot go into one.
Sequence oriented_sequence() {
  Sequence s = awkward_sequence();
  s.info.settings.basis = Basis::Oriented;
  s.frames[0].functions[1].rotation = {0.5f, 0.5f, -0.5f, 0.5f};
  s.frames[1].functions[0].rotation = {0.8f, 0.0f, 0.6f, 0.0f};
  return s;
}

TEST(ContainerOriented, Version2LayoutAndBitExactRoundTrip) {
  TempDir dir;
  const Sequence s = oriented_sequence();
  write_sequence(dir / "o.fvol", s, false);
  const Bytes b = read_bytes(dir / "o.fvol");
  EXPECT_EQ(load_u32(b, 8), 2u);
  const auto sections = sections_of(b);
  const Section& meta = sections.front();
  auto json = nlohmann::json::parse(b.begin() + std::ptrdiff_t(meta.payload()),
                                    b.begin() + std::ptrdiff_t(meta.payload() + meta.length));
  EXPECT_EQ(json["settings"]["basis"], "oriented");
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const Section& sec = sections[i + 1];
    const Frame& f = s.frames[i];
    ASSERT_EQ(sec.length, 88 + 44 * f.functions.size());
    for (std::size_t j = 0; j < f.functions.size(); ++j) {
      const Gaussian& g = f.functions[j];
      const float expected[11] = {g.weight,     g.center.x,   g.center.y,  g.center.z,
                                  g.sigma.x,    g.sigma.y,    g.sigma.z,   g.rotation.w,
                                  g.rotation.x, g.rotation.y, g.rotation.z};
      for (std::size_t k = 0; k < 11; ++k)
        EXPECT_EQ(load_u32(b, sec.payload() + 88 + 44 * j + 4 * k),
                  std::bit_cast<std::uint32_t>(expected[k]))
            << "frame " << i << " function " << j << " parameter " << k;
    }
  }
  const Sequence read = read_sequence(dir / "o.fvol");
  EXPECT_EQ(read.info.settings.basis, Basis::Oriented);
  ASSERT_EQ(read.frames.size(), s.frames.size());
  for (std::size_t i = 0; i < s.frames.size(); ++i)
    expect_same_frame(s.frames[i], read.frames[i], i);
  ContainerReader reader(dir / "o.fvol");
  EXPECT_EQ(reader.format_version(), 2u);
  EXPECT_EQ(reader.function_count(0), s.frames[0].functions.size());
}

TEST(ContainerOriented, AxisAlignedFilesStayVersion1AndRefuseRotatedFunctions) {
  TempDir dir;
  Sequence s = awkward_sequence();
  write_sequence(dir / "a.fvol", s, false);
  const Bytes a = read_bytes(dir / "a.fvol");
  EXPECT_EQ(load_u32(a, 8), 1u);
  EXPECT_EQ(std::string(a.begin(), a.end()).find("basis"), std::string::npos);
  s.frames[1].functions[0].rotation = {0.8f, 0.0f, 0.6f, 0.0f};
  try {
    write_sequence(dir / "b.fvol", s, false);
    ADD_FAILURE() << "a rotated function was written into a version-1 file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("function 0 is rotated, but format version 1"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "b.fvol"));
}

TEST(ContainerOriented, NonUnitQuaternionIsRefused) {
  TempDir dir;
  Sequence s = oriented_sequence();
  s.frames[0].functions[1].rotation = {0.5f, 0.5f, 0.5f, 0.0f};
  EXPECT_THROW(write_sequence(dir / "q.fvol", s, false), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "q.fvol"));
}

}  // namespace
}  // namespace funcvol::test
