// Reading walks the file front to back by section headers rather than trusting the footer, so a
// cut file is reported as "truncated: section FRAM 3 needs …" at the place it was cut, and the
// index is then checked against what the walk found instead of being believed.
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <system_error>

#include "funcvol/core/byte_buffer.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/container_format.h"
#include "funcvol/io/step_cursor.h"

namespace funcvol {
using namespace container;

namespace {

bool starts_with(std::span<const std::uint8_t> bytes, std::string_view prefix) {
  return bytes.size() >= prefix.size() && std::equal(prefix.begin(), prefix.end(), bytes.begin());
}

// The magic's CR LF ... LF after "FVOL", as it looks after a text-mode copy in either direction.
bool looks_line_converted(std::span<const std::uint8_t> head) {
  using namespace std::string_view_literals;
  return starts_with(head, "FVOL\n\x1a\n"sv) || starts_with(head, "FVOL\r\r\n\x1a"sv) ||
         starts_with(head, "FVOL\r\n\x1a\r"sv);
}

// A section's payload and checksum, saturating: a corrupt length near 2^64 must not wrap around
// into a small number that passes the size check.
std::uint64_t with_checksum(std::uint64_t length, std::uint64_t checksum_bytes) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  return length > kMax - checksum_bytes ? kMax : length + checksum_bytes;
}

}  // namespace

ContainerReader::ContainerReader(std::filesystem::path file)
    : path_(std::move(file)), name_(path_.string()) {
  std::error_code ec;
  auto status = std::filesystem::status(path_, ec);
  if (ec) fail("cannot open: " + ec.message());
  if (std::filesystem::is_directory(status)) fail("is a directory, not a funcvol container");
  file_size_ = std::filesystem::file_size(path_, ec);
  if (ec) fail("cannot open: " + ec.message());
  in_.open(path_, std::ios::binary);
  if (!in_) fail(std::string("cannot open: ") + std::strerror(errno));
  read_header();
  read_sections();
}

void ContainerReader::fail(const std::string& problem) const {
  throw Error(name_ + ": " + problem);
}

void ContainerReader::require(std::uint64_t position, std::uint64_t needed,
                              const std::string& what) const {
  const std::uint64_t left = file_size_ - std::min(position, file_size_);
  if (needed > left) fail(fmt::format("truncated: {} needs {} bytes, {} left", what, needed, left));
}

// Callers have checked `size` against the file size, so this never allocates more than the file.
std::vector<std::uint8_t> ContainerReader::read_at(std::uint64_t offset, std::uint64_t size) {
  std::vector<std::uint8_t> bytes(size);
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  in_.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in_.gcount()) != size)
    fail(fmt::format("read of {} bytes at offset {} failed (did the file change?)", size, offset));
  return bytes;
}

void ContainerReader::read_header() {
  if (file_size_ == 0) fail("not a funcvol container (empty file)");
  auto head = read_at(0, std::min(file_size_, kHeaderBytes));
  const std::size_t compared = std::min<std::size_t>(head.size(), kMagic.size());
  if (!std::equal(head.begin(), head.begin() + static_cast<std::ptrdiff_t>(compared),
                  kMagic.begin())) {
    if (looks_line_converted(head))
      fail(
          "not a funcvol container (bad magic: its line-end bytes were converted, as by a "
          "text-mode copy; copy the file in binary mode)");
    fail("not a funcvol container (bad magic)");
  }
  require(0, kHeaderBytes, "header");
  const std::uint32_t version = ByteReader({head.data() + 8, 4}, name_).u32();
  if (version > kContainerFormatVersion)
    fail(
        fmt::format("format version {} is newer than this funcvol reads (up to {}); "
                    "use a newer funcvol",
                    version, kContainerFormatVersion));
  if (version < 1) fail(fmt::format("unsupported format version {}", version));
  version_ = version;
  framing_ = section_framing(version);
  grouped_ = grouped_sections(version);
}

std::uint64_t ContainerReader::end_of(const SectionHeader& s) const {
  return s.offset + s.header_bytes + s.length + framing_.checksum_bytes();
}

