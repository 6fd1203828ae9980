#include "funcvol/codec/frame_bytes.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "funcvol/core/error.h"

namespace funcvol {

void encode_frame(ByteWriter& w, const Frame& frame, std::uint32_t index, std::uint32_t version) {
  w.reserve(w.bytes().size() + kFrameFixedBytes + function_bytes(version) * frame.functions.size());
  w.u8(static_cast<std::uint8_t>(frame.type));
  w.u8(static_cast<std::uint8_t>(frame.mode));
  w.u8(frame.stats.met_threshold ? 1 : 0);
  w.u8(0);  // reserved: keeps the u32 that follows 4-byte aligned
  w.u32(index);
  w.f64(frame.time);
  w.f64(frame.offset);
  w.f64(frame.scale);
  w.f64(frame.stats.e_max_prev);
  w.f64(frame.stats.e_rms_prev);
  w.f64(frame.stats.e_max_curr);
  w.f64(frame.stats.e_rms_curr);
  w.f64(frame.stats.seconds);
  w.u64(frame.stats.points);
  w.u32(frame.stats.evaluated);
  w.u32(static_cast<std::uint32_t>(frame.functions.size()));
  for (const Gaussian& g : frame.functions) {
    w.f32(g.weight);
    for (int a = 0; a < 3; ++a) w.f32(g.center[a]);
    for (int a = 0; a < 3; ++a) w.f32(g.sigma[a]);
    if (version >= 2)
      for (float q : {g.rotation.w, g.rotation.x, g.rotation.y, g.rotation.z}) w.f32(q);
  }
}

std::vector<std::uint8_t> encode_frame(const Frame& frame, std::uint32_t index,
                                       std::uint32_t version) {
  ByteWriter w;
  encode_frame(w, frame, index, version);
  return w.take();
}

Frame decode_frame(std::span<const std::uint8_t> payload, std::size_t index, std::uint32_t version,
                   const std::string& context) {
  auto fail = [&](const std::string& problem) { throw Error(context + ": " + problem); };
  ByteReader r(payload, context);
  Frame f;
  // Casting an out-of-range byte to these enums is well defined (fixed underlying type);
  // frame_problem below rejects it.
  f.type = static_cast<FrameType>(r.u8());
  f.mode = static_cast<Mode>(r.u8());
  std::uint8_t met = r.u8();
  if (met > 1) fail(fmt::format("met_threshold is {}, not 0 or 1", met));
  f.stats.met_threshold = met == 1;
  if (std::uint8_t reserved = r.u8(); reserved != 0)
    fail(fmt::format("reserved byte is {}, not 0", reserved));
  if (std::uint32_t step = r.u32(); step != index)
    fail(fmt::format("says it is step {}, but it is frame {} of the file", step, index));
  f.time = r.f64();
  f.offset = r.f64();
  f.scale = r.f64();
  f.stats.e_max_prev = r.f64();
  f.stats.e_rms_prev = r.f64();
  f.stats.e_max_curr = r.f64();
  f.stats.e_rms_curr = r.f64();
  f.stats.seconds = r.f64();
  f.stats.points = r.u64();
  f.stats.evaluated = r.u32();
  const std::uint32_t count = r.u32();
  // The count is checked against the bytes present before anything is sized by it: a flipped
  // count must never turn into a multi-gigabyte allocation.
  const std::uint64_t needed = std::uint64_t(count) * function_bytes(version);
  if (needed != r.remaining())
    fail(fmt::format("function count {} needs {} bytes of functions, the section holds {}", count,
                     needed, r.remaining()));
  f.functions.resize(count);
  for (Gaussian& g : f.functions) {
    g.weight = r.f32();
    for (int a = 0; a < 3; ++a) g.center[a] = r.f32();
    for (int a = 0; a < 3; ++a) g.sigma[a] = r.f32();
    if (version >= 2)
      for (float* q : {&g.rotation.w, &g.rotation.x, &g.rotation.y, &g.rotation.z}) *q = r.f32();
  }
  if (std::string problem = frame_problem(f, index, version); !problem.empty()) fail(problem);
  return f;
}

std::string frame_problem(const Frame& f, std::size_t index, std::uint32_t version) {
  const auto type = static_cast<unsigned>(f.type);
  const auto mode = static_cast<unsigned>(f.mode);
  if (type > 1) return fmt::format("frame type {} is neither I (0) nor P (1)", type);
  if (mode < 1 || mode > 3) return fmt::format("mode {} is not 1, 2 or 3", mode);
  // frame.h: mode 1 is the residual P-frame, modes 2 and 3 make I-frames.
  if ((f.type == FrameType::P) != (f.mode == Mode::Residual))
    return fmt::format("a{}-frame cannot have mode {} (P-frames are mode 1, I-frames 2 or 3)",
                       f.type == FrameType::P ? " P" : "n I", mode);
  // Eq. 2 sums from the I-frame T_I(t); a leading P-frame has none.
  if (index == 0 && f.type == FrameType::P) return "the first frame is a P-frame";
  if (index > std::numeric_limits<std::uint32_t>::max())
    return fmt::format("frame index {} does not fit the format's u32 step index", index);
  if (f.functions.size() > std::numeric_limits<std::uint32_t>::max())
    return fmt::format("{} functions do not fit the format's u32 count", f.functions.size());

  const std::pair<const char*, double> values[] = {
      {"time", f.time},
      {"offset", f.offset},
      {"scale", f.scale},
      {"e_max_prev", f.stats.e_max_prev},
      {"e_rms_prev", f.stats.e_rms_prev},
      {"e_max_curr", f.stats.e_max_curr},
      {"e_rms_curr", f.stats.e_rms_curr},
      {"seconds", f.stats.seconds},
  };
  for (const auto& [name, v] : values)
    if (!std::isfinite(v)) return fmt::format("{} is {}, not a finite number", name, v);

  for (std::size_t j = 0; j < f.functions.size(); ++j) {
    const Gaussian& g = f.functions[j];
    bool finite = std::isfinite(g.weight);
    for (int a = 0; a < 3; ++a) finite = finite && std::isfinite(g.center[a]);
    if (!finite)
      return fmt::format("function {}: λ = {}, μ = ({}, {}, {}) must be finite", j, g.weight,
                         g.center.x, g.center.y, g.center.z);
    // σ > 0 also rejects NaN (every comparison with NaN is false).
    bool positive = true;
    for (int a = 0; a < 3; ++a) positive = positive && g.sigma[a] > 0 && std::isfinite(g.sigma[a]);
    if (!positive)
      return fmt::format("function {}: σ = ({}, {}, {}) must be finite and > 0", j, g.sigma.x,
                         g.sigma.y, g.sigma.z);
    if (g.axis_aligned()) continue;
    if (version < 2)
      return fmt::format(
          "function {} is rotated, but format version {} holds axis-aligned "
          "functions only (settings.basis must be oriented)",
          j, version);
    // A unit quaternion, to float rounding (1e-4 covers any float rounding of a unit one).
    const Quatf& q = g.rotation;
    const double n2 = double(q.w) * q.w + double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z;
    if (!(std::abs(n2 - 1) < 1e-4))
      return fmt::format("function {}: orientation ({}, {}, {}, {}) is not a unit quaternion", j,
                         q.w, q.x, q.y, q.z);
  }
  return {};
}

}  // namespace funcvol
