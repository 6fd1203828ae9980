#include "funcvol/render/value_grid.h"

#include <algorithm>
#include <cmath>

namespace funcvol {

std::array<float, 2> ValueGrid::range(const Box3& box) const {
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    // Cells [c, c + 1] touched by the box, clamped like sample() clamps.
    const double u0 = (box.lo[a] - origin[a]) / spacing[a],
                 u1 = (box.hi[a] - origin[a]) / spacing[a];
    lo[a] = std::clamp(int(std::floor(u0)), 0, dims[a] - 2);
    hi[a] = std::clamp(int(std::floor(u1)) + 1, lo[a] + 1, dims[a] - 1);
  }
  float mn = values[index(lo[0], lo[1], lo[2])], mx = mn;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j) {
      const float* row = &values[index(0, j, k)];
      for (int i = lo[0]; i <= hi[0]; ++i) {
        mn = std::min(mn, row[i]);
        mx = std::max(mx, row[i]);
      }
    }
  return {mn, mx};
}

}  // namespace funcvol
