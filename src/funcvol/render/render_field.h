// render/render_field: one time step's scalar field in the form both renderers sample —
//   f(x) = base(x) + s · Σ_j φ_j(x)      (paper Eq. 1–2; s the I-frame's normalisation scale)
// where base is the I-frame's offset (I-frames, or P-frames evaluated directly from all their
// frames) or the cached, trilinearly interpolated f(t − 1) (P-frames as §4.3, Fig. 3), and the
// sum runs over the functions the step evaluates: all of them at every sample ("global", GR), or
// through the BSP tree / octree ("hierarchical", HR, §4.2): an index voxel over the data box
// lists the functions of the hierarchy's leaves under it that reach the voxel (render_index.cpp),
// so a sample tests a handful of functions. Functions are packed once as floats (the paper's
// parameter textures, Fig. 6). HR also keeps bounds on every value inside each voxel, from which
// a renderer skips empty space exactly. Knows nothing of cameras, images or files.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "funcvol/codec/sequence.h"
#include "funcvol/core/gaussian.h"
#include "funcvol/render/value_grid.h"

namespace funcvol {

class Hierarchy;

// φ with the data scale folded into the weight and its support box rounded to float inwards
// (never larger than the double box, so a list of every function reaching a box still is one).
// The exponent is the quadratic form q = dᵀ A d of d = x − μ, A = R diag(1/(2σ²)) Rᵀ: kx, ky, kz
// its diagonal, kxy, kxz, kyz twice its off-diagonal entries (0 for axis-aligned functions, whose
// q is then exactly Σ k_a d_a²).
struct PackedGaussian {
  float cx = 0, cy = 0, cz = 0, weight = 0;  // μ; s·λ
  float kx = 0, ky = 0, kz = 0, kxy = 0;     // A's diagonal; 2·A_xy
  float lox = 0, loy = 0, loz = 0, kxz = 0;  // support box; 2·A_xz
  float hix = 0, hiy = 0, hiz = 0, kyz = 0;  // 2·A_yz

  static PackedGaussian pack(const Gaussian& g, double scale, double cutoff);
  bool empty() const { return lox > hix; }
  bool contains(float x, float y, float z) const {
    return (x >= lox) & (x <= hix) & (y >= loy) & (y <= hiy) & (z >= loz) & (z <= hiz);
  }
  float unclipped(float x, float y, float z) const {
    const float dx = x - cx, dy = y - cy, dz = z - cz;
    return weight * std::exp(-(kx * dx * dx + ky * dy * dy + kz * dz * dz +
                               (kxy * dx * dy + kxz * dx * dz + kyz * dy * dz)));
  }
  // s·λ·exp(−q) inside the support, 0 outside (the truncated φ of core/gaussian.h).
  // Tests first: for lists where most functions miss the point (global rendering).
  float value(float x, float y, float z) const {
    if (x < lox || x > hix || y < loy || y > hiy || z < loz || z > hiz) return 0.0f;
    return unclipped(x, y, z);
  }
  // The same number, without a branch: for lists where most functions reach the point (a
  // voxel's own functions), where an unpredictable test costs more than the exponential.
  float value_branchless(float x, float y, float z) const {
    const float v = unclipped(x, y, z);
    return contains(x, y, z) ? v : 0.0f;
  }
};

// What lies under the functions: a constant (the I-frame's offset) or a cached grid.
struct FieldBase {
  double offset = 0;
  std::shared_ptr<const ValueGrid>
      grid;  // when set, base(x) = grid->sample(x) and offset is unused
};

// Where the field lives and in what units.
struct FieldSetup {
  Domain frame;      // world ↔ unit (the encoding's Domain); cameras are in its view space
  Box3 box;          // the data's box in unit coordinates: where samples are taken
  double scale = 1;  // s: data units per unit of λ (the I-frame's normalisation)
  double cutoff = kDefaultCutoff;  // global rendering's support test (HR takes the hierarchy's)
  FieldBase base;
};

class RenderField {
 public:
  RenderField() = default;
  // Global rendering: every function at every sample, with its support test.
  static RenderField global(std::span<const Gaussian> functions, FieldSetup setup);
  // Hierarchical rendering through `hierarchy` (built over the same functions, cutoff from its
  // options): a sample evaluates its voxel's list only.
  static RenderField hierarchical(const Hierarchy& hierarchy, FieldSetup setup);

  const Domain& frame() const { return frame_; }
  const Box3& domain() const { return domain_; }  // the data's box, unit coordinates
  bool is_hierarchical() const { return hierarchical_; }
  std::size_t function_count() const { return function_count_; }  // distinct functions evaluated
  std::span<const PackedGaussian> packed() const { return packed_; }
  const FieldBase& base() const { return base_; }

