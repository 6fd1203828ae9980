#include "funcvol/codec/frame_message.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>

#include "funcvol/codec/frame.h"
#include "funcvol/codec/frame_bytes.h"
#include "funcvol/core/byte_buffer.h"
#include "funcvol/core/error.h"

namespace funcvol {

namespace {
constexpr std::uint32_t kMagic = 0x46564d32;  // "FVM2"
// The frame travels as a FRAM payload of format version 2, which keeps every rotation and every
// statistic as the encoder made it, after the frame's quantisation budget (a float32) and its
// mode-4 changes (base, count, then per change its index, removed flag and ten deltas); version 2
// has no mode 4, so an update frame travels as mode 1 and takes its mode back from its changes.
constexpr FrameFormat kFrameFormat{2, true};
constexpr std::size_t kChangeBytes = 4 + 1 + 8 * 10;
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
  w.f64(report.e_th);
  w.f64(report.e_max_abs);
  if (report.step > std::numeric_limits<std::uint32_t>::max())
    throw Error(fmt::format("step {} does not fit a frame's u32 step index", report.step));
  w.f32(frame.budget);
  w.u32(frame.base);
  w.u64(frame.changes.size());
  for (const FunctionChange& c : frame.changes) {
    w.u32(c.index);
    w.u8(c.removed ? 1 : 0);
    for (std::int64_t d : c.delta) w.u64(std::uint64_t(d));
  }
  Frame layout = frame;
  if (layout.mode == Mode::Update) layout.mode = Mode::Residual;
  layout.changes.clear();
  layout.base = 0;
  encode_frame(w, layout, static_cast<std::uint32_t>(report.step), kFrameFormat);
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
  m.report.e_th = r.f64();
  m.report.e_max_abs = r.f64();
  const float budget = r.f32();
  if (!(std::isfinite(budget) && budget >= 0)) throw Error(context + ": bad quantisation budget");
  const std::uint32_t base = r.u32();
  const std::uint64_t count = r.u64();
  if (count > r.remaining() / kChangeBytes)
    throw Error(fmt::format("{}: {} changes in {} bytes", context, count, r.remaining()));
  std::vector<FunctionChange> changes(count);
  for (FunctionChange& c : changes) {
    c.index = r.u32();
    const std::uint8_t removed = r.u8();
    if (removed > 1) throw Error(context + ": bad change flag");
    c.removed = removed == 1;
    for (std::int64_t& d : c.delta) d = std::int64_t(r.u64());
  }
  m.frame = decode_frame(r.rest(), m.report.step, kFrameFormat, context);
  m.frame.budget = budget;
  if (!changes.empty()) {
    if (m.frame.mode != Mode::Residual) throw Error(context + ": changes on a non-P-frame");
    m.frame.mode = Mode::Update;
    m.frame.base = base;
    m.frame.changes = std::move(changes);
    // The rest of frame_problem's mode-4 rules; the writer checks the grid in the file's format.
    for (std::size_t k = 0; k < m.frame.changes.size(); ++k)
      if (m.frame.changes[k].index >= base ||
          (k > 0 && m.frame.changes[k].index <= m.frame.changes[k - 1].index))
        throw Error(fmt::format("{}: change {} names function {} (base {})", context, k,
                                m.frame.changes[k].index, base));
  } else if (base != 0) {
    throw Error(context + ": a base without changes");
  }
  return m;
}

}  // namespace funcvol
