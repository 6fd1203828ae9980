// core/domain: the map between the data's own (world) coordinates and the unit frame in which
// functions are fitted and stored: unit = (world − origin) / scale, one scale for all axes, so
// that the domain's aspect ratio and the ellipsoids' shapes are kept (paper §3: the unit domain
// is fitted to step 0's bounds and kept for the whole series).
#pragma once
#include <algorithm>

#include "funcvol/core/vec3.h"

namespace funcvol {

struct Domain {
  Vec3 origin;
  double scale = 1;

  Vec3 unit_from_world(Vec3 w) const { return (1.0 / scale) * (w - origin); }
  Vec3 world_from_unit(Vec3 u) const { return origin + scale * u; }
  // The box's lowest corner at 0 and its longest side of length 1 (a degenerate box: scale 1).
  static Domain fit(const Box3& world_bounds) {
    Domain d;
    if (world_bounds.empty()) return d;
    d.origin = world_bounds.lo;
    const Vec3 e = world_bounds.extent();
    const double s = std::max({e.x, e.y, e.z});
    d.scale = s > 0 ? s : 1.0;
    return d;
  }
};

}  // namespace funcvol