ContainerReader::SectionHeader ContainerReader::read_section_header(std::uint64_t position,
                                                                    const std::string& what) {
  SectionHeader s;
  s.offset = position;
  if (!framing_.compact) {
    require(position, kSectionHeaderBytes, what);
    auto bytes = read_at(position, kSectionHeaderBytes);
    ByteReader r(bytes, name_);
    s.tag = r.u32();
    s.length = r.u64();
    s.header_bytes = kSectionHeaderBytes;
    return s;
  }
  // Version 3: tag and a LEB128 length of 1 to 10 bytes.
  require(position, 5, what);
  const std::uint64_t left = file_size_ - position;
  auto bytes = read_at(position, std::min(left, framing_.max_header_bytes()));
  ByteReader r(bytes, name_ + ": " + what);
  s.tag = r.u32();
  try {
    s.length = r.varint();
  } catch (const Error&) {
    fail(
        fmt::format("{}: its length is not a valid variable-length integer (file corrupt or "
                    "truncated)",
                    what));
  }
  s.header_bytes = r.position();
  return s;
}

std::vector<std::uint8_t> ContainerReader::read_payload(const SectionHeader& s,
                                                        const std::string& what) {
  const std::uint64_t needed = with_checksum(s.length, framing_.checksum_bytes());
  require(s.offset + s.header_bytes, needed, what);
  auto bytes = read_at(s.offset + s.header_bytes, needed);
  const std::span<const std::uint8_t> all(bytes);
  if (!framing_.checksum_matches(all.first(s.length),
                                 all.subspan(s.length, framing_.checksum_bytes())))
    fail(fmt::format("checksum mismatch in {} (file corrupt)", what));
  bytes.resize(s.length);
  return bytes;
}

void ContainerReader::read_sections() {
  const SectionHeader meta = read_section_header(kHeaderBytes, "section header of META");
  if (meta.tag != kTagMeta)
    fail(fmt::format("first section is '{}', expected META (file corrupt)", tag_name(meta.tag)));
  info_ = decode_meta(read_payload(meta, "section META"), name_ + ": section META");
  info_.settings.format_version = version_;
  const bool quantised = info_.settings.quant_budget > 0;
  if (quantised != (version_ >= 3))
    fail(
        fmt::format("section META: settings.quant_budget is {} but the file is format version {} "
                    "(versions 3 to 9 are exactly the quantised files; file corrupt)",
                    info_.settings.quant_budget, version_));
  if (version_ < 3 && (version_ == 2) != (info_.settings.basis == Basis::Oriented)) {
    fail(
        fmt::format("section META: settings.basis is {} but the file is format version {} "
                    "(version 2 is exactly the oriented basis; file corrupt)",
                    info_.settings.basis == Basis::Oriented ? "oriented" : "axis", version_));
  }
  if (version_ == 8 && info_.settings.basis != Basis::Oriented)
    fail(
        "section META: settings.basis is axis but the file is format version 8 (version 8 is "
        "exactly the quantised oriented files; file corrupt)");
  if (version_ <= 5 && (version_ == 5) != info_.domain.weighted())
    fail(
        fmt::format("section META: domain.axis_scale is {} but the file is format version {} "
                    "(version 5 is exactly the files with axis weights; file corrupt)",
                    info_.domain.weighted() ? "given" : "absent (or 1, 1, 1)", version_));
  format_ = frame_format_for(info_.settings);
  format_.points_per_step = info_.points_per_step;

  std::uint64_t position = end_of(meta);
  for (;;) {
    const std::size_t k = grouped_ ? groups_.size() : frames_.size();
    const char* unit = grouped_ ? "GRUP" : "FRAM";
    if (position == file_size_)
      fail(
          fmt::format("truncated: the file ends after {} {} with no INDX section "
                      "(the writer did not finish)",
                      k, grouped_ ? "groups of frames" : "frames"));
    const std::string after = k == 0 ? "META" : fmt::format("{} {}", unit, k - 1);
    SectionHeader s = read_section_header(position, "the section header after " + after);
    if (s.tag == kTagIndex) {
      read_index(s);
      return;
    }
    if (grouped_) {
      // Version 7: one section per group; its frames are found from INDX.
      if (s.tag != kTagGroup)
        fail(fmt::format("unexpected section '{}' at offset {} after {} (file corrupt)",
                         tag_name(s.tag), position, after));
      const std::string what = fmt::format("section GRUP {}", k);
      if (s.length < kMinFrameBytesV6)
        fail(fmt::format("{} is {} bytes; a group is at least one frame of {} bytes (file corrupt)",
                         what, s.length, kMinFrameBytesV6));
      require(position + s.header_bytes, with_checksum(s.length, framing_.checksum_bytes()), what);
      groups_.push_back(s);
      position = end_of(s);
      continue;
    }
    if (s.tag != kTagFrame)
      fail(fmt::format("unexpected section '{}' at offset {} after {} (file corrupt)",
                       tag_name(s.tag), position, after));
    const std::string what = fmt::format("section FRAM {}", k);
    // Only the shape here; the payload is checksummed and decoded by read_frame.
    if (version_ >= 3) {
      const std::uint64_t least = version_ >= 6   ? kMinFrameBytesV6
                                  : version_ >= 4 ? kMinFrameBytesV4
                                                  : kMinFrameBytesV3;
      if (s.length < least)
        fail(fmt::format("{} is {} bytes; a frame is at least {} bytes (file corrupt)", what,
                         s.length, least));
    } else if (s.length < kFrameFixedBytes ||
               (s.length - kFrameFixedBytes) % function_bytes(version_) != 0)
      fail(fmt::format("{} is {} bytes; a frame is {} + {}·n bytes (file corrupt)", what, s.length,
                       kFrameFixedBytes, function_bytes(version_)));
    require(position + s.header_bytes, with_checksum(s.length, framing_.checksum_bytes()), what);
    frames_.push_back(s);
    position = end_of(s);
  }
}

