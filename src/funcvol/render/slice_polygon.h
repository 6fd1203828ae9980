// render/slice_polygon: where a view-aligned plane {p : (p − eye)·forward = depth} cuts a box —
// the proxy polygon of paper §4.2's slicing. The GL renderer draws each plane as this polygon
// (a fan of triangles) instead of a full-viewport triangle, so fragments outside the box's
// cross-section are never shaded.
#pragma once
#include <vector>

#include "funcvol/core/vec3.h"

namespace funcvol {

// The polygon's vertices in order around it (convex, 3 to 6 of them), or none if the plane
// misses the box. forward, right and up: an orthonormal frame (right and up order the vertices).
std::vector<Vec3> slice_polygon(const Box3& box, Vec3 eye, Vec3 forward, Vec3 right, Vec3 up,
                                double depth);

}  // namespace funcvol
