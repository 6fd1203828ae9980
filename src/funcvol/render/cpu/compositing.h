// render/cpu/compositing (internal to the CPU renderer): front-to-back compositing with the
// shared shading tables (render/shading.h), and one sample of a field.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "funcvol/render/cpu/cpu_renderer.h"
#include "funcvol/render/render_field.h"
#include "funcvol/render/shading.h"

namespace funcvol::cpu_detail {

// Front-to-back: C += (1 − A)·α'·c, A += (1 − A)·α'.
struct Accumulator {
  float r = 0, g = 0, b = 0, a = 0;

  // A sample standing for `ratio` reference steps (slicing: depends on the pixel).
  void add(const Shading& s, float value, float ratio) {
    float w;
    const auto& e0 = entry(s.extinction, s, value, w);
    const auto& e1 = (&e0)[1];
    const float tau = e0[3] + w * (e1[3] - e0[3]);
    if (tau <= 0) return;
    blend(e0, e1, w, 1.0f - std::exp(-tau * ratio));
  }
  // A sample standing for the Shading's fixed ratio (ray casting: every sample the same).
  void add_fixed(const Shading& s, float value) {
    float w;
    const auto& e0 = entry(s.corrected, s, value, w);
    const auto& e1 = (&e0)[1];
    const float alpha = e0[3] + w * (e1[3] - e0[3]);
    if (alpha <= 0) return;
    blend(e0, e1, w, alpha);
  }
  Rgb over(Rgb background) const {
    return {r + (1 - a) * background.r, g + (1 - a) * background.g, b + (1 - a) * background.b};
  }

 private:
  static const std::array<float, 4>& entry(const std::vector<std::array<float, 4>>& table,
                                           const Shading& s, float value, float& w) {
    const float t = s.position(value);
    int i = int(t);
    if (i > int(s.last) - 1) i = int(s.last) - 1;
    w = t - float(i);
    return table[std::size_t(i)];
  }
  void blend(const std::array<float, 4>& e0, const std::array<float, 4>& e1, float w, float alpha) {
    const float weight = (1.0f - a) * alpha;
    r += weight * (e0[0] + w * (e1[0] - e0[0]));
    g += weight * (e0[1] + w * (e1[1] - e0[1]));
    b += weight * (e0[2] + w * (e1[2] - e0[2]));
    a += weight;
  }
};

// Per block of rows; summed in block order.
struct BlockStats {
  std::uint64_t rays = 0, samples = 0, skipped = 0, culled = 0, support_tests = 0, terminated = 0;
};

// One sample of a field: its value, or why it adds nothing. Hierarchical: a transparent voxel
// (Skipped), or — over the cache — a cached value that stays transparent whatever the voxel's
// functions add to it (their sum's bounds; Culled) is passed over without evaluating a single
// function. Global: every function, always.
enum class SampleResult : std::uint8_t { Value, Skipped, Culled };
inline SampleResult sample_value(const RenderField::Sampler& field, const Shading& shading,
                                 const EmptySpace& empty, bool hierarchical, int voxel, float x,
                                 float y, float z, float& value, std::uint64_t& tests) {
  if (!hierarchical) {
    value = field.base(x, y, z) + field.all_sum(x, y, z, tests);
    return SampleResult::Value;
  }
  if (empty.clear(voxel)) return SampleResult::Skipped;
  const float base = field.base(x, y, z);
  if (field.has_grid() && empty.enabled()) {
    const std::array<float, 2> r = field.function_range(voxel);
    if (shading.clear_values(base + r[0], base + r[1])) return SampleResult::Culled;
  }
  value = base + field.voxel_sum(voxel, x, y, z, tests);
  return SampleResult::Value;
}

// ⌈x⌉ and ⌊x⌋ without a libm call (baseline x86-64 has no rounding instruction).
inline long ceil_long(double x) {
  const long i = long(x);
  return i < x ? i + 1 : i;
}
inline long floor_long(double x) {
  const long i = long(x);
  return i > x ? i - 1 : i;
}

}  // namespace funcvol::cpu_detail

namespace funcvol::cpu_detail {

// What both methods share for one image.
struct Frame {
  const Scene& scene;
  const RenderField& field;
  const RenderOptions& options;
  const Shading& shading;
  const EmptySpace& empty;
  PixelRays rays;
  double diagonal;  // of the data box, unit frame
};

// Rows [y0, y1) of the image.
void raycast_rows(const Frame& frame, int y0, int y1, Image& image, BlockStats& stats);
void slice_rows(const Frame& frame, int y0, int y1, Image& image, BlockStats& stats);

}  // namespace funcvol::cpu_detail