void ContainerReader::read_index(const SectionHeader& index) {
  if (grouped_) {
    read_index_v7(index);
  } else if (framing_.compact) {
    // Version 3: the count and each FRAM section's size, checked against the walk.
    auto payload = read_payload(index, "section INDX");
    ByteReader r(payload, name_ + ": section INDX");
    const std::uint64_t count = r.varint();
    if (count != frames_.size())
      fail(fmt::format("section INDX lists {} frames, the file holds {} (file corrupt)", count,
                       frames_.size()));
    for (std::size_t k = 0; k < frames_.size(); ++k)
      if (std::uint64_t size = r.varint(); size != end_of(frames_[k]) - frames_[k].offset)
        fail(fmt::format("section INDX gives FRAM {} {} bytes, it has {} (file corrupt)", k, size,
                         end_of(frames_[k]) - frames_[k].offset));
    if (r.remaining() != 0)
      fail(
          fmt::format("section INDX has {} bytes after its entries (file corrupt)", r.remaining()));
  } else {
    read_index_v1(index);
  }
  read_footer(index);
}

void ContainerReader::read_index_v7(const SectionHeader& index) {
  // Per group: its frame count and each frame's payload length, checked against the walk. Every
  // entry takes a byte of the checksummed payload, so the slots are bounded by the file.
  auto payload = read_payload(index, "section INDX");
  ByteReader r(payload, name_ + ": section INDX");
  const std::uint64_t count = r.varint();
  if (count != groups_.size())
    fail(fmt::format("section INDX lists {} groups of frames, the file holds {} (file corrupt)",
                     count, groups_.size()));
  // The shortest frame payload: version 9's P-frames store their statistics as differences.
  const std::uint64_t least = version_ >= 9 ? kMinFrameBytesV9 : kMinFrameBytesV6;
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const std::uint64_t frames = r.varint();
    if (frames == 0 || frames > groups_[g].length / least)
      fail(
          fmt::format("section INDX gives GRUP {} {} frames; its {} bytes hold 1 to {} (file "
                      "corrupt)",
                      g, frames, groups_[g].length, groups_[g].length / least));
    const std::size_t first = slots_.size();
    std::uint64_t start = 0;
    for (std::uint64_t k = 0; k < frames; ++k) {
      const std::uint64_t length = r.varint();
      if (length < least || length > groups_[g].length - start)
        fail(
            fmt::format("section INDX gives frame {} of GRUP {} {} bytes; {} of the group's are "
                        "left and a frame is at least {} (file corrupt)",
                        k, g, length, groups_[g].length - start, least));
      slots_.push_back({g, first, start, length});
      start += length;
    }
    if (start != groups_[g].length)
      fail(
          fmt::format("section INDX gives GRUP {} frames of {} bytes, its payload is {} (file "
                      "corrupt)",
                      g, start, groups_[g].length));
  }
  if (r.remaining() != 0)
    fail(fmt::format("section INDX has {} bytes after its entries (file corrupt)", r.remaining()));
}

