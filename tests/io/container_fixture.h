// Shared by the container tests: a private temporary directory, a sequence full of awkward values,
// and an independent reading of the layout in docs/FORMAT.md (little-endian loads, the section
// walk, XXH64 straight from libxxhash) so that tests can patch files without using the code under
// test to find their way around.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "funcvol/codec/sequence.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"

namespace funcvol::test {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

// A fresh directory per test, removed afterwards; the test name keeps parallel ctest runs apart.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("funcvol_") + (info ? info->test_suite_name() : "x") + "_" +
                       (info ? info->name() : "x") + "_" + std::to_string(::getpid()) + "_" +
                       std::to_string(counter++);
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = fs::path(::testing::TempDir()) / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(path_))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  fs::path path_;
};

inline Bytes read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
inline void write_bytes(const fs::path& p, const Bytes& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

inline std::uint64_t load_le(const Bytes& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t(b.at(at + std::size_t(i))) << (8 * i);
  return v;
}
inline void store_le(Bytes& b, std::size_t at, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.at(at + std::size_t(i)) = std::uint8_t(v >> (8 * i));
}
inline std::uint32_t load_u32(const Bytes& b, std::size_t at) {
  return std::uint32_t(load_le(b, at, 4));
}
inline std::uint64_t load_u64(const Bytes& b, std::size_t at) { return load_le(b, at, 8); }
inline double load_f64(const Bytes& b, std::size_t at) {
  return std::bit_cast<double>(load_u64(b, at));
}

// One section as docs/FORMAT.md lays it out: tag, u64 length, payload, u64 XXH64.
struct Section {
  std::string tag;
  std::size_t offset = 0;  // of the tag
  std::size_t length = 0;  // of the payload
  std::size_t payload() const { return offset + 12; }
  std::size_t checksum_at() const { return offset + 12 + length; }
  std::size_t end() const { return offset + 12 + length + 8; }
};

// Walks a well-formed file from the header to the footer.
inline std::vector<Section> sections_of(const Bytes& b) {
  std::vector<Section> out;
  std::size_t at = 12;
  while (at + 16 < b.size()) {
    Section s;
    s.tag.assign(b.begin() + std::ptrdiff_t(at), b.begin() + std::ptrdiff_t(at + 4));
    s.offset = at;
    s.length = load_u64(b, at + 4);
    out.push_back(s);
    at = s.end();
  }
  return out;
}

inline std::uint64_t xxh64(const Bytes& b, std::size_t at, std::size_t n) {
  return XXH64(b.data() + at, n, 0);
}
// After patching a payload: make its checksum right again, so only the reader's content checks
// stand between the patch and the decoder.
inline void refresh_checksum(Bytes& b, const Section& s) {
  store_le(b, s.checksum_at(), xxh64(b, s.payload(), s.length), 8);
}

inline Gaussian gaussian(float weight, Vec3f center, Vec3f sigma) {
  Gaussian g;
  g.weight = weight;
  g.center = center;
  g.sigma = sigma;
  return g;
}

// Several frames, I- and P-, with values chosen to break anything but a bit-exact format:
// denormals, ±0, 1e-30, extremes of every integer field.
inline Sequence awkward_sequence() {
  constexpr float denorm = std::numeric_limits<float>::denorm_min();
  constexpr float fmax = std::numeric_limits<float>::max();
  Sequence s;
  SequenceInfo& info = s.info;
  info.domain.origin = {-1.5, 0.1, 1e-310};
  info.domain.scale = 3.0000000000000004;
  info.world_bounds.lo = {-1.5, 0.1, -0.0};
  info.world_bounds.hi = {1.5, 2.2, 1e300};
  info.settings.e_th = 0.01;
  info.settings.normalize = Normalize::Max;
  info.settings.norm = Norm::L2;
  info.settings.pframe_norm = Norm::H1;  // not the default, so the round trip must carry it
  info.settings.alpha = 0.7;
  info.settings.gof = 8;
  info.settings.temporal = Temporal::IE;  // not the default
  info.settings.cutoff = 1e-30;
  info.settings.max_functions = 4294967295u;
  info.settings.coarse_levels = 3;  // optional key: written only when not 0
  info.settings.quant_budget = 0;   // float32 functions: format version 1 (version 3: v3_sequence)
  info.source = "tornado_\xc3\xa9_{000..005}.vti \"quoted\"\n";
  info.field = "velocity magnitude";
  info.input_bytes = 9223372036854775813ull;
  info.points_per_step = 32768;
  Grid grid;
  grid.dims = {32, 16, 1};
  grid.origin = {-1.5, 0.1, 0};
  grid.spacing = {0.1, 1.0 / 3.0, 1};
  info.grids = {grid};
  info.program_version = "0.1.0-test";

  auto frame = [](FrameType type, Mode mode, double time, std::vector<Gaussian> functions) {
    Frame f;
    f.type = type;
    f.mode = mode;
    f.time = time;
    f.functions = std::move(functions);
    return f;
  };
  s.frames.push_back(frame(FrameType::I, Mode::Independent, 0.1,
                           {gaussian(1e-30f, {0.5f, -0.0f, 1e-30f}, {denorm, 1e-30f, fmax}),
                            gaussian(-3.5f, {1e-40f, 0.25f, 0.75f}, {0.125f, 0.2f, 1e-38f}),
                            gaussian(denorm, {-fmax, fmax, 0}, {1, 2, 3})}));
  s.frames[0].offset = -273.15;
  s.frames[0].scale = 5e-324;
  s.frames[0].stats = {-1, -1,  0.049, 0.01, 1e-300, std::numeric_limits<std::uint64_t>::max(),
                       3,  true};
  s.frames.push_back(frame(FrameType::P, Mode::Residual, 0.2,
                           {gaussian(-0.0f, {0.1f, 0.2f, 0.3f}, {0.01f, 0.02f, 0.03f})}));
  s.frames[1].stats = {
      0.02, 0.005, 0.0499, 0.02, 0.5, 32768, std::numeric_limits<std::uint32_t>::max(), false};
  s.frames.push_back(frame(FrameType::P, Mode::Residual, 0.30000000000000004, {}));  // adds nothing
  s.frames.push_back(frame(FrameType::I, Mode::Reoptimise, 0.4,
                           {gaussian(2.0f, {0.3f, 0.3f, 0.3f}, {0.5f, 0.5f, 0.5f}),
                            gaussian(-1e-30f, {0.7f, 0.1f, 0.9f}, {denorm, denorm, denorm})}));
  s.frames[3].offset = 1e-310;
  s.frames[3].scale = -2.5;
  s.frames.push_back(
      frame(FrameType::P, Mode::Residual, 0.5, {gaussian(fmax, {0, 0, 0}, {fmax, fmax, fmax})}));
  s.frames.push_back(frame(FrameType::I, Mode::Independent, 1e300,
                           {gaussian(1, {0.5f, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f})}));
  return s;
}

// The message of the Error that reading `p` throws, or "" when it reads fine. Other exception
// types escape and fail the test: corrupt input must always surface as funcvol::Error.
inline std::string read_error(const fs::path& p) {
  try {
    (void)read_sequence(p);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace funcvol::test
