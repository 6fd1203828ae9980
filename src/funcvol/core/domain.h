// core/domain: the map between the data's own (world) coordinates and the unit frame in which
// functions are fitted and stored: unit = ((world − origin) ⊙ axis_scale) / scale. axis_scale
// (encode --axis-scale, 1 by default) weighs axes measured in different units — longitude and
// latitude in degrees, depth in metres — so that a unit step means as much along each; then one
// scale for all axes, so that the weighted domain's aspect ratio and the ellipsoids' shapes are
// kept (paper §3: the unit domain is fitted to step 0's bounds and kept for the whole series).
// Renderers look at the *view* space, world ⊙ axis_scale: the weighted domain, where the unit
// frame is one scale and a shift away, so ray directions keep (view = world without weights).
#pragma once
#include <algorithm>

#include "funcvol/core/vec3.h"

namespace funcvol {

struct Domain {
  Vec3 origin;
  double scale = 1;
  Vec3 axis_scale{1, 1, 1};  // finite, > 0 on every axis

  bool weighted() const { return !(axis_scale == Vec3{1, 1, 1}); }
  // One axis of unit_from_world (lattices are evaluated axis by axis with the same rounding).
  double unit_axis(int a, double w) const {
    return (1.0 / scale) * ((w - origin[a]) * axis_scale[a]);
  }
  Vec3 unit_from_world(Vec3 w) const { return (1.0 / scale) * hadamard(w - origin, axis_scale); }
  Vec3 world_from_unit(Vec3 u) const {
    const Vec3 v = scale * u;
    return origin + Vec3{v.x / axis_scale.x, v.y / axis_scale.y, v.z / axis_scale.z};
  }
  Vec3 view_from_world(Vec3 w) const { return hadamard(w, axis_scale); }
  Vec3 unit_from_view(Vec3 v) const { return (1.0 / scale) * (v - hadamard(origin, axis_scale)); }
  // A world box in view space (axis_scale > 0 keeps lo below hi).
  Box3 view_box(const Box3& world) const {
    if (world.empty()) return world;
    return {view_from_world(world.lo), view_from_world(world.hi)};
  }
  // The weighted box's lowest corner at 0 and its longest side of length 1 (a degenerate box:
  // scale 1).
  static Domain fit(const Box3& world_bounds, Vec3 axis_scale = {1, 1, 1}) {
    Domain d;
    d.axis_scale = axis_scale;
    if (world_bounds.empty()) return d;
    d.origin = world_bounds.lo;
    const Vec3 e = hadamard(world_bounds.extent(), axis_scale);
    const double s = std::max({e.x, e.y, e.z});
    d.scale = s > 0 ? s : 1.0;
    return d;
  }
};

}  // namespace funcvol