void ContainerReader::read_index_v1(const SectionHeader& index) {
  if (index.length < 8 || (index.length - 8) % 8 != 0)
    fail(fmt::format("section INDX is {} bytes; an index is 8 + 8·n bytes (file corrupt)",
                     index.length));
  auto payload = read_payload(index, "section INDX");
  ByteReader r(payload, name_ + ": section INDX");
  const std::uint64_t count = r.u64();
  if (count != (index.length - 8) / 8)
    fail(fmt::format("section INDX lists {} frames in {} bytes (file corrupt)", count,
                     index.length));
  if (count != frames_.size())
    fail(fmt::format("section INDX lists {} frames, the file holds {} (file corrupt)", count,
                     frames_.size()));
  for (std::size_t k = 0; k < frames_.size(); ++k)
    if (std::uint64_t offset = r.u64(); offset != frames_[k].offset)
      fail(fmt::format("section INDX puts FRAM {} at offset {}, it is at {} (file corrupt)", k,
                       offset, frames_[k].offset));
}

void ContainerReader::read_footer(const SectionHeader& index) {
  const std::uint64_t position = end_of(index);
  require(position, kFooterBytes, "footer");
  auto footer = read_at(position, kFooterBytes);
  if (std::uint64_t offset = ByteReader(footer, name_).u64(); offset != index.offset)
    fail(fmt::format("footer puts INDX at offset {}, it is at {} (file corrupt)", offset,
                     index.offset));
  if (!std::equal(kEndMagic.begin(), kEndMagic.end(), footer.begin() + 8))
    fail("bad end magic in the footer (file corrupt)");
  if (const std::uint64_t extra = file_size_ - position - kFooterBytes; extra != 0)
    fail(fmt::format("{} bytes of unexpected data after the footer", extra));
}

std::uint64_t ContainerReader::bytes_per_function() const {
  return version_ >= 3 ? 0 : function_bytes(version_);
}

std::uint64_t ContainerReader::frame_bytes(std::size_t i) const {
  if (i >= frame_count())
    fail(fmt::format("frame {} out of range (the file has {} frames)", i, frame_count()));
  if (grouped_) return slots_[i].length;
  return end_of(frames_[i]) - frames_[i].offset;
}

std::uint64_t ContainerReader::function_count(std::size_t i) {
  if (i >= frame_count())
    fail(fmt::format("frame {} out of range (the file has {} frames)", i, frame_count()));
  if (grouped_)
    return frame_function_count(slot_payload(i), format_, fmt::format("{}: frame {}", name_, i));
  if (version_ < 3) return (frames_[i].length - kFrameFixedBytes) / function_bytes(version_);
  const std::string what = fmt::format("section FRAM {}", i);
  return frame_function_count(read_payload(frames_[i], what), format_, name_ + ": " + what);
}

