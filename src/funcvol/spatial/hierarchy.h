// spatial/hierarchy: the BSP tree and the octree over function supports (paper §4.1, Figs. 4–5;
// the octree of Jang et al. 2004). Each function's influence range is its support box (|φ| ≥
// cutoff); a cell is split until it lists at most M_max functions or has reached level L_max, and
// a function whose support crosses a plane is listed on both sides. The octree halves a cell
// along all three axes; the BSP tree along the one axis (through the cell centre) that leaves the
// fewest functions after the split.
//
// Leaves are aligned with a grid of 2^depth ≤ 2^L_max cells per side over bounds() (the paper's
// 3D index texture), so the leaf holding a point is one lookup. Each leaf lists its functions in
// ascending function order, and evaluation sums them in that order: equal, bit for bit, to the
// brute-force truncated sum (core/gaussian.h evaluate_sum). Works in the unit frame of the
// encoding; knows nothing of files, GL or the CLI.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "funcvol/core/encoding.h"

#include "funcvol/core/gaussian.h"
#include "funcvol/core/size_limits.h"

namespace funcvol {

enum class HierarchyType : std::uint8_t { Bsp = 0, Octree = 1 };
template <>
struct EnumNames<HierarchyType> {
  static constexpr std::array<std::string_view, 2> names{"bsp", "octree"};
};
HierarchyType parse_hierarchy_type(std::string_view name);  // "bsp" | "octree"; throws Error

struct HierarchyOptions {
  HierarchyType type = HierarchyType::Bsp;
  int max_per_cell = 32;           // M_max-percell: a cell listing more is split
  int max_level = 6;               // L_max: no cell is split more than L_max times along any axis
  double cutoff = kDefaultCutoff;  // influence range: |φ| ≥ cutoff
  MemoryBudget memory;             // for the index grid: 4 bytes per voxel, (2^depth)³ voxels
  void validate() const;           // throws Error on absurd values
};

// A leaf cell. Its functions are function_ids()[first, first + count).
struct HierarchyCell {
  Box3 box;
  std::array<std::uint8_t, 3> level{};  // times split along x, y, z
  std::uint32_t first = 0;
  std::uint32_t count = 0;
};

// Table 2's columns for one hierarchy.
struct HierarchyStats {
  std::uint64_t functions = 0;         // distinct functions (with a non-empty support)
  std::uint64_t cells = 0;             // leaf cells
  std::uint64_t functions_stored = 0;  // Σ over leaves of their list lengths (with duplicates)
  std::uint64_t max_per_cell = 0;
  double mean_per_cell = 0;
  int depth = 0;  // deepest level reached along any axis
  // What the paper's Fig. 6 packing would take: each leaf's list laid out consecutively in two
  // float RGBA textures of width T_max (λ, μ; σ — three when a function is rotated: its
  // quaternion), a list moving to the next row when it would cross a row's end (one longer than
  // a row starts a row and wraps), plus the 3D index grid (2^depth per side, 16 bytes a voxel).
  // Reported for Table 2; the renderers pack their own per-voxel lists (render/render_field.h).
  std::uint64_t texture_bytes = 0;
};

class Hierarchy {
 public:
  Hierarchy() = default;
  // `domain` is the data's box in unit coordinates; bounds() is domain ∪ every support, so a point
  // outside bounds() lies in no support and evaluates to exactly 0.
  Hierarchy(std::span<const Gaussian> functions, const Box3& domain,
            const HierarchyOptions& options = {});

  const HierarchyOptions& options() const { return options_; }
  const Box3& bounds() const { return bounds_; }
  std::span<const Gaussian> functions() const { return functions_; }
  std::span<const Box3> supports() const { return supports_; }
  std::span<const HierarchyCell> cells() const { return cells_; }
  std::span<const std::uint32_t> function_ids() const { return ids_; }
  std::span<const std::uint32_t> cell_functions(std::size_t cell) const {
    return std::span(ids_).subspan(cells_[cell].first, cells_[cell].count);
  }

  // 2^depth per side, depth ≤ L_max the deepest split of any leaf along any axis.
  int index_size() const { return 1 << depth_; }
  int depth() const { return depth_; }
  // Leaf per index voxel, x fastest (index_size()³ entries).
  std::span<const std::uint32_t> index_grid() const { return index_; }
  // Leaf holding a unit point; −1 outside bounds().
  int cell_at(Vec3 unit) const;

  // Truncated Σ φ_j(x) (paper Eq. 1) through the leaf's list; equals evaluate_sum bit for bit.
  double evaluate(Vec3 unit) const;
  // Many points (threads; deterministic).
  void evaluate(std::span<const Vec3> unit, std::span<double> out) const;
  // A rectilinear lattice, the points (axes[0][i], axes[1][j], axes[2][k]), x fastest; each value
  // the same as evaluate() gives at that point. Leaf by leaf, each function splatted over the
  // lattice points of its leaf inside its support: the cost is Σ support points, with no test
  // of far functions. Threads over leaves; deterministic.
  std::vector<double> evaluate_lattice(const std::array<std::vector<double>, 3>& axes) const;

  HierarchyStats stats(int texture_width = 4096) const;

 private:
  HierarchyOptions options_;
  Box3 bounds_;
  std::vector<Gaussian> functions_;
  std::vector<Box3> supports_;
  std::vector<Rot3> axes_;  // each function's rotation matrix, once (not per evaluation)
  std::vector<HierarchyCell> cells_;
  std::vector<std::uint32_t> ids_;
  std::vector<std::uint32_t> index_;
  std::vector<std::array<int, 3>> cell_origin_;  // each leaf's first index voxel
  std::array<double, 3> voxel_{1, 1, 1};         // index voxel size per axis
  int depth_ = 0;

  void build(const std::vector<std::uint32_t>& all);
  void fill_index();
  std::size_t voxel_index(int i, int j, int k) const;
};

}  // namespace funcvol
