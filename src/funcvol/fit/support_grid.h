// fit/support_grid: which functions' support boxes touch a region — a uniform grid of cells, each
// listing the functions registered over it. The fitter asks it for the neighbours of a new
// function, so that finding them costs the functions nearby, not all M of the step (a scan of
// every function per insertion is O(M²) per step: fine at 10³, not at 10⁵).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "funcvol/core/vec3.h"

namespace funcvol {

class SupportGrid {
 public:
  SupportGrid(const Box3& bounds, int cells_per_axis) : bounds_(bounds), n_(cells_per_axis) {
    for (int a = 0; a < 3; ++a) size_[a] = std::max(bounds.extent()[a] / n_, 1e-300);
    cells_.resize(std::size_t(n_) * n_ * n_);
  }
  void insert(std::uint32_t id, const Box3& box) {
    for_cells(box, [&](std::vector<std::uint32_t>& cell) { cell.push_back(id); });
  }
  void erase(std::uint32_t id, const Box3& box) {
    for_cells(box, [&](std::vector<std::uint32_t>& cell) {
      cell.erase(std::remove(cell.begin(), cell.end(), id), cell.end());
    });
  }
  // Every id registered over a cell that `box` touches (a superset of the boxes overlapping it),
  // ascending, without duplicates.
  std::vector<std::uint32_t> query(const Box3& box) const {
    std::vector<std::uint32_t> ids;
    const_cast<SupportGrid*>(this)->for_cells(box, [&](std::vector<std::uint32_t>& cell) {
      ids.insert(ids.end(), cell.begin(), cell.end());
    });
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
  }

 private:
  // Boxes beyond the bounds are clamped to the edge cells, for insert and query alike.
  template <class Fn>
  void for_cells(const Box3& box, Fn&& fn) {
    if (box.empty()) return;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::clamp(int(std::floor((box.lo[a] - bounds_.lo[a]) / size_[a])), 0, n_ - 1);
      hi[a] = std::clamp(int(std::floor((box.hi[a] - bounds_.lo[a]) / size_[a])), 0, n_ - 1);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i)
          fn(cells_[std::size_t(i) + std::size_t(n_) * (std::size_t(j) + std::size_t(n_) * k)]);
  }
  Box3 bounds_;
  int n_;
  double size_[3];
  std::vector<std::vector<std::uint32_t>> cells_;
};

}  // namespace funcvol
