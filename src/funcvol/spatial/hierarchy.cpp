#include "funcvol/spatial/hierarchy.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/core/size_limits.h"

namespace funcvol {

HierarchyType parse_hierarchy_type(std::string_view name) {
  return parse_choice<HierarchyType>(name, "hierarchy type");
}

void HierarchyOptions::validate() const {
  if (max_per_cell < 1 || max_per_cell > (1 << 24))
    throw OptionError("max_per_cell",
                      "must be in [1, 16777216], got " + std::to_string(max_per_cell));
  // 2^10 per side is already 2^30 index voxels (16 GiB packed); beyond that is no hierarchy.
  if (max_level < 0 || max_level > 10)
    throw OptionError("max_level", "must be in [0, 10], got " + std::to_string(max_level));
  if (!(cutoff > 0) || !std::isfinite(cutoff)) throw OptionError("cutoff", "must be > 0");
}

namespace {

// A cell under construction: index-voxel range [lo, hi) per axis and its function list.
struct Node {
  std::array<int, 3> lo{}, hi{};
  std::array<std::uint8_t, 3> level{};
  std::uint8_t futile =
      0;  // futile splits on the way to this node since the last one that parted functions
  std::vector<std::uint32_t> list;
};

// A split is futile when two or more children still list every function of the cell (for the
// BSP: both), and it parts functions when its largest child lists fewer; one that only trims
// empty space (one child keeps all, the others less) is neither.
// Functions that overlap one centre plane may still part at the next one, so a futile split or
// two can pay; functions that share a point (duplicates, a zero grid spacing) never part, and
// without this bound every futile split would double their lists, down to L_max (~1 MB per
// function). After kMaxFutileSplits futile splits with no parting in between, a cell stays a leaf.
constexpr std::uint8_t kMaxFutileSplits = 2;

// The futile count a child inherits, or nothing when the cell must stay a leaf.
std::optional<std::uint8_t> futile_after(std::uint8_t futile, std::size_t listed,
                                         std::size_t largest_child, int children_with_all) {
  if (largest_child < listed) return std::uint8_t(0);
  if (children_with_all < 2) return futile;
  if (futile >= kMaxFutileSplits) return std::nullopt;
  return std::uint8_t(futile + 1);
}

}  // namespace

Hierarchy::Hierarchy(std::span<const Gaussian> functions, const Box3& domain,
                     const HierarchyOptions& options)
    : options_(options), functions_(functions.begin(), functions.end()) {
  options_.validate();
  bounds_ = domain;
  supports_.reserve(functions_.size());
  std::vector<std::uint32_t> all;
  for (std::size_t j = 0; j < functions_.size(); ++j) {
    supports_.push_back(functions_[j].support(options_.cutoff));
    axes_.push_back(functions_[j].axes());
    if (supports_.back().empty()) continue;
    all.push_back(std::uint32_t(j));
    bounds_.expand(supports_.back().lo);
    bounds_.expand(supports_.back().hi);
  }
  if (bounds_.empty()) bounds_ = Box3{{0, 0, 0}, {1, 1, 1}};
  // Build on the finest grid, 2^L_max per side ...
  const int n = 1 << options_.max_level;
  for (int a = 0; a < 3; ++a) {
    // A flat domain (a slice of points) still gets a cell of positive size.
    if (!(bounds_.hi[a] > bounds_.lo[a])) bounds_.hi[a] = bounds_.lo[a] + 1e-6;
    voxel_[a] = (bounds_.hi[a] - bounds_.lo[a]) / n;
  }
  build(all);
  // ... then keep the index grid only as fine as the deepest leaf needs: a P-frame of a few
  // functions gets a 2³ index, not 64³ (same lookups, a fraction of the texture memory).
  for (const HierarchyCell& c : cells_)
    for (int a = 0; a < 3; ++a) depth_ = std::max(depth_, int(c.level[a]));
  const int shift = options_.max_level - depth_;
  for (auto& origin : cell_origin_)
    for (int& v : origin) v >>= shift;
  for (int a = 0; a < 3; ++a) voxel_[a] = (bounds_.hi[a] - bounds_.lo[a]) / index_size();
  fill_index();
}

void Hierarchy::build(const std::vector<std::uint32_t>& all) {
  const int n = 1 << options_.max_level;
  // Lists are made against each cell's box grown by a hair, so that a point the index lookup
  // assigns to a cell despite round-off at a face still finds every support containing it; a
  // listed function that misses the point is rejected by the support test in evaluate().
  double eps = 0;
  for (int a = 0; a < 3; ++a) eps = std::max(eps, 1e-9 * (bounds_.hi[a] - bounds_.lo[a]));
  auto box_of = [&](const std::array<int, 3>& lo, const std::array<int, 3>& hi) {
    Box3 b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = bounds_.lo[a] + lo[a] * voxel_[a];
      b.hi[a] = hi[a] == n ? bounds_.hi[a] : bounds_.lo[a] + hi[a] * voxel_[a];
    }
    return b;
  };
  auto grown = [&](Box3 b) {
    for (int a = 0; a < 3; ++a) b.lo[a] -= eps, b.hi[a] += eps;
    return b;
  };
  auto filter = [&](const std::vector<std::uint32_t>& list, const Box3& box) {
    const Box3 g = grown(box);
    std::vector<std::uint32_t> out;
    for (std::uint32_t j : list)
      if (supports_[j].overlaps(g)) out.push_back(j);
    return out;
  };
  auto emit = [&](Node& node) {
    HierarchyCell cell;
    cell.box = box_of(node.lo, node.hi);
    cell.level = node.level;
    cell.first = std::uint32_t(ids_.size());
    cell.count = std::uint32_t(node.list.size());
    ids_.insert(ids_.end(), node.list.begin(), node.list.end());
    cells_.push_back(cell);
    cell_origin_.push_back(node.lo);
  };
  // Children of a split along `axis` at the cell centre (index coordinates are exact: cells are
  // powers of two of voxels, so the centre plane lies on the index grid).
  auto half = [&](const Node& node, int axis, int side) {
    Node c;
    c.lo = node.lo, c.hi = node.hi, c.level = node.level, c.futile = node.futile;
    const int mid = (node.lo[axis] + node.hi[axis]) / 2;
    (side == 0 ? c.hi : c.lo)[axis] = mid;
    c.level[axis] = std::uint8_t(c.level[axis] + 1);
    return c;
  };
  const std::uint32_t max_per_cell = std::uint32_t(options_.max_per_cell);
  const int max_level = options_.max_level;
  std::function<void(Node&)> split = [&](Node& node) {
    if (node.list.size() <= max_per_cell) return emit(node);
    if (options_.type == HierarchyType::Octree) {
      if (node.level[0] >= max_level) return emit(node);
      std::array<Node, 8> children;
      std::size_t largest = 0;
      int with_all = 0;
      for (int child = 0; child < 8; ++child) {
        Node& c = children[std::size_t(child)];
        c.lo = node.lo, c.hi = node.hi, c.level = node.level;
        for (int a = 0; a < 3; ++a) c = half(c, a, (child >> a) & 1);
        c.list = filter(node.list, box_of(c.lo, c.hi));
        largest = std::max(largest, c.list.size());
        with_all += c.list.size() == node.list.size();
      }
      const auto futile = futile_after(node.futile, node.list.size(), largest, with_all);
      if (!futile) return emit(node);
      node.list.clear();
      node.list.shrink_to_fit();
      for (Node& c : children) {
        c.futile = *futile;
        split(c);
      }
      return;
    }
    // BSP: the axis whose centre plane leaves the fewest functions in the two halves (paper
    // §4.1). Ties go to the split with the smaller larger half (a plane that leaves every
    // function on one side ties with a useful one but does nothing), then to the less-split
    // axis, then to x, y, z in order.
    int best = -1;
    std::array<std::size_t, 3> best_key{};
    Node best_lo, best_hi;
    for (int a = 0; a < 3; ++a) {
      if (node.level[a] >= max_level) continue;
      Node lo = half(node, a, 0), hi = half(node, a, 1);
      lo.list = filter(node.list, box_of(lo.lo, lo.hi));
      hi.list = filter(node.list, box_of(hi.lo, hi.hi));
      const std::array<std::size_t, 3> key{lo.list.size() + hi.list.size(),
                                           std::max(lo.list.size(), hi.list.size()), node.level[a]};
      if (best < 0 || key < best_key) {
        best = a, best_key = key;
        best_lo = std::move(lo), best_hi = std::move(hi);
      }
    }
    if (best < 0) return emit(node);
    const std::size_t n = node.list.size();
    const auto futile =
        futile_after(node.futile, n, std::max(best_lo.list.size(), best_hi.list.size()),
                     int(best_lo.list.size() == n) + int(best_hi.list.size() == n));
    if (!futile) return emit(node);
    best_lo.futile = best_hi.futile = *futile;
    node.list.clear();
    node.list.shrink_to_fit();
    split(best_lo);
    split(best_hi);
  };
  Node root;
  root.hi = {n, n, n};
  root.list = all;
  split(root);
}

