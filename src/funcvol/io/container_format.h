// io/container_format: the byte-level pieces of the .fvol layout shared by ContainerWriter and
// ContainerReader — constants, section payload encoders and decoders, and the validity rules both
// sides enforce (docs/FORMAT.md is the reference; change them together). Internal to io/; it does
// no file I/O, and decoders must check every count against the bytes actually present.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "funcvol/codec/frame.h"
#include "funcvol/codec/frame_bytes.h"
#include "funcvol/codec/sequence.h"
#include "funcvol/core/byte_buffer.h"

namespace funcvol::container {

// PNG-style: the CR LF catches CRLF→LF conversion, the final LF catches LF→CRLF, and 0x1a (DOS
// end-of-file) stops `type` from dumping binary to a terminal.
inline constexpr std::array<std::uint8_t, 8> kMagic = {'F', 'V', 'O', 'L', '\r', '\n', 0x1a, '\n'};
inline constexpr std::array<std::uint8_t, 8> kEndMagic = {'F', 'V', 'O', 'L', 'E', 'N', 'D', '\n'};

inline constexpr std::uint64_t kHeaderBytes = 12;         // magic + u32 format version
inline constexpr std::uint64_t kSectionHeaderBytes = 12;  // u32 tag + u64 payload length
inline constexpr std::uint64_t kChecksumBytes = 8;        // u64 XXH64 of the payload
inline constexpr std::uint64_t kFooterBytes = 16;         // u64 INDX offset + end magic
// FRAM payloads: codec/frame_bytes.h (shared with the MPI frame messages).
using funcvol::decode_frame;
using funcvol::encode_frame;
using funcvol::format_version_for;
using funcvol::frame_format_for;
using funcvol::frame_function_count;
using funcvol::frame_problem;
using funcvol::FrameFormat;
using funcvol::function_bytes;
using funcvol::kFrameFixedBytes;
using funcvol::kFunctionBytes;
using funcvol::kOrientedFunctionBytes;

// A tag is its four ASCII bytes in file order, read as a little-endian u32.
constexpr std::uint32_t make_tag(const char (&name)[5]) {
  return std::uint32_t(std::uint8_t(name[0])) | std::uint32_t(std::uint8_t(name[1])) << 8 |
         std::uint32_t(std::uint8_t(name[2])) << 16 | std::uint32_t(std::uint8_t(name[3])) << 24;
}
inline constexpr std::uint32_t kTagMeta = make_tag("META");
inline constexpr std::uint32_t kTagFrame = make_tag("FRAM");
inline constexpr std::uint32_t kTagIndex = make_tag("INDX");
inline constexpr std::uint32_t kTagGroup = make_tag("GRUP");  // version 7: a group's frames
// Version 7 holds a group's frames in one GRUP section (docs/FORMAT.md, "Version 7").
constexpr bool grouped_sections(std::uint32_t version) { return version >= 7; }

// "FRAM", or "0x12345678" when the bytes are not printable (a corrupt tag).
std::string tag_name(std::uint32_t tag);
std::uint64_t checksum(std::span<const std::uint8_t> payload);

// How a section is framed: versions 1–2 as tag, u64 length, payload, XXH64 (20 bytes around the
// payload); version 3 as tag, LEB128 length, payload, XXH32 (9–18 bytes), since a file of a
// hundred small frames would otherwise spend a tenth of its bytes on framing.
struct SectionFraming {
  bool compact = false;  // version 3
  std::uint64_t checksum_bytes() const { return compact ? 4 : 8; }
  // The tag and length, as written before a payload of `length` bytes.
  void write_header(ByteWriter& w, std::uint32_t tag, std::uint64_t length) const;
  void write_checksum(ByteWriter& w, std::span<const std::uint8_t> payload) const;
  // The stored checksum (checksum_bytes() of `bytes`) matches `payload`.
  bool checksum_matches(std::span<const std::uint8_t> payload,
                        std::span<const std::uint8_t> stored) const;
  // The most bytes a section header can take (tag and the longest length).
  std::uint64_t max_header_bytes() const { return compact ? 14 : 12; }
};
inline SectionFraming section_framing(std::uint32_t version) { return {version >= 3}; }

// META: UTF-8 JSON. Invalid UTF-8 in strings is replaced by U+FFFD rather than refused, since
// file names on POSIX need not be UTF-8 and the metadata is descriptive only.
std::vector<std::uint8_t> encode_meta(const SequenceInfo& info);
// `context` ("x.fvol: section META") starts every Error message.
SequenceInfo decode_meta(std::span<const std::uint8_t> payload, const std::string& context);
// Empty when `info` can be stored and read back; otherwise the problem, for a message.
std::string info_problem(const SequenceInfo& info);

}  // namespace funcvol::container