std::span<const std::uint8_t> ContainerReader::slot_payload(std::size_t i) {
  const Slot& slot = slots_[i];
  if (cached_group_ != slot.group) {
    cached_group_ = std::size_t(-1);
    group_bytes_ = read_payload(groups_[slot.group], fmt::format("section GRUP {}", slot.group));
    cached_group_ = slot.group;
  }
  return std::span<const std::uint8_t>(group_bytes_).subspan(slot.start, slot.length);
}

Frame ContainerReader::read_frame_v7(std::size_t i) {
  const std::size_t first = slots_[i].first;
  auto what = [&](std::size_t k) {
    return fmt::format("{}: frame {} (GRUP {})", name_, k, slots_[k].group);
  };
  const std::size_t next = context_next_;
  context_next_ = kNoContext;  // until this read succeeds
  // In order, frame i − 1 of the same group left the context; else decode from the I-frame.
  std::size_t k = next == i && i != first ? i : first;
  for (; k <= i; ++k) {
    const std::span<const std::uint8_t> payload = slot_payload(k);
    if (k == first && !frame_is_intra(payload))
      fail(
          fmt::format("frame {} opens GRUP {} but is a P-frame (a group starts with its "
                      "I-frame; file corrupt)",
                      k, slots_[k].group));
    if (k != first && frame_is_intra(payload))
      fail(
          fmt::format("frame {} is an I-frame inside GRUP {} (a group's frames after its first "
                      "are P-frames; file corrupt)",
                      k, slots_[k].group));
    if (k == first) context_ = FrameContext{};
    Frame f = decode_frame(payload, k, format_, what(k), &context_);
    if (k == i) {
      context_next_ = i + 1;
      return f;
    }
  }
  throw std::logic_error("read_frame_v7: frame not reached");
}

Frame ContainerReader::read_frame(std::size_t i) {
  if (i >= frame_count())
    fail(fmt::format("frame {} out of range (the file has {} frames)", i, frame_count()));
  if (grouped_) return read_frame_v7(i);
  if (version_ >= 6) return read_frame_v6(i);
  const std::string what = fmt::format("section FRAM {}", i);
  return decode_frame(read_payload(frames_[i], what), i, format_, name_ + ": " + what);
}

Frame ContainerReader::read_frame_v6(std::size_t i) {
  auto what = [](std::size_t k) { return fmt::format("section FRAM {}", k); };
  std::vector<std::uint8_t> payload = read_payload(frames_[i], what(i));
  const std::size_t next = context_next_;
  context_next_ = kNoContext;  // until this read succeeds
  if (!frame_is_intra(payload) && next != i) {
    // A P-frame out of order: decode its group from the I-frame, found by the frames' flags.
    std::size_t first = i;
    while (first > 0) {
      --first;
      const SectionHeader& s = frames_[first];
      if (s.length > 0 && frame_is_intra(read_at(s.offset + s.header_bytes, 1))) break;
    }
    context_ = FrameContext{};
    for (std::size_t k = first; k < i; ++k)
      (void)decode_frame(read_payload(frames_[k], what(k)), k, format_, name_ + ": " + what(k),
                         &context_);
  }
  Frame f = decode_frame(payload, i, format_, name_ + ": " + what(i), &context_);
  context_next_ = i + 1;
  return f;
}

Sequence read_sequence(const std::filesystem::path& file) {
  ContainerReader reader(file);
  Sequence sequence;
  sequence.info = reader.info();
  // Bounded by the file: each frame occupies ≥ 108 bytes (versions 1–2) or 34 (version 3).
  sequence.frames.reserve(reader.frame_count());
  for (std::size_t i = 0; i < reader.frame_count(); ++i)
    sequence.frames.push_back(reader.read_frame(i));
  return sequence;
}

std::string steps_held_text(std::size_t frames) {
  if (frames == 0) return "the file holds no steps";
  if (frames == 1) return "the file has step 0 only";
  return fmt::format("the file has steps 0..{}", frames - 1);
}

Sequence read_sequence_through(const std::filesystem::path& file, std::size_t step) {
  StepCursor cursor(file);
  cursor.advance(step);
  return cursor.release();
}

}  // namespace funcvol
