#include "funcvol/codec/frame_message.h"

#include <string>

#include "funcvol/core/error.h"
#include "funcvol/io/byte_buffer.h"

namespace funcvol {

namespace {
constexpr std::uint32_t kMagic = 0x46564d31;  // "FVM1"
}

std::vector<std::uint8_t> encode_step_message(const Frame& frame, const StepReport& report) {
  ByteWriter w;
  w.reserve(200 + 44 * frame.functions.size());
  w.u32(kMagic);
  w.u64(report.step);
  w.u8(std::uint8_t(frame.type));
  w.u8(std::uint8_t(frame.mode));
  w.f64(frame.time);
  w.f64(frame.offset);
  w.f64(frame.scale);
  const FrameStats& s = frame.stats;
  for (double v : {s.e_max_prev, s.e_rms_prev, s.e_max_curr, s.e_rms_curr, s.seconds}) w.f64(v);
  w.u64(s.points);
  w.u32(s.evaluated);
  w.u8(s.met_threshold ? 1 : 0);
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
  w.u64(frame.functions.size());
  for (const Gaussian& g : frame.functions)
    for (float v : {g.weight, g.center.x, g.center.y, g.center.z, g.sigma.x, g.sigma.y, g.sigma.z,
                    g.rotation.w, g.rotation.x, g.rotation.y, g.rotation.z})
      w.f32(v);
  return w.take();
}

StepMessage decode_step_message(std::span<const std::uint8_t> bytes, const std::string& context) {
  ByteReader r(bytes, context);
  if (r.u32() != kMagic) throw Error(context + ": not a frame message");
  StepMessage m;
  m.report.step = r.u64();
  const std::uint8_t type = r.u8(), mode = r.u8();
  if (type > 1 || mode < 1 || mode > 3) throw Error(context + ": bad frame type or mode");
  m.frame.type = FrameType(type);
  m.frame.mode = Mode(mode);
  m.frame.time = r.f64();
  m.frame.offset = r.f64();
  m.frame.scale = r.f64();
  FrameStats& s = m.frame.stats;
  for (double* v : {&s.e_max_prev, &s.e_rms_prev, &s.e_max_curr, &s.e_rms_curr, &s.seconds})
    *v = r.f64();
  s.points = r.u64();
  s.evaluated = r.u32();
  s.met_threshold = r.u8() != 0;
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
  const std::uint64_t count = r.u64();
  if (count != r.remaining() / 44 || r.remaining() % 44 != 0)
    throw Error(context + ": " + std::to_string(count) + " functions do not match the " +
                std::to_string(r.remaining()) + " bytes left");
  m.frame.functions.resize(count);
  for (Gaussian& g : m.frame.functions)
    for (float* v : {&g.weight, &g.center.x, &g.center.y, &g.center.z, &g.sigma.x, &g.sigma.y,
                     &g.sigma.z, &g.rotation.w, &g.rotation.x, &g.rotation.y, &g.rotation.z})
      *v = r.f32();
  return m;
}

}  // namespace funcvol
