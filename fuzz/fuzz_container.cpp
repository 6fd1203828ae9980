// fuzz target `container`: a .fvol file (docs/FORMAT.md) through ContainerReader — open, every
// frame by read_frame, the whole file by read_sequence — and then a small evaluation of the decoded
// Sequence, where values from META (domain, cutoff, grid) meet the frames' functions.
//
// Every section carries an XXH64 checksum, so blind byte mutation would almost only test the
// checksum comparison. The custom mutator below therefore mutates the parsed file: one section's
// payload (or the section list: duplicate, drop, swap), then writes it back with correct lengths
// and checksums and, most of the time, a rebuilt INDX, footer, frame step indices and function
// counts. One mutation in eight is a plain byte mutation of the whole file (stale checksums and
// lengths), so the structural checks are fuzzed as well. What the target reads is exactly the
// input: a crash file is a .fvol that crashes `funcvol info`.
#include <algorithm>
#include <array>
#include <cstring>
#include <random>
#include <vector>

#include "funcvol/codec/sequence.h"
#include "funcvol/io/container.h"
#include "funcvol/io/container_format.h"
#include "fuzz_common.h"
#include "fuzz_inputs.h"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

using namespace funcvol;
namespace fs = std::filesystem;

// ---- the structure-aware mutator ----

std::uint32_t get32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}
std::uint64_t get64(const std::uint8_t* p) { return get32(p) | std::uint64_t(get32(p + 4)) << 32; }
void put(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void set(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) bytes[at + std::size_t(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

struct Section {
  std::uint32_t tag = 0;
  std::vector<std::uint8_t> payload;
};
struct Parsed {
  std::vector<std::uint8_t> header;  // 12 bytes
  std::vector<Section> sections;
  std::vector<std::uint8_t> trailer;  // what follows the last section (normally the footer)
};

bool parse(const std::uint8_t* d, std::size_t n, Parsed& p) {
  if (n < container::kHeaderBytes) return false;
  p.header.assign(d, d + container::kHeaderBytes);
  std::size_t pos = container::kHeaderBytes;
  while (n - pos >= container::kSectionHeaderBytes) {
    const std::uint32_t tag = get32(d + pos);
    const std::uint64_t len = get64(d + pos + 4);
    const std::size_t left = n - pos - container::kSectionHeaderBytes;
    if (len > left || left - len < container::kChecksumBytes) break;
    const std::uint8_t* payload = d + pos + container::kSectionHeaderBytes;
    p.sections.push_back({tag, {payload, payload + len}});
    pos += container::kSectionHeaderBytes + len + container::kChecksumBytes;
    if (tag == container::kTagIndex) break;
  }
  p.trailer.assign(d + pos, d + n);
  return !p.sections.empty();
}

std::vector<std::uint8_t> serialize(Parsed& p, bool fix_up) {
  const std::uint32_t version = get32(p.header.data() + 8);
  const std::uint64_t fbytes = container::function_bytes(version);
  std::vector<std::uint8_t> out = p.header;
  std::vector<std::uint64_t> frame_offsets;
  std::uint64_t index_offset = 0;
  bool has_index = false;
  for (Section& s : p.sections) {
    // Versions 1–2 only: a version-3 frame's fields are varints and a coded stream.
    if (fix_up && version < 3 && s.tag == container::kTagFrame &&
        s.payload.size() >= container::kFrameFixedBytes) {
      set(s.payload, 4, frame_offsets.size(), 4);  // the step index is the frame's position
      const std::uint64_t functions = (s.payload.size() - container::kFrameFixedBytes) / fbytes;
      set(s.payload, container::kFrameFixedBytes - 4, functions, 4);
    }
    if (fix_up && s.tag == container::kTagIndex) {
      s.payload.clear();
      put(s.payload, frame_offsets.size(), 8);
      for (std::uint64_t o : frame_offsets) put(s.payload, o, 8);
    }
    if (s.tag == container::kTagFrame) frame_offsets.push_back(out.size());
    if (s.tag == container::kTagIndex) {
      index_offset = out.size();
      has_index = true;
    }
    put(out, s.tag, 4);
    put(out, s.payload.size(), 8);
    out.insert(out.end(), s.payload.begin(), s.payload.end());
    put(out, container::checksum(s.payload), 8);
  }
  if (fix_up && has_index) {
    put(out, index_offset, 8);
    out.insert(out.end(), container::kEndMagic.begin(), container::kEndMagic.end());
  } else {
    out.insert(out.end(), p.trailer.begin(), p.trailer.end());
  }
  return out;
}

std::size_t raw_mutate(std::uint8_t* data, std::size_t size, std::size_t max_size) {
  return LLVMFuzzerMutate(data, size, max_size);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path& file = fuzz::scratch_path("container");
  fuzz::write_file(file, fuzz::as_text(data, size));
  try {
    funcvol::fuzz::read_container(file);
  } catch (const funcvol::Error& e) {
    funcvol::fuzz::rejected(e);  // the correct rejection
  }
  return 0;
}

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int seed) {
  std::minstd_rand rng(seed);
  Parsed p;
  if (rng() % 8 == 0 || !parse(data, size, p)) return raw_mutate(data, size, max_size);
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  std::vector<std::size_t> frames;
  for (std::size_t i = 0; i < p.sections.size(); ++i)
    if (p.sections[i].tag == container::kTagFrame) frames.push_back(i);
  const unsigned op = rng() % 20;
  if (op < 2 && !frames.empty()) {  // a frame twice (P-frame runs, long files)
    const Section copy = p.sections[frames[pick(frames.size())]];
    p.sections.insert(p.sections.begin() + std::ptrdiff_t(frames[pick(frames.size())]), copy);
  } else if (op < 4 && p.sections.size() > 1) {  // a section fewer
    p.sections.erase(p.sections.begin() + std::ptrdiff_t(pick(p.sections.size())));
  } else if (op < 5 && p.sections.size() > 1) {  // two sections swapped
    std::swap(p.sections[pick(p.sections.size())], p.sections[pick(p.sections.size())]);
  } else if (op < 6) {  // the header (format version)
    p.header[8] = static_cast<std::uint8_t>(rng() % 4);
  } else {  // one payload: META (JSON) half the time, else any section
    Section& s = p.sections[rng() % 2 == 0 ? 0 : pick(p.sections.size())];
    const std::size_t len = s.payload.size();
    const std::size_t cap = std::min<std::size_t>(max_size, 2 * len + 64);
    s.payload.resize(std::max(cap, len));
    s.payload.resize(len == 0 && cap == 0 ? 0 : LLVMFuzzerMutate(s.payload.data(), len, cap));
  }
  const std::vector<std::uint8_t> out = serialize(p, rng() % 10 != 0);
  if (out.size() > max_size) return raw_mutate(data, size, max_size);
  std::memcpy(data, out.data(), out.size());
  return out.size();
}
