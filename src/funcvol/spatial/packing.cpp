// The Table 2 figures of a hierarchy, among them the bytes of the paper's Fig. 6 layout: lists of
// leaf functions row by row in RECT parameter textures, and the 3D index grid pointing at them.
#include <algorithm>

#include "funcvol/spatial/hierarchy.h"

namespace funcvol {
namespace {

// The texture width actually used: T_max, or less when every list fits one shorter row.
int effective_width(const Hierarchy& h, int texture_width) {
  const std::size_t stored = h.function_ids().size();
  return int(std::clamp<std::size_t>(stored, 1, std::size_t(std::max(texture_width, 1))));
}

// Rows the lists take. A list moves to the next row when it would cross the row's end (paper
// §4.2); a list longer than a row starts a row and wraps.
int texture_rows(const Hierarchy& h, int width) {
  const std::uint64_t w = std::uint64_t(width);
  std::uint64_t x = 0, y = 0;
  for (const HierarchyCell& cell : h.cells()) {
    const std::uint64_t c = cell.count;
    if (c > 0 && c <= w && x + c > w) x = 0, ++y;
    if (c > w && x > 0) x = 0, ++y;
    const std::uint64_t end = y * w + x + c;
    y = end / w, x = end % w;
  }
  return int(std::max<std::uint64_t>(1, y + (x > 0 ? 1 : 0)));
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

HierarchyStats Hierarchy::stats(int texture_width) const {
  HierarchyStats s;
  for (const Box3& b : supports_) s.functions += b.empty() ? 0 : 1;
  s.cells = cells_.size();
  s.functions_stored = ids_.size();
  for (const HierarchyCell& c : cells_)
    s.max_per_cell = std::max<std::uint64_t>(s.max_per_cell, c.count);
  s.depth = depth_;
  s.mean_per_cell = s.cells ? double(s.functions_stored) / double(s.cells) : 0;
  const int width = effective_width(*this, texture_width);
  s.texture_bytes =
      packed_bytes(width, texture_rows(*this, width), index_size(), any_rotated(*this));
  return s;
}

}  // namespace funcvol
