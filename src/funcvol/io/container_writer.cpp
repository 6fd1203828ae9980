#include <fmt/format.h>

#include <stdexcept>

#include "funcvol/core/byte_buffer.h"
#include "funcvol/core/error.h"
#include "funcvol/io/container.h"
#include "funcvol/io/container_format.h"

#ifndef FUNCVOL_VERSION
#define FUNCVOL_VERSION "unknown"
#endif

namespace funcvol {
using namespace container;

ContainerWriter::ContainerWriter(std::filesystem::path out, const SequenceInfo& info,
                                 bool overwrite)
    : file_(std::move(out), overwrite) {
  SequenceInfo stored = info;
  if (stored.program_version.empty()) stored.program_version = FUNCVOL_VERSION;
  if (std::string problem = info_problem(stored); !problem.empty())
    throw Error(file_.target().string() + ": cannot write metadata: " + problem);
  ByteWriter header;
  header.raw(kMagic);
  format_ = frame_format_for(info.settings);
  // Version 4 with domain.axis_scale is version 5 (version 6 holds weights or none).
  if (info.domain.weighted() && format_.version == 4) format_.version = 5;
  format_.points_per_step = info.points_per_step;
  framing_ = section_framing(format_.version);
  header.u32(format_.version);
  file_.write(header.bytes());
  write_section(kTagMeta, encode_meta(stored));
}

void ContainerWriter::write_section(std::uint32_t tag, const std::vector<std::uint8_t>& payload) {
  ByteWriter head;
  framing_.write_header(head, tag, payload.size());
  ByteWriter tail;
  framing_.write_checksum(tail, payload);
  file_.write(head.bytes());
  file_.write(payload);
  file_.write(tail.bytes());
}

void ContainerWriter::write_frame(const Frame& frame) {
  if (finished_) throw std::logic_error("ContainerWriter::write_frame after finish()");
  const std::size_t index = frames_;
  // Refuse here what the reader would refuse, so that a file we write is always a file we read.
  if (std::string problem = frame_problem(frame, index, format_); !problem.empty())
    throw Error(
        fmt::format("{}: cannot write frame {}: {}", file_.target().string(), index, problem));
  std::vector<std::uint8_t> payload;
  try {
    // (Version 6 advances context_ only when the frame is coded.)
    payload = encode_frame(frame, static_cast<std::uint32_t>(index), format_, &context_);
  } catch (const Error& e) {
    throw Error(
        fmt::format("{}: cannot write frame {}: {}", file_.target().string(), index, e.what()));
  }
  if (grouped_sections(format_.version)) {
    // Version 7: the group's frames wait for the next I-frame (or finish) and go out as one GRUP.
    if (frame.type == FrameType::I) write_group();
    group_lengths_.push_back(payload.size());
    group_.insert(group_.end(), payload.begin(), payload.end());
    ++frames_;
    return;
  }
  frame_offsets_.push_back(file_.size());
  write_section(kTagFrame, payload);
  ++frames_;
}

std::uint64_t ContainerWriter::bytes_written() const {
  if (group_lengths_.empty()) return file_.size();
  ByteWriter head;
  framing_.write_header(head, kTagGroup, group_.size());
  return file_.size() + head.bytes().size() + group_.size() + framing_.checksum_bytes();
}

void ContainerWriter::write_group() {
  if (group_lengths_.empty()) return;
  write_section(kTagGroup, group_);
  groups_.push_back(std::move(group_lengths_));
  group_lengths_.clear();
  group_.clear();
}

void ContainerWriter::finish() {
  if (finished_) throw std::logic_error("ContainerWriter::finish called twice");
  write_group();
  const std::uint64_t index_offset = file_.size();
  ByteWriter index;
  if (grouped_sections(format_.version)) {
    // Version 7: per group its frame count and each frame's payload length.
    index.varint(groups_.size());
    for (const std::vector<std::uint64_t>& lengths : groups_) {
      index.varint(lengths.size());
      for (std::uint64_t length : lengths) index.varint(length);
    }
  } else if (framing_.compact) {
    // Version 3: the count and each FRAM section's size; offsets follow from META's end.
    index.varint(frame_offsets_.size());
    for (std::size_t k = 0; k < frame_offsets_.size(); ++k)
      index.varint((k + 1 < frame_offsets_.size() ? frame_offsets_[k + 1] : index_offset) -
                   frame_offsets_[k]);
  } else {
    index.reserve(8 + 8 * frame_offsets_.size());
    index.u64(frame_offsets_.size());
    for (std::uint64_t offset : frame_offsets_) index.u64(offset);
  }
  write_section(kTagIndex, index.bytes());
  ByteWriter footer;
  footer.u64(index_offset);
  footer.raw(kEndMagic);
  file_.write(footer.bytes());
  file_.commit();
  finished_ = true;
}

void write_sequence(const std::filesystem::path& out, const Sequence& sequence, bool overwrite) {
  ContainerWriter writer(out, sequence.info, overwrite);
  for (const Frame& frame : sequence.frames) writer.write_frame(frame);
  writer.finish();
}

}  // namespace funcvol
