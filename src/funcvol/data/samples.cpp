#include "funcvol/data/samples.h"

#include <cmath>

#include "funcvol/core/error.h"

namespace funcvol {

Box3 PointSet::bounds() const {
  if (grid) return grid->bounds();
  Box3 b;
  for (const Vec3& p : positions) b.expand(p);
  return b;
}

PointSet PointSet::from_grid(const Grid& grid) {
  PointSet set;
  set.grid = grid;
  set.positions.reserve(grid.point_count());
  for (int k = 0; k < grid.dims[2]; ++k)
    for (int j = 0; j < grid.dims[1]; ++j)
      for (int i = 0; i < grid.dims[0]; ++i) set.positions.push_back(grid.position(i, j, k));
  return set;
}

void Samples::validate() const {
  const std::string where = source.empty() ? std::string("input") : source;
  if (!points) throw Error(where + ": no point positions");
  if (points->size() == 0) throw Error(where + ": no points (empty input)");
  if (points->size() != values.size())
    throw Error(where + ": " + std::to_string(points->size()) + " points, expected " +
                std::to_string(points->size()) + " values, got " + std::to_string(values.size()));
  if (!gradients.empty() && gradients.size() != values.size())
    throw Error(where + ": " + std::to_string(gradients.size()) + " gradients for " +
                std::to_string(values.size()) + " values");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw Error(where + ": value " + std::to_string(i) + " is " +
                  (std::isnan(values[i]) ? "NaN" : "infinite"));
  for (std::size_t i = 0; i < points->size(); ++i) {
    const Vec3& p = points->positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error(where + ": position of point " + std::to_string(i) + " is not finite");
  }
}

}  // namespace funcvol