void Hierarchy::fill_index() {
  const std::size_t n = std::size_t(index_size());
  options_.memory.require(n * n * n * sizeof(std::uint32_t),
                          "a hierarchy index grid of " + std::to_string(n) + "³ voxels");
  index_.assign(n * n * n, 0);
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    std::array<std::size_t, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::size_t(cell_origin_[c][a]);
      hi[a] = lo[a] + (n >> cells_[c].level[a]);
    }
    for (std::size_t k = lo[2]; k < hi[2]; ++k)
      for (std::size_t j = lo[1]; j < hi[1]; ++j)
        for (std::size_t i = lo[0]; i < hi[0]; ++i) index_[i + n * (j + n * k)] = std::uint32_t(c);
  }
}

std::size_t Hierarchy::voxel_index(int i, int j, int k) const {
  const std::size_t n = std::size_t(index_size());
  return std::size_t(i) + n * (std::size_t(j) + n * std::size_t(k));
}

int Hierarchy::cell_at(Vec3 u) const {
  if (!bounds_.contains(u)) return -1;
  const int n = index_size();
  std::size_t v = 0, stride = 1;
  for (int a = 0; a < 3; ++a) {
    const int i = std::clamp(int(std::floor((u[a] - bounds_.lo[a]) / voxel_[a])), 0, n - 1);
    v += stride * std::size_t(i);
    stride *= std::size_t(n);
  }
  return int(index_[v]);
}

