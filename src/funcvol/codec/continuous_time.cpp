#include "funcvol/codec/continuous_time.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"

namespace funcvol {

TimeSpan locate_time(const Sequence& sequence, double time) {
  const std::vector<Frame>& f = sequence.frames;
  if (f.empty()) throw Error("the sequence has no steps");
  if (!std::isfinite(time)) throw Error(fmt::format("time {} is not a finite number", time));
  const double first = f.front().time, last = f.back().time;
  if (time < first || time > last)
    throw Error(fmt::format("time {} is outside the series' times [{}, {}]", time, first, last));
  for (std::size_t k = 0; k + 1 < f.size(); ++k)
    if (!(f[k + 1].time > f[k].time))
      throw Error(
          fmt::format("step {} has time {}, not after step {}'s {}: the times do not "
                      "increase, so no time between steps is defined",
                      k + 1, f[k + 1].time, k, f[k].time));
  // The last step whose time is ≤ `time` (times increase: bisect).
  std::size_t lo = 0, hi = f.size() - 1;
  while (lo < hi) {
    const std::size_t mid = (lo + hi + 1) / 2;
    if (f[mid].time <= time)
      lo = mid;
    else
      hi = mid - 1;
  }
  if (lo + 1 == f.size() || time == f[lo].time) return {lo, 0};
  return {lo, (time - f[lo].time) / (f[lo + 1].time - f[lo].time)};
}

Gaussian blend(const Gaussian& a, const Gaussian& b, double s) {
  auto lerp = [s](double x, double y) { return float(x + s * (y - x)); };
  Gaussian g;
  g.weight = lerp(a.weight, b.weight);
  for (int i = 0; i < 3; ++i) {
    g.center[i] = lerp(a.center[i], b.center[i]);
    g.sigma[i] = float(std::exp(std::log(double(a.sigma[i])) +
                                s * (std::log(double(b.sigma[i])) - std::log(double(a.sigma[i])))));
  }
  if (a.rotation == b.rotation) {
    g.rotation = a.rotation;
  } else {
    // q and −q are one rotation: blend along the shorter arc, then renormalise (nlerp).
    const Quatf p = a.rotation, q = b.rotation;
    const double dot =
        double(p.w) * q.w + double(p.x) * q.x + double(p.y) * q.y + double(p.z) * q.z;
    const double sign = dot < 0 ? -1 : 1;
    const double w = p.w + s * (sign * q.w - p.w), x = p.x + s * (sign * q.x - p.x),
                 y = p.y + s * (sign * q.y - p.y), z = p.z + s * (sign * q.z - p.z);
    const double n = std::sqrt(w * w + x * x + y * y + z * z);
    g.rotation = {float(w / n), float(x / n), float(y / n), float(z / n)};
  }
  return g;
}

bool moves_smoothly(const Gaussian& a, const Gaussian& b) {
  if ((a.weight < 0) != (b.weight < 0)) return false;
  if (!(a.rotation == b.rotation) && !(a.axis_aligned() && b.axis_aligned())) {
    // Rotated: the rotation between them must be small (under about 30°).
    const double dot =
        std::abs(double(a.rotation.w) * b.rotation.w + double(a.rotation.x) * b.rotation.x +
                 double(a.rotation.y) * b.rotation.y + double(a.rotation.z) * b.rotation.z);
    if (dot < 0.966) return false;
  }
  const double w = std::abs(double(b.weight) / double(a.weight));
  if (!(w >= 0.5 && w <= 2)) return false;
  const double reach =
      0.5 * std::min({a.sigma.x, a.sigma.y, a.sigma.z, b.sigma.x, b.sigma.y, b.sigma.z});
  for (int i = 0; i < 3; ++i) {
    const double r = double(b.sigma[i]) / double(a.sigma[i]);
    if (!(r >= 0.5 && r <= 2)) return false;
    if (std::abs(double(b.center[i]) - double(a.center[i])) > reach) return false;
  }
  return true;
}

std::vector<Gaussian> interpolated_list(const std::vector<Gaussian>& list, const Frame& next,
                                        double s, QuantRules rules, const std::string& context) {
  if (next.type != FrameType::P)
    throw std::logic_error("interpolated_list: step t + 1 is an I-frame (blend the steps)");
  std::vector<Gaussian> out = list;
  std::vector<Gaussian> faded_in;  // replacements that do not move smoothly (appended below)
  if (next.mode == Mode::Update) {
    for (const AppliedChange& c : applied_changes(list, next, rules, context)) {
      Gaussian& g = out[c.index];
      if (c.removed) {
        g.weight = float(double(g.weight) * (1 - s));
        continue;
      }
      if (moves_smoothly(g, c.now)) {
        g = blend(g, c.now, s);
      } else {
        // Not one feature moving: the old fades out where it is, the new fades in.
        g.weight = float(double(g.weight) * (1 - s));
        Gaussian in = c.now;
        in.weight = float(double(in.weight) * s);
        faded_in.push_back(in);
      }
    }
  }
  out.insert(out.end(), faded_in.begin(), faded_in.end());
  for (Gaussian g : next.functions) {
    g.weight = float(double(g.weight) * s);
    out.push_back(g);
  }
  return out;
}

TimeField field_at_time(const Sequence& sequence, double time) {
  TimeField out;
  out.span = locate_time(sequence, time);
  const std::size_t t = out.span.step;
  const double s = out.span.s;
  const Frame& base = sequence.frames[sequence.iframe_of(t)];
  out.offset = base.offset;
  out.scale = base.scale;
  out.functions = sequence.functions_for(t);
  if (s == 0) return out;
  const Frame& next = sequence.frames[t + 1];
  if (next.type == FrameType::P) {
    out.functions = interpolated_list(out.functions, next, s, sequence.quant_rules(),
                                      "step " + std::to_string(t + 1));
    return out;
  }
  for (Gaussian& g : out.functions) g.weight = float(double(g.weight) * (1 - s));
  const double ratio = s * next.scale / base.scale;
  for (Gaussian g : next.functions) {
    g.weight = float(double(g.weight) * ratio);
    out.functions.push_back(g);
  }
  out.offset = (1 - s) * base.offset + s * next.offset;
  return out;
}

std::vector<double> evaluate_at_time(const Sequence& sequence, double time,
                                     std::span<const Vec3> world) {
  const TimeSpan at = locate_time(sequence, time);
  if (at.s == 0) return sequence.evaluate(at.step, world);
  const Frame& next = sequence.frames[at.step + 1];
  if (next.type == FrameType::I) {
    std::vector<double> a = sequence.evaluate(at.step, world);
    const std::vector<double> b = sequence.evaluate(at.step + 1, world);
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = (1 - at.s) * a[i] + at.s * b[i];
    return a;
  }
  const TimeField field = field_at_time(sequence, time);
  return decode_points(field.functions, field.offset, field.scale, sequence.info.domain,
                       sequence.info.settings.cutoff, world);
}

}  // namespace funcvol
