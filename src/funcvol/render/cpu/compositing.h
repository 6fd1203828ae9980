// render/cpu/compositing (internal to the CPU renderer): the transfer function as the inner loop
// reads it, the empty space it leaves, and front-to-back compositing. Opacity from the table is per
// reference step (transfer_function.h); a sample standing for a segment of `ratio` reference steps
// gets
//   α' = 1 − (1 − α)^ratio = 1 − exp(−τ · ratio),   τ = −ln(1 − α)
// (the usual opacity correction), with τ interpolated between table entries — zero exactly where
// the table's α is zero, so TransferFunction::transparent() still tells which samples add nothing.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "funcvol/render/cpu/cpu_renderer.h"
#include "funcvol/render/cpu/render_field.h"
#include "funcvol/render/transfer_function.h"

namespace funcvol::cpu_detail {

// The transfer function as the inner loop reads it.
struct Shading {
  float lo = 0, to_index = 1, last = 1;  // table position = clamp((v − lo)·to_index, 0, last)
  std::vector<std::array<float, 4>> extinction;  // r, g, b, τ: any ratio (slicing, per pixel)
  std::vector<std::array<float, 4>> corrected;   // r, g, b, α' at `fixed_ratio` (ray casting)
  std::vector<std::uint32_t> opaque_before;      // entries with α > 0 among [0, i)

  Shading(const TransferFunction& tf, float fixed_ratio) {
    const auto table = tf.table();
    lo = float(tf.lo());
    last = float(table.size() - 1);
    to_index = float(double(table.size() - 1) / (tf.hi() - tf.lo()));
    opaque_before.push_back(0);
    for (const Rgba& e : table) {
      const double a = std::min(double(e.a), 0.999999);  // α = 1 would make τ infinite
      const double tau = -std::log1p(-a);
      extinction.push_back({e.r, e.g, e.b, float(tau)});
      corrected.push_back({e.r, e.g, e.b, float(-std::expm1(-tau * fixed_ratio))});
      opaque_before.push_back(opaque_before.back() + (e.a > 0));
    }
  }
  float position(float value) const {
    const float t = (value - lo) * to_index;
    return t > 0 ? (t < last ? t : last) : 0;  // also maps NaN to 0
  }
  // True when every value in [v0, v1] has opacity 0 — Accumulator then adds nothing for any of
  // them (it reads the entries at ⌊position⌋ and, with a non-zero weight, the next one).
  bool clear_values(float v0, float v1) const {
    const float p0 = position(v0), p1 = position(v1);
    const int i0 = int(p0), i1 = int(p1) + (p1 > float(int(p1)) ? 1 : 0);
    return opaque_before[std::size_t(i1) + 1] == opaque_before[std::size_t(i0)];
  }
};

// Which index voxels of a hierarchical field hold only transparent values for this transfer
// function, and how large a clear block (2^m voxels per side, aligned: a min-mip of the voxel
// flags) each lies in, so that a ray crosses a large empty region in one jump.
class EmptySpace {
 public:
  EmptySpace(const RenderField& field, const Shading& shading, bool enabled)
      : EmptySpace(field.voxel_ranges(), field.index_size(), shading,
                   enabled && field.is_hierarchical()) {}
  // From the voxel value ranges alone (n³ of them): what the GL renderer keeps of a field.
  EmptySpace(std::span<const std::array<float, 2>> ranges, int n, const Shading& shading,
             bool enabled) {
    if (!enabled) return;
    n_ = n;
    std::vector<std::uint8_t> clear(ranges.size());
    for (std::size_t v = 0; v < ranges.size(); ++v)
      clear[v] = shading.clear_values(ranges[v][0], ranges[v][1]) ? 1 : 0;
    // A min-mip: mip[m] flags the clear blocks of 2^m voxels per side (mip[0] the voxels).
    std::vector<std::vector<std::uint8_t>> mip{std::move(clear)};
    for (int size = n_ / 2; size >= 1; size /= 2) {
      const int f = size * 2;
      const std::vector<std::uint8_t>& finer = mip.back();
      std::vector<std::uint8_t> coarse(std::size_t(size) * size * size);
      for (int z = 0; z < size; ++z)
        for (int y = 0; y < size; ++y)
          for (int x = 0; x < size; ++x) {
            std::uint8_t all = 1;
            for (int c = 0; c < 8; ++c)
              all &= finer[index(2 * x + (c & 1), 2 * y + (c >> 1 & 1), 2 * z + (c >> 2), f)];
            coarse[index(x, y, z, size)] = all;
          }
      mip.push_back(std::move(coarse));
    }
    // level_[v] = 1 + the largest m whose block around v is all clear; 0: v is not clear.
    level_.assign(mip[0].size(), 0);
    for (int z = 0; z < n_; ++z)
      for (int y = 0; y < n_; ++y)
        for (int x = 0; x < n_; ++x) {
          const std::size_t v = index(x, y, z, n_);
          if (!mip[0][v]) continue;
          int m = 1;
          while (m < int(mip.size()) && mip[std::size_t(m)][index(x >> m, y >> m, z >> m, n_ >> m)])
            ++m;
          level_[v] = std::uint8_t(m);
        }
  }
  bool enabled() const { return !level_.empty(); }
  bool clear(int voxel) const { return !level_.empty() && level_[std::size_t(voxel)] != 0; }
  // m of the largest clear block holding a clear voxel (0: the voxel alone).
  int block_level(int voxel) const { return level_[std::size_t(voxel)] - 1; }

 private:
  static std::size_t index(int x, int y, int z, int n) {
    return std::size_t(x) + std::size_t(n) * (std::size_t(y) + std::size_t(n) * std::size_t(z));
  }
  int n_ = 0;
  std::vector<std::uint8_t> level_;
};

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
