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
#include "funcvol/codec/sequence.h"

namespace funcvol::container {

// PNG-style: the CR LF catches CRLF→LF conversion, the final LF catches LF→CRLF, and 0x1a (DOS
// end-of-file) stops `type` from dumping binary to a terminal.
inline constexpr std::array<std::uint8_t, 8> kMagic = {'F', 'V', 'O', 'L', '\r', '\n', 0x1a, '\n'};
inline constexpr std::array<std::uint8_t, 8> kEndMagic = {'F', 'V', 'O', 'L', 'E', 'N', 'D', '\n'};

inline constexpr std::uint64_t kHeaderBytes = 12;         // magic + u32 format version
inline constexpr std::uint64_t kSectionHeaderBytes = 12;  // u32 tag + u64 payload length
inline constexpr std::uint64_t kChecksumBytes = 8;        // u64 XXH64 of the payload
inline constexpr std::uint64_t kFooterBytes = 16;         // u64 INDX offset + end magic
inline constexpr std::uint64_t kFrameFixedBytes = 88;     // FRAM payload before the functions
inline constexpr std::uint64_t kFunctionBytes = 28;       // 7 × float32 (format version 1)
inline constexpr std::uint64_t kOrientedFunctionBytes = 44;  // 11 × float32 (version 2)
constexpr std::uint64_t function_bytes(std::uint32_t version) {
  return version >= 2 ? kOrientedFunctionBytes : kFunctionBytes;
}
// The format version a sequence with these settings is written in.
constexpr std::uint32_t format_version_for(const EncoderSettings& s) {
  return s.basis == Basis::Oriented ? 2 : 1;
}

// A tag is its four ASCII bytes in file order, read as a little-endian u32.
constexpr std::uint32_t make_tag(const char (&name)[5]) {
  return std::uint32_t(std::uint8_t(name[0])) | std::uint32_t(std::uint8_t(name[1])) << 8 |
         std::uint32_t(std::uint8_t(name[2])) << 16 | std::uint32_t(std::uint8_t(name[3])) << 24;
}
inline constexpr std::uint32_t kTagMeta = make_tag("META");
inline constexpr std::uint32_t kTagFrame = make_tag("FRAM");
inline constexpr std::uint32_t kTagIndex = make_tag("INDX");

// "FRAM", or "0x12345678" when the bytes are not printable (a corrupt tag).
std::string tag_name(std::uint32_t tag);
std::uint64_t checksum(std::span<const std::uint8_t> payload);

// META: UTF-8 JSON. Invalid UTF-8 in strings is replaced by U+FFFD rather than refused, since
// file names on POSIX need not be UTF-8 and the metadata is descriptive only.
std::vector<std::uint8_t> encode_meta(const SequenceInfo& info);
// `context` ("x.fvol: section META") starts every Error message.
SequenceInfo decode_meta(std::span<const std::uint8_t> payload, const std::string& context);
// Empty when `info` can be stored and read back; otherwise the problem, for a message.
std::string info_problem(const SequenceInfo& info);

std::vector<std::uint8_t> encode_frame(const Frame& frame, std::uint32_t index,
                                       std::uint32_t version);
Frame decode_frame(std::span<const std::uint8_t> payload, std::size_t index,
                   std::uint32_t version, const std::string& context);
// Empty when `frame` is a valid step `index` of a sequence in a file of format `version`;
// otherwise the problem.
std::string frame_problem(const Frame& frame, std::size_t index, std::uint32_t version);

}  // namespace funcvol::container
