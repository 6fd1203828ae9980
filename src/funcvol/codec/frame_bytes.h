// codec/frame_bytes: a Frame as bytes — the FRAM payload of the .fvol container (docs/FORMAT.md,
// "FRAM": 88 fixed bytes, then 7 float32 per function in format version 1, 11 with the rotation in
// version 2) and the rules a frame must satisfy to be stored. The one serialisation of a Frame:
// the container writes and reads it, and the frame messages between MPI ranks
// (codec/frame_message) carry it, so the two cannot drift apart. No file I/O; decoders check
// every count against the bytes present before sizing anything by it.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "funcvol/codec/frame.h"
#include "funcvol/core/byte_buffer.h"

namespace funcvol {

inline constexpr std::uint64_t kFrameFixedBytes = 88;        // FRAM payload before the functions
inline constexpr std::uint64_t kFunctionBytes = 28;          // 7 × float32 (format version 1)
inline constexpr std::uint64_t kOrientedFunctionBytes = 44;  // 11 × float32 (version 2)
constexpr std::uint64_t function_bytes(std::uint32_t version) {
  return version >= 2 ? kOrientedFunctionBytes : kFunctionBytes;
}

// Appends frame `index` as a FRAM payload of format `version` (1: the rotation is not stored).
void encode_frame(ByteWriter& out, const Frame& frame, std::uint32_t index, std::uint32_t version);
std::vector<std::uint8_t> encode_frame(const Frame& frame, std::uint32_t index,
                                       std::uint32_t version);
// The whole of `payload` as frame `index`; throws Error starting with `context` when it is not a
// valid one (frame_problem).
Frame decode_frame(std::span<const std::uint8_t> payload, std::size_t index, std::uint32_t version,
                   const std::string& context);
// Empty when `frame` is a valid step `index` of a sequence stored in format `version`; otherwise
// the problem, for a message.
std::string frame_problem(const Frame& frame, std::size_t index, std::uint32_t version);

}  // namespace funcvol
