// io/container: the .fvol file — an encoded Sequence on disk (layout byte by byte in
// docs/FORMAT.md). The writer streams: it holds one frame (version 7: one group of frames) at a
// time plus 8 bytes per frame of index, writes to a temporary beside the target and renames it into
// place on finish(), so no partial file ever appears under the target name. The reader checks
// magic, format version, every checksum, and every count and length against the file's size before
// allocating; anything wrong is a funcvol::Error of one line naming the file. This module must not
// encode, evaluate or render, must not trust any number read from a file before checking it, and
// must not include VTK.
#pragma once
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "funcvol/codec/frame.h"
#include "funcvol/codec/frame_bytes.h"
#include "funcvol/codec/sequence.h"
#include "funcvol/io/atomic_file.h"
#include "funcvol/io/container_format.h"

namespace funcvol {

// The container layout's own version, independent of the program version (as in zfp): it
// changes only when the bytes on disk change meaning. A reader refuses newer versions by name.
inline constexpr std::uint32_t kContainerFormatVersion = 9;  // the newest this build reads
// Version 1 holds axis-aligned functions only (7 floats each); version 2 adds each function's
// orientation (11 floats); version 3 holds quantised, range-coded functions of either basis;
// version 4 adds update frames and compact statistics; version 5 is 4 with axis weights; version
// 6 shares the coders' models and what a P-frame's header repeats within a group, so reading
// frame i decodes its group from the I-frame (kept for the next frame); version 7 is version 6
// with a group's frames in one section (one tag, length and checksum per group); version 8 is
// version 7 with a rotated function's rotation and centre steps from tighter bounds
// (core/quantiser.h); version 9 (the default) is version 8, or 7 for the axis basis, with a
// P-frame's statistics as differences from the frame before's. A file is version 3 to 9 exactly
// when settings.quant_budget > 0, and version 8 only with the oriented basis;
// otherwise version 2 exactly when settings.basis is oriented, so `encode --format-version 1`
// files stay readable by builds that know only version 1.

class ContainerWriter {
 public:
  // Creates the temporary and writes the header and the META section. Throws Error when `out`
  // exists and `overwrite` is false ("OUT.fvol: exists; use --force to overwrite"), or when
  // `info` holds a value the format cannot store (NaN, domain scale ≤ 0). An empty
  // info.program_version is stored as this program's FUNCVOL_VERSION.
  ContainerWriter(std::filesystem::path out, const SequenceInfo& info, bool overwrite);
  // Without finish(), removes the temporary: an encoder that throws leaves nothing behind.
  ~ContainerWriter() = default;
  ContainerWriter(ContainerWriter&&) noexcept = default;
  ContainerWriter& operator=(ContainerWriter&&) = delete;

  // Appends the next step. Throws Error, writing nothing, for a frame a reader would reject
  // (non-finite values, σ ≤ 0, a P-frame first, a type/mode mismatch); the writer stays usable.
  void write_frame(const Frame& frame);
  // Writes the index and footer, fsyncs and renames the file into place. Call once.
  void finish();

  std::size_t frames_written() const { return frames_; }
  // So far, a version-7 group's frames not yet written included with the section framing they
  // will be written in (so a group's framing counts with its first frame, the I-frame).
  std::uint64_t bytes_written() const;

 private:
  void write_section(std::uint32_t tag, const std::vector<std::uint8_t>& payload);
  void write_group();  // version 7: the pending group as one GRUP section (none pending: nothing)

  AtomicFile file_;
  std::size_t frames_ = 0;
  std::vector<std::uint64_t> frame_offsets_;  // versions 1–6: each FRAM section's
  // Version 7: the frame payloads of the group being gathered and their lengths, and the lengths
  // of the groups written (for INDX).
  std::vector<std::uint8_t> group_;
  std::vector<std::uint64_t> group_lengths_;
  std::vector<std::vector<std::uint64_t>> groups_;
  bool finished_ = false;
  FrameFormat format_;
  container::SectionFraming framing_;
  FrameContext context_;  // version 6: what the next frame starts from
};

class ContainerReader {
 public:
  // Opens the file and validates its whole structure: header, META (checksum and content), the
  // chain of section headers, INDX and footer. Frame payloads are checksummed when read, so
  // opening costs one small read per frame, not the whole file.
  explicit ContainerReader(std::filesystem::path file);

