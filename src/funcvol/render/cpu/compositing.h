// render/cpu/compositing (internal to the CPU renderer): the transfer function as the inner loop
// reads it, and front-to-back compositing. Opacity from the table is per reference step
// (transfer_function.h); a sample standing for a segment of `ratio` reference steps gets
//   α' = 1 − (1 − α)^ratio = 1 − exp(−τ · ratio),   τ = −ln(1 − α)
// (the usual opacity correction), with τ interpolated between table entries — zero exactly where
// the table's α is zero, so TransferFunction::transparent() still tells which samples add nothing.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "funcvol/render/cpu/cpu_renderer.h"
#include "funcvol/render/cpu/render_field.h"
#include "funcvol/render/transfer_function.h"

namespace funcvol::cpu_detail {

struct Shading {
  float lo = 0, to_index = 1, last = 1;  // table position = clamp((v − lo)·to_index, 0, last)
  std::vector<std::array<float, 4>> entries;  // r, g, b, τ
  std::vector<std::uint8_t> voxel_clear;      // HR: 1 where every value in the voxel is transparent

  Shading(const TransferFunction& tf, const RenderField& field, bool skip_empty) {
    const auto table = tf.table();
    lo = float(tf.lo());
    last = float(table.size() - 1);
    to_index = float(double(table.size() - 1) / (tf.hi() - tf.lo()));
    for (const Rgba& e : table) {
      const double a = std::min(double(e.a), 0.999999);  // α = 1 would make τ infinite
      entries.push_back({e.r, e.g, e.b, float(-std::log1p(-a))});
    }
    if (field.is_hierarchical() && skip_empty) {
      const auto ranges = field.voxel_ranges();
      voxel_clear.resize(ranges.size());
      for (std::size_t v = 0; v < ranges.size(); ++v)
        voxel_clear[v] = tf.transparent(ranges[v][0], ranges[v][1]) ? 1 : 0;
    }
  }
  bool clear(int voxel) const { return !voxel_clear.empty() && voxel_clear[std::size_t(voxel)]; }
};

// Front-to-back: C += (1 − A)·α'·c, A += (1 − A)·α'.
struct Accumulator {
  float r = 0, g = 0, b = 0, a = 0;

  void add(const Shading& s, float value, float ratio) {
    float t = (value - s.lo) * s.to_index;
    t = t > 0 ? (t < s.last ? t : s.last) : 0;  // also maps NaN to 0
    int i = int(t);
    if (i > int(s.last) - 1) i = int(s.last) - 1;
    const float w = t - float(i);
    const auto& e0 = s.entries[std::size_t(i)];
    const auto& e1 = s.entries[std::size_t(i) + 1];
    const float tau = e0[3] + w * (e1[3] - e0[3]);
    if (tau <= 0) return;
    const float alpha = 1.0f - std::exp(-tau * ratio);
    const float weight = (1.0f - a) * alpha;
    r += weight * (e0[0] + w * (e1[0] - e0[0]));
    g += weight * (e0[1] + w * (e1[1] - e0[1]));
    b += weight * (e0[2] + w * (e1[2] - e0[2]));
    a += weight;
  }
  Rgb over(Rgb background) const {
    return {r + (1 - a) * background.r, g + (1 - a) * background.g, b + (1 - a) * background.b};
  }
};

// Per block of rows; summed in block order.
struct BlockStats {
  std::uint64_t rays = 0, samples = 0, skipped = 0, support_tests = 0, terminated = 0;
};

}  // namespace funcvol::cpu_detail

namespace funcvol::cpu_detail {

// What both methods share for one image.
struct Frame {
  const Scene& scene;
  const RenderField& field;
  const RenderOptions& options;
  const Shading& shading;
  PixelRays rays;
  double diagonal;  // of the data box, unit frame
};

// Rows [y0, y1) of the image.
void raycast_rows(const Frame& frame, int y0, int y1, Image& image, BlockStats& stats);
void slice_rows(const Frame& frame, int y0, int y1, Image& image, BlockStats& stats);

}  // namespace funcvol::cpu_detail