double Hierarchy::evaluate(Vec3 u) const {
  const int c = cell_at(u);
  if (c < 0) return 0;
  double sum = 0;
  for (std::uint32_t j : cell_functions(std::size_t(c)))
    if (supports_[j].contains(u)) sum += functions_[j].value(u, axes_[j]);
  return sum;
}

void Hierarchy::evaluate(std::span<const Vec3> unit, std::span<double> out) const {
  if (out.size() != unit.size()) throw Error("Hierarchy::evaluate: output size mismatch");
  parallel_blocks(unit.size(), [&](std::size_t b0, std::size_t b1, std::size_t) {
    for (std::size_t i = b0; i < b1; ++i) out[i] = evaluate(unit[i]);
  });
}

std::vector<double> Hierarchy::evaluate_lattice(
    const std::array<std::vector<double>, 3>& axes) const {
  const int n = index_size();
  // Index voxel of each lattice coordinate, per axis, exactly as cell_at() computes it (−1
  // outside bounds()); the voxels are separable, so a point's leaf is index_[vx, vy, vz].
  std::array<std::vector<int>, 3> voxel;
  for (int a = 0; a < 3; ++a) {
    voxel[a].resize(axes[a].size());
    for (std::size_t i = 0; i < axes[a].size(); ++i) {
      const double u = axes[a][i];
      voxel[a][i] = u >= bounds_.lo[a] && u <= bounds_.hi[a]
                        ? std::clamp(int(std::floor((u - bounds_.lo[a]) / voxel_[a])), 0, n - 1)
                        : -1;
    }
  }
  const std::size_t nx = axes[0].size(), ny = axes[1].size(), nz = axes[2].size();
  const auto plane = checked_mul(nx, ny);
  const auto count = plane ? checked_mul(*plane, nz) : std::nullopt;
  if (!count)
    throw Error("lattice " + std::to_string(nx) + "×" + std::to_string(ny) + "×" +
                std::to_string(nz) + ": node count overflows 64 bits");
  std::vector<double> out(*count, 0.0);
  // Lattice index range [lo, hi) of the coordinates in [v0, v1) voxels along axis a (the voxel
  // arrays are monotone where the axes are increasing; other axes fall back to a full scan).
  auto range = [&](int a, int v0, int v1, std::size_t* lo, std::size_t* hi) {
    const auto& v = voxel[a];
    *lo = v.size(), *hi = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] >= v0 && v[i] < v1) *lo = std::min(*lo, i), *hi = i + 1;
  };
  parallel_blocks(
      cells_.size(),
      [&](std::size_t c0, std::size_t c1, std::size_t) {
        for (std::size_t c = c0; c < c1; ++c) {
          const HierarchyCell& cell = cells_[c];
          if (cell.count == 0) continue;
          std::array<std::size_t, 3> lo, hi;
          for (int a = 0; a < 3; ++a)
            range(a, cell_origin_[c][a], cell_origin_[c][a] + (n >> cell.level[a]), &lo[a], &hi[a]);
          if (lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2]) continue;
          for (std::uint32_t f : cell_functions(c)) {
            const Box3& s = supports_[f];
            for (std::size_t k = lo[2]; k < hi[2]; ++k) {
              const double z = axes[2][k];
              if (z < s.lo.z || z > s.hi.z) continue;
              for (std::size_t j = lo[1]; j < hi[1]; ++j) {
                const double y = axes[1][j];
                if (y < s.lo.y || y > s.hi.y) continue;
                for (std::size_t i = lo[0]; i < hi[0]; ++i) {
                  const double x = axes[0][i];
                  if (x < s.lo.x || x > s.hi.x) continue;
                  // The point may lie in the range of this leaf but belong to another (a
                  // non-monotone axis); only its own leaf adds to it.
                  if (index_[voxel_index(voxel[0][i], voxel[1][j], voxel[2][k])] != c) continue;
                  out[i + nx * (j + ny * k)] += functions_[f].value({x, y, z}, axes_[f]);
                }
              }
            }
          }
        }
      },
      1);
  return out;
}

}  // namespace funcvol
