// render/cpu/render_field: one time step's scalar field in the form the CPU renderer samples —
//   f(x) = base(x) + s · Σ_j φ_j(x)      (paper Eq. 1–2; s the I-frame's normalisation scale)
// where base is the I-frame's offset (I-frames, or P-frames evaluated directly from all their
// frames) or the cached, trilinearly interpolated f(t − 1) (P-frames as §4.3, Fig. 3), and the
// sum runs over the functions the step evaluates: all of them at every sample ("global", GR), or
// those of the leaf holding the sample ("hierarchical", HR — the BSP/octree index of §4.2).
// Functions are packed once as floats in the order the sample visits them (the paper's parameter
// textures). For HR it also keeps, per index voxel, bounds on every value inside the voxel, from
// which a renderer skips empty space exactly. Knows nothing of cameras, images or files.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "funcvol/codec/sequence.h"
#include "funcvol/core/gaussian.h"
#include "funcvol/render/cpu/value_grid.h"

namespace funcvol {

class Hierarchy;

// φ with the data scale folded into the weight and its support box shrunk to float (never larger
// than the double box, so a leaf that lists every function reaching it still does).
struct PackedGaussian {
  float cx = 0, cy = 0, cz = 0, weight = 0;  // μ; s·λ
  float kx = 0, ky = 0, kz = 0, pad0 = 0;    // 1 / (2σ²)
  float lox = 0, loy = 0, loz = 0, pad1 = 0; // support box
  float hix = 0, hiy = 0, hiz = 0, pad2 = 0;

  static PackedGaussian pack(const Gaussian& g, double scale, double cutoff);
  bool empty() const { return lox > hix; }
  // s·λ·exp(−Σ (x−μ)²/(2σ²)) inside the support, 0 outside (the truncated φ of core/gaussian.h).
  float value(float x, float y, float z) const {
    if (x < lox || x > hix || y < loy || y > hiy || z < loz || z > hiz) return 0.0f;
    const float dx = x - cx, dy = y - cy, dz = z - cz;
    return weight * std::exp(-(kx * dx * dx + ky * dy * dy + kz * dz * dz));
  }
};

// What lies under the functions: a constant (the I-frame's offset) or a cached grid.
struct FieldBase {
  double offset = 0;
  std::shared_ptr<const ValueGrid> grid;  // when set, base(x) = grid->sample(x) and offset is unused
};

// Where the field lives and in what units.
struct FieldSetup {
  Domain frame;          // world ↔ unit (the encoding's Domain); cameras are in world units
  Box3 box;              // the data's box in unit coordinates: where samples are taken
  double scale = 1;      // s: data units per unit of λ (the I-frame's normalisation)
  double cutoff = kDefaultCutoff;  // global rendering's support test (HR takes the hierarchy's)
  FieldBase base;
};

class RenderField {
 public:
  RenderField() = default;
  // Global rendering: every function at every sample, with its support test.
  static RenderField global(std::span<const Gaussian> functions, FieldSetup setup);
  // Hierarchical rendering through `hierarchy` (built over the same functions, cutoff from its
  // options): a sample evaluates the list of its leaf only.
  static RenderField hierarchical(const Hierarchy& hierarchy, FieldSetup setup);

  const Domain& frame() const { return frame_; }
  const Box3& domain() const { return domain_; }  // the data's box, unit coordinates
  bool is_hierarchical() const { return hierarchical_; }
  std::size_t function_count() const { return function_count_; }  // distinct functions evaluated
  std::span<const PackedGaussian> packed() const { return packed_; }
  const FieldBase& base() const { return base_; }

  // Index voxels (HR only): 2^L per side over index_bounds(), x fastest.
  int index_size() const { return n_; }
  const Box3& index_bounds() const { return index_bounds_; }
  std::array<float, 3> voxel_size() const { return voxel_; }
  std::array<int, 3> voxel_cell(float x, float y, float z) const {
    std::array<int, 3> c;
    const float p[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) {
      const int i = int((p[a] - lo_[a]) * inv_voxel_[a]);
      c[a] = i < 0 ? 0 : (i >= n_ ? n_ - 1 : i);
    }
    return c;
  }
  int voxel_index(std::array<int, 3> c) const { return c[0] + n_ * (c[1] + n_ * c[2]); }
  int voxel_at(float x, float y, float z) const { return voxel_index(voxel_cell(x, y, z)); }
  std::array<int, 3> voxel_coords(int voxel) const {
    return {voxel % n_, (voxel / n_) % n_, voxel / (n_ * n_)};
  }
  // Lower corner of voxel cell c (float, as voxel_cell() computes).
  float voxel_lo(int axis, int c) const { return lo_[std::size_t(axis)] + float(c) * voxel_[std::size_t(axis)]; }
  // Every value f takes inside the closed voxel lies in [first, second] (padded for rounding).
  std::span<const std::array<float, 2>> voxel_ranges() const { return voxel_range_; }

  // f at a unit point, through the leaf of its voxel (HR) or all functions (GR). `evaluated`
  // counts the functions whose support test ran.
  float value(float x, float y, float z, std::uint64_t* evaluated = nullptr) const {
    return hierarchical_ ? value_in_voxel(voxel_at(x, y, z), x, y, z, evaluated)
                         : base_value(x, y, z) + sum(packed_, x, y, z, evaluated);
  }
  // HR: f at a point known to lie in index voxel `voxel`.
  float value_in_voxel(int voxel, float x, float y, float z, std::uint64_t* evaluated) const {
    const std::array<std::uint32_t, 2> l = leaf_[leaf_of_voxel_[std::size_t(voxel)]];
    return base_value(x, y, z) + sum(std::span(packed_).subspan(l[0], l[1]), x, y, z, evaluated);
  }

 private:
  float base_value(float x, float y, float z) const {
    return base_.grid ? base_.grid->sample(x, y, z) : float(base_.offset);
  }
  static float sum(std::span<const PackedGaussian> list, float x, float y, float z,
                   std::uint64_t* evaluated) {
    float s = 0;
    for (const PackedGaussian& g : list) s += g.value(x, y, z);
    if (evaluated) *evaluated += list.size();
    return s;
  }
  void compute_voxel_ranges(double cutoff_value);

  Domain frame_;
  Box3 domain_;
  FieldBase base_;
  bool hierarchical_ = false;
  std::size_t function_count_ = 0;
  std::vector<PackedGaussian> packed_;  // GR: all; HR: the leaves' lists one after another
  // HR
  int n_ = 1;
  Box3 index_bounds_;
  std::array<float, 3> lo_{0, 0, 0}, voxel_{1, 1, 1}, inv_voxel_{1, 1, 1};
  std::vector<std::uint32_t> leaf_of_voxel_;
  std::vector<std::array<std::uint32_t, 2>> leaf_;  // (first, count) into packed_
  std::vector<std::array<float, 2>> voxel_range_;
};

}  // namespace funcvol
