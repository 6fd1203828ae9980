// Paper Fig. 6: lists of leaf functions laid out row by row in RECT parameter textures, and the
// 3D index grid pointing at them; plus the Table 2 figures that depend on that layout.
#include <algorithm>

#include "funcvol/spatial/hierarchy.h"

namespace funcvol {
namespace {

struct ListStart {
  std::uint32_t x = 0, y = 0;
};

// The texture width actually used: T_max, or less when every list fits one shorter row.
int effective_width(const Hierarchy& h, int texture_width) {
  const std::size_t stored = h.function_ids().size();
  return int(std::clamp<std::size_t>(stored, 1, std::size_t(std::max(texture_width, 1))));
}

// Start of each leaf's list and the number of rows used. A list moves to the next row when it
// would cross the row's end (paper §4.2); a list longer than a row starts a row and wraps.
std::vector<ListStart> layout(const Hierarchy& h, int width, int* rows) {
  const std::uint64_t w = std::uint64_t(width);
  std::vector<ListStart> starts;
  starts.reserve(h.cells().size());
  std::uint64_t x = 0, y = 0;
  for (const HierarchyCell& cell : h.cells()) {
    const std::uint64_t c = cell.count;
    if (c > 0 && c <= w && x + c > w) x = 0, ++y;
    if (c > w && x > 0) x = 0, ++y;
    starts.push_back({std::uint32_t(x), std::uint32_t(y)});
    const std::uint64_t end = y * w + x + c;
    y = end / w, x = end % w;
  }
  *rows = int(std::max<std::uint64_t>(1, y + (x > 0 ? 1 : 0)));
  return starts;
}

// Two parameter textures (7 parameters), three when a function is rotated (its quaternion).
std::uint64_t packed_bytes(int width, int rows, int index_size, bool oriented) {
  const std::uint64_t n = std::uint64_t(index_size);
  return (oriented ? 3 : 2) * std::uint64_t(width) * std::uint64_t(rows) * 16 + n * n * n * 16;
}

bool any_rotated(const Hierarchy& h) {
  for (const Gaussian& g : h.functions())
    if (!g.axis_aligned()) return true;
  return false;
}

}  // namespace

std::uint64_t PackedHierarchy::bytes() const {
  return packed_bytes(texture_width, texture_rows, index_size, !texels_c.empty());
}

PackedHierarchy pack(const Hierarchy& h, int texture_width) {
  PackedHierarchy p;
  p.bounds = h.bounds();
  p.index_size = h.index_size();
  p.texture_width = effective_width(h, texture_width);
  const std::vector<ListStart> starts = layout(h, p.texture_width, &p.texture_rows);
  const std::size_t texels = std::size_t(p.texture_width) * std::size_t(p.texture_rows);
  p.texels_a.assign(texels, {0, 0, 0, 0});
  p.texels_b.assign(texels, {0, 0, 0, 0});
  const bool oriented = any_rotated(h);
  if (oriented) p.texels_c.assign(texels, {0, 0, 0, 0});
  for (std::size_t c = 0; c < h.cells().size(); ++c) {
    const std::size_t base = std::size_t(starts[c].y) * p.texture_width + starts[c].x;
    const auto ids = h.cell_functions(c);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const Gaussian& g = h.functions()[ids[i]];
      p.texels_a[base + i] = {g.weight, g.center.x, g.center.y, g.center.z};
      p.texels_b[base + i] = {g.sigma.x, g.sigma.y, g.sigma.z, 0};
      if (oriented) p.texels_c[base + i] = {g.rotation.w, g.rotation.x, g.rotation.y, g.rotation.z};
    }
  }
  const auto grid = h.index_grid();
  p.index.resize(grid.size());
  for (std::size_t v = 0; v < grid.size(); ++v) {
    const std::uint32_t c = grid[v];
    p.index[v] = {starts[c].x, starts[c].y, h.cells()[c].count, c};
  }
  return p;
}

HierarchyStats Hierarchy::stats(int texture_width) const {
  HierarchyStats s;
  for (const Box3& b : supports_) s.functions += b.empty() ? 0 : 1;
  s.cells = cells_.size();
  s.functions_stored = ids_.size();
  for (const HierarchyCell& c : cells_) s.max_per_cell = std::max<std::uint64_t>(s.max_per_cell, c.count);
  s.depth = depth_;
  s.mean_per_cell = s.cells ? double(s.functions_stored) / double(s.cells) : 0;
  const int width = effective_width(*this, texture_width);
  int rows = 0;
  layout(*this, width, &rows);
  s.texture_bytes = packed_bytes(width, rows, index_size(), any_rotated(*this));
  return s;
}

}  // namespace funcvol
