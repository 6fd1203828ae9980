// codec/axis_spacing: how far apart the samples of a step lie along each axis of the unit frame,
// to warn before an encode whose axes are in different units (longitude and latitude in
// degrees, depth in metres). There a Gaussian as wide as the spacing along one axis is a
// fraction of a sample long along another, and the fit needs about one function per point
// (an ocean atlas: 190,214 functions for 186,582 points; with depth × 0.1, 581).
// Per axis: the grid's spacing, or, for points, the median gap between their distinct
// coordinates when they lie on few planes along that axis (layered meshes: ocean levels, sigma
// layers, extruded meshes); unknown where nearly every point has its own coordinate (a
// scattered cloud), where no spacing can be named. Points are sampled (at most 2^18, fixed
// seed), so the cost does not grow with N beyond one pass.
#pragma once
#include <array>
#include <optional>
#include <string>

#include "funcvol/core/domain.h"
#include "funcvol/data/samples.h"

namespace funcvol {

struct AxisSpacing {
  std::array<std::optional<double>, 3> unit;  // spacing along x, y, z in unit coordinates

  // The largest ratio between two known spacings; 1 with fewer than two.
  double anisotropy() const;
  // The axis weights (times `current`) that make the known spacings equal to the finest,
  // to two significant digits; 1 on unknown axes.
  Vec3 equalising_scale(Vec3 current) const;
  // One line for a warning when anisotropy() > limit, else empty: the spacings, the ratio and
  // the --axis-scale that evens them.
  std::string warning(double limit = 10) const;
};

AxisSpacing axis_spacing(const PointSet& points, const Domain& domain);

}  // namespace funcvol
