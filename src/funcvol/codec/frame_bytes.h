// codec/frame_bytes: a Frame as bytes — the FRAM payload of the .fvol container (docs/FORMAT.md,
// "FRAM") — and the rules a frame must satisfy to be stored. Format versions 1 and 2: 88 fixed
// bytes, then 7 float32 per function (11 with the rotation in version 2). Version 3: a compact
// header (flags, varints, float32 statistics), the frame's quantisation budget and its functions
// as a range-coded stream of quantisation codes (codec/function_coding). Version 4: the same with
// binary16 statistics and, for mode-4 frames, the change stream. Version 6: version 4 coded
// within a group — the streams' models carry from frame to frame, and a P-frame's header leaves
// out what the frames before it fix (FrameContext). Version 7: version 6's payload, a P-frame's
// budget left out where it is its group's last (the container puts a group in one section). The
// one serialisation of a Frame: the container writes and reads it, and the frame messages between
// MPI ranks (codec/frame_message) carry it, so the two cannot drift apart. No file I/O; decoders
// check every count against the bytes present before sizing anything by it.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "funcvol/codec/frame.h"
#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/sequence.h"
#include "funcvol/core/byte_buffer.h"

namespace funcvol {

inline constexpr std::uint64_t kFrameFixedBytes = 88;        // versions 1–2: before the functions
inline constexpr std::uint64_t kFunctionBytes = 28;          // 7 × float32 (format version 1)
inline constexpr std::uint64_t kOrientedFunctionBytes = 44;  // 11 × float32 (version 2)
inline constexpr std::uint64_t kMinFrameBytesV3 = 25;        // a version-3 FRAM with no functions
inline constexpr std::uint64_t kMinFrameBytesV4 = 19;        // a version-4 FRAM with no functions
inline constexpr std::uint64_t kMinFrameBytesV6 = 13;        // a version-6 FRAM with no functions
inline constexpr std::uint64_t kMinFrameBytesV9 = 6;  // a version-9 P-frame with no functions
inline constexpr int kAdaptShiftV6 = 5;  // the final adaptation shift of version 6's models
constexpr std::uint64_t function_bytes(std::uint32_t version) {
  return version >= 2 ? kOrientedFunctionBytes : kFunctionBytes;
}

// How a frame is laid out: the format version, and (version 3) whether its quantisation codes
// hold rotations (settings.basis is oriented; versions 1 and 2 imply it).
struct FrameFormat {
  std::uint32_t version = 1;
  bool rotated = false;
  // Version 4: META's points_per_step, which a frame of that many points does not repeat.
  std::uint64_t points_per_step = 0;
};

// The format version a sequence with these settings is written in: settings.format_version when
// set, else 9 (quantised functions), else 1 (axis-aligned) or 2 (oriented).
constexpr std::uint32_t format_version_for(const EncoderSettings& s) {
  if (s.format_version != 0) return s.format_version;
  if (s.quant_budget > 0) return 9;
  return s.basis == Basis::Oriented ? 2 : 1;
}
constexpr FrameFormat frame_format_for(const EncoderSettings& s,
                                       std::uint64_t points_per_step = 0) {
  return {format_version_for(s), s.basis == Basis::Oriented, points_per_step};
}
// The quantisation rules of a layout (versions 3 and later) and of a sequence's settings.
constexpr QuantRules quant_rules_for(const FrameFormat& f) {
  return {f.rotated, rotated_steps_for(f.version)};
}
constexpr QuantRules quant_rules_for(const EncoderSettings& s) {
  return quant_rules_for(frame_format_for(s));
}

// What a version-6 frame takes from the frames before it in its group (docs/FORMAT.md "Version
// 6"): the streams' models as the previous frame left them, its offset and |L(t−1)| (version 7:
// and the last budget; version 9: and its statistics). An I-frame starts afresh; a writer and a
// reader each keep one and advance it frame by frame.
struct FrameContext {
  FrameContext() {
    models.adapt_shift = kAdaptShiftV6;
    models.by_lambda = true;
  }
  StreamModels models;
  double offset = 0;
  std::uint64_t list_size = 0;  // |L(t)| of the last frame coded
  // The group's last quantisation budget (0: none yet); version 7 carries it to P-frames.
  float budget = 0;
  // Version 9: the last frame's scale and statistics as stored (float32 and bfloat16 bit
  // patterns; e^prev 0 where it stored none), which a P-frame's differences refer to.
  struct ReportBits {
    std::uint32_t scale = 0, e_max_curr = 0;
    std::uint16_t e_rms_curr = 0, e_max_prev = 0, e_rms_prev = 0;
  } report;
  bool started = false;  // a frame of the group has been coded (a P-frame needs one)
};

// Appends frame `index` as a FRAM payload (version 1: the rotation is not stored). Version 6
// needs `context` (the frames before it in its group) and advances it; the other versions
// ignore it. Throws Error for a version-6 frame its context cannot precede (a P-frame first,
// `evaluated` or `base` not what the list gives).
void encode_frame(ByteWriter& out, const Frame& frame, std::uint32_t index, FrameFormat format,
                  FrameContext* context = nullptr);
std::vector<std::uint8_t> encode_frame(const Frame& frame, std::uint32_t index, FrameFormat format,
                                       FrameContext* context = nullptr);
// The whole of `payload` as frame `index`; throws Error starting with `context` when it is not a
// valid one (frame_problem). Version 6 needs `group` (advanced only when the frame decodes).
Frame decode_frame(std::span<const std::uint8_t> payload, std::size_t index, FrameFormat format,
                   const std::string& context, FrameContext* group = nullptr);
// Whether a version-6 FRAM payload is an I-frame (its flags; nothing else is checked).
bool frame_is_intra(std::span<const std::uint8_t> payload);
// Only the function count of a FRAM payload (version 3 reads the header; versions 1–2 divide).
std::uint64_t frame_function_count(std::span<const std::uint8_t> payload, FrameFormat format,
                                   const std::string& context);
// Empty when `frame` is a valid step `index` of a sequence stored in `format`; otherwise
// the problem, for a message. Version 3 needs budget > 0 and every function on its grid;
// mode 4 (version 4 only) changes at least one function, by increasing index below its base.
std::string frame_problem(const Frame& frame, std::size_t index, FrameFormat format);
// Version 4's statistics. e_max_curr: the smallest float32 ≥ v. The others: bfloat16 (the upper
// half of a float32), the smallest ≥ v, and back; v ≥ 0 (values past the float32 range are
// stored as the largest finite bfloat16).
float float32_up(double v);
std::uint16_t bfloat16_up(double v);
double from_bfloat16(std::uint16_t h);

}  // namespace funcvol
