#include "funcvol/codec/frame_message.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>

#include "funcvol/codec/frame_bytes.h"
#include "funcvol/core/byte_buffer.h"
#include "funcvol/core/error.h"

namespace funcvol {

namespace {
constexpr std::uint32_t kMagic = 0x46564d32;  // "FVM2"
// The frame travels as a FRAM payload of format version 2, which keeps every rotation and every
// statistic as the encoder made it, after the frame's quantisation budget (a float32).
constexpr FrameFormat kFrameFormat{2, true};
}  // namespace

std::vector<std::uint8_t> encode_step_message(const Frame& frame, const StepReport& report) {
  ByteWriter w;
  w.reserve(100 + kFrameFixedBytes + function_bytes(kFrameFormat.version) * frame.functions.size());
  w.u32(kMagic);
  w.u64(report.step);
  const FitReport& f = report.fit;
  w.u8(std::uint8_t(f.status));
  w.u32(f.functions);
  w.u32(f.spikes);
  w.u32(f.joint_fits);
  w.u64(f.joint_points);
  w.u32(f.pruned);
  w.f64(f.residual_max);
  w.f64(f.seconds);
  w.f64(report.sum_sq_data);
  w.f64(report.value_min);
  w.f64(report.value_max);
  if (report.step > std::numeric_limits<std::uint32_t>::max())
    throw Error(fmt::format("step {} does not fit a frame's u32 step index", report.step));
  w.f32(frame.budget);
  encode_frame(w, frame, static_cast<std::uint32_t>(report.step), kFrameFormat);
  return w.take();
}

StepMessage decode_step_message(std::span<const std::uint8_t> bytes, const std::string& context) {
  ByteReader r(bytes, context);
  if (r.u32() != kMagic) throw Error(context + ": not a frame message");
  StepMessage m;
  m.report.step = r.u64();
  FitReport& f = m.report.fit;
  const std::uint8_t status = r.u8();
  if (status > 1) throw Error(context + ": bad fit status");
  f.status = FitStatus(status);
  f.functions = r.u32();
  f.spikes = r.u32();
  f.joint_fits = r.u32();
  f.joint_points = r.u64();
  f.pruned = r.u32();
  f.residual_max = r.f64();
  f.seconds = r.f64();
  m.report.sum_sq_data = r.f64();
  m.report.value_min = r.f64();
  m.report.value_max = r.f64();
  const float budget = r.f32();
  if (!(std::isfinite(budget) && budget >= 0)) throw Error(context + ": bad quantisation budget");
  m.frame = decode_frame(r.rest(), m.report.step, kFrameFormat, context);
  m.frame.budget = budget;
  return m;
}

}  // namespace funcvol