  // Index voxels (HR only): 2^L_max per side over index_bounds() (the data box), x fastest.
  int index_size() const { return n_; }
  const Box3& index_bounds() const { return index_bounds_; }
  // The voxel grid in float, as RenderField::Sampler reads it (and the GL renderer uploads it).
  const std::array<float, 3>& voxel_origin() const { return lo_; }
  const std::array<float, 3>& voxel_size() const { return voxel_; }
  const std::array<float, 3>& inverse_voxel_size() const { return inv_voxel_; }
  // Every value f takes inside the closed voxel lies in voxel_ranges()[v] (padded for rounding).
  std::span<const std::array<float, 2>> voxel_ranges() const { return voxel_range_; }
  // What a sample in voxel v reads, in one 16-byte record: its functions
  // voxel_functions_[first, first + count) and the bounds [lo, hi] of their sum s·Σ φ_j there.
  struct VoxelEntry {
    std::uint32_t first = 0, count = 0;
    float lo = 0, hi = 0;
  };
  std::span<const VoxelEntry> voxel_entries() const { return voxel_entry_; }  // n³, x fastest
  std::span<const std::uint32_t> voxel_functions() const { return voxel_functions_; }
  // Σ over voxels of the functions listed for them (the per-voxel lists' length).
  std::size_t voxel_list_entries() const { return voxel_functions_.size(); }

  class Sampler;
  // f at a unit point, through its voxel's list (HR) or all functions (GR).
  float value(float x, float y, float z) const;

 private:
 private:
  void index_voxels(const Hierarchy& hierarchy, double cutoff_value);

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
  std::vector<std::array<float, 2>> voxel_range_;
  // Per voxel, the functions of the leaves under it that reach it (indices into packed_, in
  // function order), addressed by its VoxelEntry.
  std::vector<VoxelEntry> voxel_entry_;
  std::vector<std::uint32_t> voxel_functions_;
};

// The inner loop's view of a RenderField: what a sample reads, copied into one small object the
// compiler keeps in registers. Valid while the field lives.
class RenderField::Sampler {
 public:
  explicit Sampler(const RenderField& f)
      : packed_(f.packed_.data()),
        all_(std::uint32_t(f.packed_.size())),
        entries_(f.voxel_entry_.data()),
        ids_(f.voxel_functions_.data()),
        n_(f.n_),
        lo_(f.lo_),
        voxel_(f.voxel_),
        inv_voxel_(f.inv_voxel_),
        offset_(float(f.base_.offset)),
        grid_(f.base_.grid ? ValueGrid::Sampler(*f.base_.grid) : ValueGrid::Sampler(empty_grid())),
        has_grid_(bool(f.base_.grid)) {}

  bool has_grid() const { return has_grid_; }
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
  // Lower face of voxel cell c along an axis (as voxel_cell() divides).
  float voxel_face(int axis, int c) const {
    return lo_[std::size_t(axis)] + float(c) * voxel_[std::size_t(axis)];
  }

  // Bounds of voxel_sum() anywhere in the voxel.
  std::array<float, 2> function_range(int voxel) const {
    return {entries_[voxel].lo, entries_[voxel].hi};
  }
  // The base: cached f(t − 1) or the offset.
  float base(float x, float y, float z) const { return has_grid_ ? grid_(x, y, z) : offset_; }
  // s·Σ φ_j over the voxel's list (HR) or over every function (GR), in function order; `tests`
  // counts the support tests. Functions that cannot reach the voxel are left out: they would
  // add exactly 0.
  float voxel_sum(int voxel, float x, float y, float z, std::uint64_t& tests) const {
    const VoxelEntry& e = entries_[voxel];
    const std::uint32_t begin = e.first, end = e.first + e.count;
    float s = 0;
    for (std::uint32_t i = begin; i < end; ++i) s += packed_[ids_[i]].value_branchless(x, y, z);
    tests += end - begin;
    return s;
  }
  float all_sum(float x, float y, float z, std::uint64_t& tests) const {
    return sum(packed_, all_, x, y, z, tests);
  }

 private:
  static float sum(const PackedGaussian* g, std::uint32_t n, float x, float y, float z,
                   std::uint64_t& tests) {
    float s = 0;
    for (std::uint32_t i = 0; i < n; ++i) s += g[i].value(x, y, z);
    tests += n;
    return s;
  }
  static const ValueGrid& empty_grid();

  const PackedGaussian* packed_;
  std::uint32_t all_;
  const VoxelEntry* entries_;
  const std::uint32_t* ids_;
  int n_;
  std::array<float, 3> lo_, voxel_, inv_voxel_;
  float offset_;
  ValueGrid::Sampler grid_;
  bool has_grid_;
};

inline float RenderField::value(float x, float y, float z) const {
  const Sampler s(*this);
  std::uint64_t tests = 0;
  if (!hierarchical_) return s.base(x, y, z) + s.all_sum(x, y, z, tests);
  return s.base(x, y, z) + s.voxel_sum(s.voxel_index(s.voxel_cell(x, y, z)), x, y, z, tests);
}

}  // namespace funcvol
