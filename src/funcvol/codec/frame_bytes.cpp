#include "funcvol/codec/frame_bytes.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "funcvol/codec/function_coding.h"
#include "funcvol/core/error.h"
#include "funcvol/core/quantiser.h"

namespace funcvol {

namespace {

// Version 3 flags (docs/FORMAT.md): bit 0 P-frame, bits 1–2 mode, bit 3 met_threshold, bit 4 time
// stored (else time = step index), bit 5 e^prev stored (else there was no previous step).
constexpr std::uint8_t kFlagP = 1, kFlagMet = 8, kFlagTime = 16, kFlagPrev = 32;

bool time_is_index(double time, std::uint32_t index) {
  return time == double(index) && !std::signbit(time);
}

void encode_frame_v3(ByteWriter& w, const Frame& frame, std::uint32_t index, bool rotated) {
  const bool has_prev = frame.stats.e_max_prev >= 0;
  const bool has_time = !time_is_index(frame.time, index);
  std::uint8_t flags = std::uint8_t(static_cast<std::uint8_t>(frame.mode) << 1);
  if (frame.type == FrameType::P) flags |= kFlagP;
  if (frame.stats.met_threshold) flags |= kFlagMet;
  if (has_time) flags |= kFlagTime;
  if (has_prev) flags |= kFlagPrev;
  w.u8(flags);
  w.varint(index);
  if (has_time) w.f64(frame.time);
  w.f32(float(frame.offset));
  w.f32(float(frame.scale));
  w.f32(float(frame.stats.e_max_curr));
  w.f32(float(frame.stats.e_rms_curr));
  if (has_prev) {
    w.f32(float(frame.stats.e_max_prev));
    w.f32(float(frame.stats.e_rms_prev));
  }
  w.f32(float(frame.stats.seconds));
  w.varint(frame.stats.points);
  w.varint(frame.stats.evaluated);
  w.varint(frame.functions.size());
  if (frame.functions.empty()) return;
  w.f32(frame.budget);
  w.raw(
      encode_functions(frame.functions, Quantiser(frame.budget, {rotated, RotatedSteps::Legacy})));
}

Frame decode_frame_v3(std::span<const std::uint8_t> payload, std::size_t index, bool rotated,
                      const std::string& context) {
  auto fail = [&](const std::string& problem) { throw Error(context + ": " + problem); };
  ByteReader r(payload, context);
  Frame f;
  const std::uint8_t flags = r.u8();
  if (flags & 0xC0) fail(fmt::format("flags 0x{:02x} set reserved bits", flags));
  f.type = (flags & kFlagP) ? FrameType::P : FrameType::I;
  f.mode = static_cast<Mode>((flags >> 1) & 3);
  f.stats.met_threshold = (flags & kFlagMet) != 0;
  if (std::uint64_t step = r.varint(); step != index)
    fail(fmt::format("says it is step {}, but it is frame {} of the file", step, index));
  f.time = (flags & kFlagTime) ? r.f64() : double(index);
  if ((flags & kFlagTime) && time_is_index(f.time, std::uint32_t(index)))
    fail("stores a time equal to its step index (which the layout leaves out)");
  f.offset = r.f32();
  f.scale = r.f32();
  f.stats.e_max_curr = r.f32();
  f.stats.e_rms_curr = r.f32();
  if (flags & kFlagPrev) {
    f.stats.e_max_prev = r.f32();
    f.stats.e_rms_prev = r.f32();
    if (!(f.stats.e_max_prev >= 0 && f.stats.e_rms_prev >= 0))
      fail(fmt::format("e_max_prev {} and e_rms_prev {} must be ≥ 0", f.stats.e_max_prev,
                       f.stats.e_rms_prev));
  }
  f.stats.seconds = r.f32();
  f.stats.points = r.varint();
  const std::uint64_t evaluated = r.varint();
  if (evaluated > std::numeric_limits<std::uint32_t>::max())
    fail(fmt::format("evaluated count {} does not fit 32 bits", evaluated));
  f.stats.evaluated = std::uint32_t(evaluated);
  const std::uint64_t count = r.varint();
  if (count > 0) {
    f.budget = r.f32();
    if (!(std::isfinite(f.budget) && f.budget > 0))
      fail(fmt::format("quantisation budget {} must be finite and > 0", f.budget));
    // decode_functions bounds the count by the stream's length before allocating.
    f.functions = decode_functions(r.rest(), count,
                                   Quantiser(f.budget, {rotated, RotatedSteps::Legacy}), context);
  } else if (r.remaining() != 0) {
    fail(fmt::format("{} bytes follow a frame of no functions", r.remaining()));
  }
  if (std::string problem = frame_problem(f, index, {3, rotated}); !problem.empty()) fail(problem);
  return f;
}

// Version 4 flags: bit 0 P-frame, bits 1–3 mode, bit 4 met_threshold, bit 5 time stored, bit 6
// e^prev stored, bit 7 points stored (else META's points_per_step).
constexpr std::uint8_t kV4Met = 16, kV4Time = 32, kV4Prev = 64, kV4Points = 128;

std::uint64_t milliseconds(double seconds) { return std::uint64_t(std::llround(seconds * 1000)); }

// Versions 4 and 6: e_max_curr (float32) and e_rms_curr, e^prev where stored (bfloat16, all
// rounded up), the encode time in milliseconds and the point count where it is not META's.
void write_compact_stats(ByteWriter& w, const FrameStats& s, bool has_prev, bool has_points) {
  w.f32(float32_up(s.e_max_curr));
  w.u16(bfloat16_up(s.e_rms_curr));
  if (has_prev) {
    w.u16(bfloat16_up(s.e_max_prev));
    w.u16(bfloat16_up(s.e_rms_prev));
  }
  w.varint(milliseconds(s.seconds));
  if (has_points) w.varint(s.points);
}

// The encode time in milliseconds, and the point count where it is not META's.
template <class Fail>
void read_time_and_points(ByteReader& r, FrameStats& s, bool has_points,
                          std::uint64_t points_per_step, const Fail& fail) {
  const std::uint64_t ms = r.varint();
  if (ms > (std::uint64_t(1) << 53)) fail(fmt::format("encode time {} ms is absurd", ms));
  s.seconds = double(ms) / 1000;
  s.points = has_points ? r.varint() : points_per_step;
  if (has_points && s.points == points_per_step)
    fail("stores a point count equal to META's points_per_step (which the layout leaves out)");
}

using ReportBits = FrameContext::ReportBits;

// The statistics from their stored bit patterns (versions 4 and later), checked: e_max_curr
// finite and ≥ 0, every bfloat16 finite and ≥ 0.
template <class Fail>
void stats_from_bits(const ReportBits& b, bool has_prev, FrameStats& s, const Fail& fail) {
  auto bf16 = [&](std::uint16_t h, const char* name) {
    if (h >= 0x7F80)
      fail(fmt::format("{} is stored as bfloat16 0x{:04x}, not finite and ≥ 0", name, h));
    return from_bfloat16(h);
  };
  s.e_max_curr = std::bit_cast<float>(b.e_max_curr);
  if (!(std::isfinite(s.e_max_curr) && s.e_max_curr >= 0))
    fail(fmt::format("e_max_curr {} must be finite and ≥ 0", s.e_max_curr));
  s.e_rms_curr = bf16(b.e_rms_curr, "e_rms_curr");
  if (has_prev) {
    s.e_max_prev = bf16(b.e_max_prev, "e_max_prev");
    s.e_rms_prev = bf16(b.e_rms_prev, "e_rms_prev");
  }
}

template <class Fail>
void read_compact_stats(ByteReader& r, FrameStats& s, bool has_prev, bool has_points,
                        std::uint64_t points_per_step, const Fail& fail) {
  ReportBits b;
  b.e_max_curr = r.u32();
  b.e_rms_curr = r.u16();
  if (has_prev) b.e_max_prev = r.u16(), b.e_rms_prev = r.u16();
  stats_from_bits(b, has_prev, s, fail);
  read_time_and_points(r, s, has_points, points_per_step, fail);
}

// Version 9: a P-frame's scale and statistics as zigzag varints of their bit patterns'
// differences from the frame before's (docs/FORMAT.md "Version 9").

ReportBits report_bits(const Frame& f, bool has_prev) {
  ReportBits b;
  b.scale = std::bit_cast<std::uint32_t>(float(f.scale));
  b.e_max_curr = std::bit_cast<std::uint32_t>(float32_up(f.stats.e_max_curr));
  b.e_rms_curr = bfloat16_up(f.stats.e_rms_curr);
  if (has_prev) {
    b.e_max_prev = bfloat16_up(f.stats.e_max_prev);
    b.e_rms_prev = bfloat16_up(f.stats.e_rms_prev);
  }
  return b;
}

void write_difference(ByteWriter& w, std::uint32_t now, std::uint32_t before) {
  const std::int64_t d = std::int64_t(now) - std::int64_t(before);
  w.varint(d >= 0 ? std::uint64_t(d) << 1 : (std::uint64_t(-d) << 1) - 1);
}

void write_report_differences(ByteWriter& w, const Frame& frame, const ReportBits& now,
                              const ReportBits& before, bool has_prev, bool has_points) {
  write_difference(w, now.scale, before.scale);
  write_difference(w, now.e_max_curr, before.e_max_curr);
  write_difference(w, now.e_rms_curr, before.e_rms_curr);
  if (has_prev) {
    write_difference(w, now.e_max_prev, before.e_max_prev);
    write_difference(w, now.e_rms_prev, before.e_rms_prev);
  }
  w.varint(milliseconds(frame.stats.seconds));
  if (has_points) w.varint(frame.stats.points);
}

// A bit pattern of `bits` bits from its difference to `before`; fails outside [0, 2^bits).
template <class Fail>
std::uint32_t read_difference(ByteReader& r, std::uint32_t before, int bits, const char* name,
                              const Fail& fail) {
  const std::uint64_t z = r.varint();
  if (z >> (bits + 1))
    fail(
        fmt::format("{}'s difference from the frame before's, zigzag {}, is "
                    "wider than its {}-bit pattern",
                    name, z, bits));
  const std::int64_t d = (z & 1) ? -std::int64_t((z + 1) >> 1) : std::int64_t(z >> 1);
  const std::int64_t v = std::int64_t(before) + d;
  if (v < 0 || v >= (std::int64_t(1) << bits))
    fail(fmt::format("{}'s difference {} from the frame before's ({}) leaves its {}-bit pattern",
                     name, d, before, bits));
  return std::uint32_t(v);
}

template <class Fail>
ReportBits read_report_differences(ByteReader& r, Frame& f, const ReportBits& before, bool has_prev,
                                   bool has_points, std::uint64_t points_per_step,
                                   const Fail& fail) {
  auto bf16 = [&](std::uint16_t reference, const char* name) {
    return std::uint16_t(read_difference(r, reference, 16, name, fail));
  };
  ReportBits b;
  b.scale = read_difference(r, before.scale, 32, "scale", fail);
  f.scale = std::bit_cast<float>(b.scale);
  b.e_max_curr = read_difference(r, before.e_max_curr, 32, "e_max_curr", fail);
  b.e_rms_curr = bf16(before.e_rms_curr, "e_rms_curr");
  if (has_prev) {
    b.e_max_prev = bf16(before.e_max_prev, "e_max_prev");
    b.e_rms_prev = bf16(before.e_rms_prev, "e_rms_prev");
  }
  stats_from_bits(b, has_prev, f.stats, fail);
  read_time_and_points(r, f.stats, has_points, points_per_step, fail);
  return b;
}

// How a frame's budget is given: stored where something is quantised (versions 4, 6, and 7's
// I-frames), or as a version-7 P-frame's flag bit 7 says: stored, or the group's carried one.
enum class BudgetIs { StoredIfQuantised, Stored, Carried };

// Versions 4, 6 and 7 after the header: the budget (when something is quantised: read, or in
// version 7 the group's `carried` one when not stored), the change stream (mode 4, to f.base
// functions) and the function stream of `count`, which ends the payload.
template <class Fail>
void read_streams(ByteReader& r, Frame& f, std::uint64_t count, FrameFormat format,
                  const std::string& where, StreamModels* models, const Fail& fail,
                  BudgetIs budget = BudgetIs::StoredIfQuantised, float carried = 0) {
  const bool update = f.mode == Mode::Update;
  if (count > 0 || update) {
    if (budget == BudgetIs::Carried && !(carried > 0))
      fail("leaves out its quantisation budget, but no frame of its group before it stored one");
    f.budget = budget == BudgetIs::Carried ? carried : r.f32();
    if (!(std::isfinite(f.budget) && f.budget > 0))
      fail(fmt::format("quantisation budget {} must be finite and > 0", f.budget));
  } else if (budget == BudgetIs::Stored) {
    fail("stores a quantisation budget, but nothing of it is quantised");
  }
  if (update) {
    const std::uint64_t length = r.varint();
    if (length > r.remaining())
      fail(fmt::format("change stream of {} bytes, but {} remain", length, r.remaining()));
    f.changes = decode_changes(r.bytes(std::size_t(length)), f.base, format.rotated, where, models);
  }
  if (count > 0) {
    f.functions = decode_functions(r.rest(), count, Quantiser(f.budget, quant_rules_for(format)),
                                   where, models);
  } else if (r.remaining() != 0) {
    fail(fmt::format("{} bytes follow a frame of no new functions", r.remaining()));
  }
}

void encode_frame_v4(ByteWriter& w, const Frame& frame, std::uint32_t index, FrameFormat format) {
  const bool has_prev = frame.stats.e_max_prev >= 0;
  const bool has_time = !time_is_index(frame.time, index);
  const bool has_points = frame.stats.points != format.points_per_step;
  const bool update = frame.mode == Mode::Update;
  std::uint8_t flags = std::uint8_t(static_cast<std::uint8_t>(frame.mode) << 1);
  if (frame.type == FrameType::P) flags |= kFlagP;
  if (frame.stats.met_threshold) flags |= kV4Met;
  if (has_time) flags |= kV4Time;
  if (has_prev) flags |= kV4Prev;
  if (has_points) flags |= kV4Points;
  w.u8(flags);
  w.varint(index);
  if (has_time) w.f64(frame.time);
  w.f32(float(frame.offset));
  w.f32(float(frame.scale));
  write_compact_stats(w, frame.stats, has_prev, has_points);
  w.varint(frame.stats.evaluated);
  w.varint(frame.functions.size());
  if (update) w.varint(frame.base);
  if (frame.functions.empty() && !update) return;
  w.f32(frame.budget);
  if (update) {
    const std::vector<std::uint8_t> changes =
        encode_changes(frame.changes, frame.base, format.rotated);
    w.varint(changes.size());
    w.raw(changes);
  }
  if (!frame.functions.empty())
    w.raw(encode_functions(frame.functions, Quantiser(frame.budget, quant_rules_for(format))));
}

Frame decode_frame_v4(std::span<const std::uint8_t> payload, std::size_t index, FrameFormat format,
                      const std::string& context) {
  auto fail = [&](const std::string& problem) { throw Error(context + ": " + problem); };
  ByteReader r(payload, context);
  Frame f;
  const std::uint8_t flags = r.u8();
  f.type = (flags & kFlagP) ? FrameType::P : FrameType::I;
  f.mode = static_cast<Mode>((flags >> 1) & 7);  // frame_problem checks the range
  f.stats.met_threshold = (flags & kV4Met) != 0;
  if (std::uint64_t step = r.varint(); step != index)
    fail(fmt::format("says it is step {}, but it is frame {} of the file", step, index));
  f.time = (flags & kV4Time) ? r.f64() : double(index);
  if ((flags & kV4Time) && time_is_index(f.time, std::uint32_t(index)))
    fail("stores a time equal to its step index (which the layout leaves out)");
  f.offset = r.f32();
  f.scale = r.f32();
  read_compact_stats(r, f.stats, (flags & kV4Prev) != 0, (flags & kV4Points) != 0,
                     format.points_per_step, fail);
  const std::uint64_t evaluated = r.varint();
  if (evaluated > std::numeric_limits<std::uint32_t>::max())
    fail(fmt::format("evaluated count {} does not fit 32 bits", evaluated));
  f.stats.evaluated = std::uint32_t(evaluated);
  const std::uint64_t count = r.varint();
  const bool update = f.mode == Mode::Update;
  if (update) {
    const std::uint64_t base = r.varint();
    if (base > std::numeric_limits<std::uint32_t>::max())
      fail(fmt::format("base {} does not fit 32 bits", base));
    f.base = std::uint32_t(base);
  }
  read_streams(r, f, count, format, context, nullptr, fail);
  if (std::string problem = frame_problem(f, index, format); !problem.empty()) fail(problem);
  return f;
}

// Version 6 flags: bit 0 P-frame, bit 1 the other mode of the type (P: update; I: independent),
// bit 2 met_threshold, bit 3 time stored, bit 4 e^prev stored, bit 5 points stored, bit 6 offset
// stored; bit 7 reserved (version 7: a P-frame's budget stored).
constexpr std::uint8_t kV6Other = 2, kV6Met = 4, kV6Time = 8, kV6Prev = 16, kV6Points = 32,
                       kV6Offset = 64, kV6Reserved = 128, kV7Budget = 128;

// Equal as stored: the same float32 bit pattern (so −0 is not 0).
bool same_float32(double a, double b) {
  return std::bit_cast<std::uint32_t>(float(a)) == std::bit_cast<std::uint32_t>(float(b));
}

// |L(t)| after `frame` is applied to a list of `before` functions.
std::uint64_t list_size_after(const Frame& frame, std::uint64_t before) {
  if (frame.type == FrameType::I) return frame.functions.size();
  std::uint64_t removed = 0;
  for (const FunctionChange& c : frame.changes) removed += c.removed ? 1 : 0;
  return before - std::min(before, removed) + frame.functions.size();
}

// The context a frame starts from: a fresh one for an I-frame, else the one given.
FrameContext start_of(const Frame& frame, const FrameContext& before) {
  return frame.type == FrameType::I ? FrameContext{} : before;
}

void encode_frame_v6(ByteWriter& w, const Frame& frame, std::uint32_t index, FrameFormat format,
                     FrameContext& context) {
  const bool p = frame.type == FrameType::P;
  if (p && !context.started) throw Error("a P-frame with no frame of its group before it");
  FrameContext next = start_of(frame, context);
  const bool update = frame.mode == Mode::Update;
  if (update && frame.base != context.list_size)
    throw Error(fmt::format("it updates a list of {} functions, but L(t−1) holds {}", frame.base,
                            context.list_size));
  next.list_size = list_size_after(frame, context.list_size);
  if (frame.stats.evaluated != next.list_size)
    throw Error(fmt::format("it says {} functions are evaluated, but L(t) holds {}",
                            frame.stats.evaluated, next.list_size));
  next.offset = double(float(frame.offset));
  next.started = true;
  const bool has_prev = frame.stats.e_max_prev >= 0;
  const bool has_time = !time_is_index(frame.time, index);
  const bool has_points = frame.stats.points != format.points_per_step;
  const bool has_offset = !p || !same_float32(frame.offset, context.offset);
  // Version 7: a P-frame stores its budget only where it is not the group's last.
  const bool quantised = !frame.functions.empty() || update;
  const bool v7 = format.version >= 7;
  const bool has_budget = quantised && !(v7 && p && same_float32(frame.budget, context.budget));
  if (quantised) next.budget = float(frame.budget);
  std::uint8_t flags = 0;
  if (p) flags |= kFlagP;
  if (frame.mode == Mode::Update || frame.mode == Mode::Independent) flags |= kV6Other;
  if (frame.stats.met_threshold) flags |= kV6Met;
  if (has_time) flags |= kV6Time;
  if (has_prev) flags |= kV6Prev;
  if (has_points) flags |= kV6Points;
  if (has_offset) flags |= kV6Offset;
  if (v7 && p && has_budget) flags |= kV7Budget;
  w.u8(flags);
  if (has_time) w.f64(frame.time);
  if (has_offset) w.f32(float(frame.offset));
  // Version 9: a P-frame's report fields as differences from the frame before's.
  next.report = report_bits(frame, has_prev);
  if (format.version >= 9 && p) {
    write_report_differences(w, frame, next.report, context.report, has_prev, has_points);
  } else {
    w.f32(float(frame.scale));
    write_compact_stats(w, frame.stats, has_prev, has_points);
  }
  w.varint(frame.functions.size());
  if (has_budget) w.f32(frame.budget);
  if (update) {
    const std::vector<std::uint8_t> changes =
        encode_changes(frame.changes, frame.base, format.rotated, &next.models);
    w.varint(changes.size());
    w.raw(changes);
  }
  if (!frame.functions.empty())
    w.raw(encode_functions(frame.functions, Quantiser(frame.budget, quant_rules_for(format)),
                           &next.models));
  context = std::move(next);
}

Frame decode_frame_v6(std::span<const std::uint8_t> payload, std::size_t index, FrameFormat format,
                      const std::string& where, FrameContext& context) {
  auto fail = [&](const std::string& problem) { throw Error(where + ": " + problem); };
  ByteReader r(payload, where);
  Frame f;
  const std::uint8_t flags = r.u8();
  const bool p = (flags & kFlagP) != 0;
  const bool v7 = format.version >= 7;
  if ((flags & kV6Reserved) && !(v7 && p))
    fail(fmt::format("flags 0x{:02x} set the reserved bit 7", flags));
  const bool other = (flags & kV6Other) != 0;
  f.type = p ? FrameType::P : FrameType::I;
  f.mode =
      p ? (other ? Mode::Update : Mode::Residual) : (other ? Mode::Independent : Mode::Reoptimise);
  if (p && !context.started) fail("is a P-frame, but no frame of its group was decoded before it");
  FrameContext next = start_of(f, context);
  f.stats.met_threshold = (flags & kV6Met) != 0;
  f.time = (flags & kV6Time) ? r.f64() : double(index);
  if ((flags & kV6Time) && time_is_index(f.time, std::uint32_t(index)))
    fail("stores a time equal to its step index (which the layout leaves out)");
  if (!p && !(flags & kV6Offset)) fail("is an I-frame without its offset");
  f.offset = (flags & kV6Offset) ? double(r.f32()) : context.offset;
  if (p && (flags & kV6Offset) && same_float32(f.offset, context.offset))
    fail("stores an offset equal to the previous frame's (which the layout leaves out)");
  const bool has_prev = (flags & kV6Prev) != 0, has_points = (flags & kV6Points) != 0;
  if (format.version >= 9 && p) {
    next.report = read_report_differences(r, f, context.report, has_prev, has_points,
                                          format.points_per_step, fail);
  } else {
    f.scale = r.f32();
    read_compact_stats(r, f.stats, has_prev, has_points, format.points_per_step, fail);
    next.report = report_bits(f, has_prev);
  }
  const std::uint64_t count = r.varint();
  const bool update = f.mode == Mode::Update;
  if (update) {
    if (context.list_size > std::numeric_limits<std::uint32_t>::max())
      fail(fmt::format("updates a list of {} functions (more than 32 bits count)",
                       context.list_size));
    f.base = std::uint32_t(context.list_size);
  }
  // Version 7: a P-frame's budget is stored exactly when bit 7 says so, else the group's last.
  const BudgetIs budget = !(v7 && p)                 ? BudgetIs::StoredIfQuantised
                          : (flags & kV7Budget) != 0 ? BudgetIs::Stored
                                                     : BudgetIs::Carried;
  read_streams(r, f, count, format, where, &next.models, fail, budget, context.budget);
  if (v7 && p && (flags & kV7Budget) && same_float32(f.budget, context.budget))
    fail("stores a quantisation budget equal to its group's last (which the layout leaves out)");
  if (count > 0 || update) next.budget = float(f.budget);
  next.list_size = list_size_after(f, context.list_size);
  if (next.list_size > std::numeric_limits<std::uint32_t>::max())
    fail(fmt::format("L(t) holds {} functions (more than 32 bits count)", next.list_size));
  f.stats.evaluated = std::uint32_t(next.list_size);
  if (std::string problem = frame_problem(f, index, format); !problem.empty()) fail(problem);
  next.offset = f.offset;
  next.started = true;
  context = std::move(next);
  return f;
}

}  // namespace

bool frame_is_intra(std::span<const std::uint8_t> payload) {
  return payload.empty() || (payload[0] & kFlagP) == 0;
}

void encode_frame(ByteWriter& w, const Frame& frame, std::uint32_t index, FrameFormat format,
                  FrameContext* context) {
  if (format.version >= 6) {
    if (!context)
      throw std::logic_error("encode_frame: format versions 6 and 7 need a FrameContext");
    return encode_frame_v6(w, frame, index, format, *context);
  }
  if (format.version >= 4) return encode_frame_v4(w, frame, index, format);
  if (format.version == 3) return encode_frame_v3(w, frame, index, format.rotated);
  const std::uint32_t version = format.version;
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

std::vector<std::uint8_t> encode_frame(const Frame& frame, std::uint32_t index, FrameFormat format,
                                       FrameContext* context) {
  ByteWriter w;
  encode_frame(w, frame, index, format, context);
  return w.take();
}

Frame decode_frame(std::span<const std::uint8_t> payload, std::size_t index, FrameFormat format,
                   const std::string& context, FrameContext* group) {
  if (format.version >= 6) {
    if (!group) throw std::logic_error("decode_frame: format versions 6 and 7 need a FrameContext");
    return decode_frame_v6(payload, index, format, context, *group);
  }
  if (format.version >= 4) return decode_frame_v4(payload, index, format, context);
  if (format.version == 3) return decode_frame_v3(payload, index, format.rotated, context);
  const std::uint32_t version = format.version;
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
  if (std::string problem = frame_problem(f, index, format); !problem.empty()) fail(problem);
  return f;
}

std::uint64_t frame_function_count(std::span<const std::uint8_t> payload, FrameFormat format,
                                   const std::string& context) {
  if (format.version < 3)
    return (payload.size() - kFrameFixedBytes) / function_bytes(format.version);
  ByteReader r(payload, context);
  const std::uint8_t flags = r.u8();
  if (format.version >= 6) {
    if (flags & kV6Time) r.f64();
    if (flags & kV6Offset) r.f32();
    if (format.version >= 9 && (flags & kFlagP)) {  // scale and statistics as differences
      r.varint(), r.varint(), r.varint();
      if (flags & kV6Prev) r.varint(), r.varint();
    } else {
      r.f32(), r.f32(), r.u16();
      if (flags & kV6Prev) r.u16(), r.u16();
    }
    r.varint();
    if (flags & kV6Points) r.varint();
    return r.varint();
  }
  r.varint();
  if (format.version >= 4) {
    if (flags & kV4Time) r.f64();
    r.f32(), r.f32(), r.u16(), r.u16();
    if (flags & kV4Prev) r.u16(), r.u16();
    r.varint();
    if (flags & kV4Points) r.varint();
    r.varint();
    return r.varint();
  }
  if (flags & kFlagTime) r.f64();
  r.f32(), r.f32(), r.f32(), r.f32();
  if (flags & kFlagPrev) r.f32(), r.f32();
  r.f32();
  r.varint(), r.varint();
  return r.varint();
}

std::string frame_problem(const Frame& f, std::size_t index, FrameFormat format) {
  const std::uint32_t version = format.version;
  const auto type = static_cast<unsigned>(f.type);
  const auto mode = static_cast<unsigned>(f.mode);
  if (type > 1) return fmt::format("frame type {} is neither I (0) nor P (1)", type);
  const unsigned max_mode = version >= 4 ? 4 : 3;
  if (mode < 1 || mode > max_mode)
    return fmt::format("mode {} is not 1 to {} (format version {})", mode, max_mode, version);
  // frame.h: modes 1 and 4 make P-frames, modes 2 and 3 I-frames.
  const bool p_mode = f.mode == Mode::Residual || f.mode == Mode::Update;
  if ((f.type == FrameType::P) != p_mode)
    return fmt::format("a{}-frame cannot have mode {} (P-frames are mode 1 or 4, I-frames 2 or 3)",
                       f.type == FrameType::P ? " P" : "n I", mode);
  if (f.mode == Mode::Update) {
    if (f.changes.empty()) return "a mode-4 frame changes no function (it is a mode-1 frame)";
    for (std::size_t k = 0; k < f.changes.size(); ++k)
      if (f.changes[k].index >= f.base || (k > 0 && f.changes[k].index <= f.changes[k - 1].index))
        return fmt::format(
            "change {} names function {}: changes go by increasing index below "
            "the base {}",
            k, f.changes[k].index, f.base);
    if (!(std::isfinite(f.budget) && f.budget > 0))
      return fmt::format("quantisation budget {} of a mode-4 frame must be finite and > 0",
                         f.budget);
  } else if (!f.changes.empty() || f.base != 0) {
    return fmt::format("a mode-{} frame holds changes (only mode 4 does)", mode);
  }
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
  // Version 3 stores them as float32 (the time excepted).
  if (version >= 3)
    for (const auto& [name, v] : values)
      if (std::string_view(name) != "time" && !std::isfinite(float(v)))
        return fmt::format("{} is {}, beyond float32", name, v);

  // Version 4 stores the errors as binary16 and the time in milliseconds: ≥ 0.
  if (version >= 4)
    for (const auto& [name, v] : values)
      if (std::string_view(name).starts_with("e_") || std::string_view(name) == "seconds")
        if (!(v >= 0) && !(std::string_view(name).ends_with("prev") && v == -1))
          return fmt::format("{} is {}, not ≥ 0", name, v);
  if (version >= 3 && !f.functions.empty() && !(std::isfinite(f.budget) && f.budget > 0))
    return fmt::format("quantisation budget {} must be finite and > 0 in format version 3",
                       f.budget);
  // The budget was checked above; one quantiser for the frame's grid.
  std::optional<Quantiser> quantiser;
  if (version >= 3 && !f.functions.empty()) quantiser.emplace(f.budget, quant_rules_for(format));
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
    if (version >= 3) {
      if (g.weight == 0)
        return fmt::format("function {} has λ = 0 (format version 3 stores none)", j);
      if (!format.rotated && !g.axis_aligned())
        return fmt::format("function {} is rotated, but the file's basis is axis", j);
      const Gaussian on_grid = quantiser->snap(g);
      if (std::memcmp(&on_grid, &g, sizeof g) != 0)
        return fmt::format(
            "function {} is not on the quantisation grid of budget {} (format version 3 "
            "stores quantised functions only)",
            j, f.budget);
    }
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
  // Version 3 stores offset and scale as float32; the encoder evaluates with exactly those.
  if (version >= 3 &&
      (round_to_float32(f.offset) != f.offset || round_to_float32(f.scale) != f.scale))
    return fmt::format("offset {} and scale {} must be float32 values in format version 3",
                       f.offset, f.scale);
  return {};
}

float float32_up(double v) {
  float f = float(v);
  if (double(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

std::uint16_t bfloat16_up(double v) {
  constexpr std::uint16_t kLargest = 0x7F7F;  // the largest finite bfloat16
  if (!(v > 0)) return 0;
  const float f = float32_up(v);
  if (!std::isfinite(f)) return kLargest;
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  // Positive float32 values increase with their bit patterns: round the lower half up.
  std::uint32_t high = bits >> 16;
  if ((bits & 0xFFFF) != 0) ++high;
  return std::uint16_t(std::min<std::uint32_t>(high, kLargest));
}

double from_bfloat16(std::uint16_t h) {
  const std::uint32_t bits = std::uint32_t(h) << 16;
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

}  // namespace funcvol