  const SequenceInfo& info() const { return info_; }
  std::size_t frame_count() const { return grouped_ ? slots_.size() : frames_.size(); }
  std::uint64_t file_size() const { return file_size_; }
  // From the section length, without reading the frame (for `funcvol info`).
  std::uint64_t function_count(std::size_t i);
  std::uint32_t format_version() const { return version_; }
  // 28 (version 1) or 44 (version 2); version 3 codes functions in varying lengths (0 here).
  std::uint64_t bytes_per_function() const;
  // Bytes of frame i's FRAM section (header, payload and checksum; version 7: its payload in its
  // GRUP section), without reading it.
  std::uint64_t frame_bytes(std::size_t i) const;
  // Reads, checksums and validates frame i; throws Error naming the file and the frame.
  Frame read_frame(std::size_t i);

  const std::filesystem::path& path() const { return path_; }

 private:
  struct SectionHeader {
    std::uint32_t tag = 0;
    std::uint64_t offset = 0;        // of the tag
    std::uint64_t header_bytes = 0;  // tag and length
    std::uint64_t length = 0;        // of the payload
  };
  // The byte after the section (its checksum's end).
  std::uint64_t end_of(const SectionHeader& s) const;
  [[noreturn]] void fail(const std::string& problem) const;
  void require(std::uint64_t position, std::uint64_t needed, const std::string& what) const;
  std::vector<std::uint8_t> read_at(std::uint64_t offset, std::uint64_t size);
  SectionHeader read_section_header(std::uint64_t position, const std::string& what);
  std::vector<std::uint8_t> read_payload(const SectionHeader& section, const std::string& what);
  void read_header();
  void read_sections();
  void read_index(const SectionHeader& index);
  void read_index_v1(const SectionHeader& index);
  void read_footer(const SectionHeader& index);
  Frame read_frame_v6(std::size_t i);
  void read_index_v7(const SectionHeader& index);
  Frame read_frame_v7(std::size_t i);
  // Version 7: frame i's payload, from its group's section (checksummed when first read).
  std::span<const std::uint8_t> slot_payload(std::size_t i);

  std::filesystem::path path_;
  std::string name_;  // path as the user gave it, for messages
  std::ifstream in_;
  std::uint64_t file_size_ = 0;
  SequenceInfo info_;
  std::vector<SectionHeader> frames_;  // versions 1–6: one FRAM section per frame
  // Version 7: the GRUP sections, and where each frame's payload lies in its group's (from INDX).
  struct Slot {
    std::size_t group = 0;
    std::size_t first = 0;    // the group's first frame
    std::uint64_t start = 0;  // in the group's payload
    std::uint64_t length = 0;
  };
  bool grouped_ = false;
  std::vector<SectionHeader> groups_;
  std::vector<Slot> slots_;
  std::size_t cached_group_ = std::size_t(-1);  // the group whose payload group_bytes_ holds
  std::vector<std::uint8_t> group_bytes_;
  std::uint32_t version_ = 0;
  FrameFormat format_;
  container::SectionFraming framing_;
  // Version 6: the context after frame context_next_ − 1 (kNoContext: none), so that reading the
  // frames in order decodes each once.
  static constexpr std::size_t kNoContext = std::size_t(-1);
  FrameContext context_;
  std::size_t context_next_ = kNoContext;
};

// One-call forms for tools and tests; write_sequence is all-or-nothing like ContainerWriter.
void write_sequence(const std::filesystem::path& out, const Sequence& sequence, bool overwrite);
Sequence read_sequence(const std::filesystem::path& file);
// Frames 0..step, enough to evaluate `step` (random access, paper Eq. 2); frames before its
// I-frame keep no functions. Throws Error naming the file when step is out of range.
Sequence read_sequence_through(const std::filesystem::path& file, std::size_t step);
// "the file has steps 0..99", "the file has step 0 only", "the file holds no steps".
std::string steps_held_text(std::size_t frames);

}  // namespace funcvol
