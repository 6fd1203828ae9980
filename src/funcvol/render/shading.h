// render/shading: the transfer function as a renderer's inner loop reads it, and the empty space
// it leaves — shared by both backends (the GL renderer uploads these same tables), so that both
// skip exactly the same samples. Opacity from the table is per reference step
// (transfer_function.h); a sample standing for a segment of `ratio` reference steps gets
//   α' = 1 − (1 − α)^ratio = 1 − exp(−τ · ratio),   τ = −ln(1 − α)
// (the usual opacity correction), with τ interpolated between table entries — zero exactly where
// the table's α is zero, so TransferFunction::transparent() still tells which samples add nothing.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "funcvol/render/render_field.h"
#include "funcvol/render/transfer_function.h"

namespace funcvol {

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

}  // namespace funcvol
