#include "funcvol/render/slice_polygon.h"

#include <algorithm>
#include <cmath>

#include "funcvol/render/ray.h"

namespace funcvol {

std::vector<Vec3> slice_polygon(const Box3& box, Vec3 eye, Vec3 forward, Vec3 right, Vec3 up,
                                double depth) {
  std::vector<Vec3> points;
  if (box.empty()) return points;
  Vec3 corner[8];
  double side[8];  // signed distance of each corner from the plane
  for (int c = 0; c < 8; ++c) {
    corner[c] = {c & 1 ? box.hi.x : box.lo.x, c & 2 ? box.hi.y : box.lo.y,
                 c & 4 ? box.hi.z : box.lo.z};
    side[c] = dot(corner[c] - eye, forward) - depth;
  }
  // The 12 edges join corners that differ in one bit; each edge the plane crosses (or touches)
  // gives a vertex.
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1) {
      const int b = a | bit;
      if (b == a) continue;
      const double sa = side[a], sb = side[b];
      if (sa == 0) points.push_back(corner[a]);
      if (sb == 0) points.push_back(corner[b]);
      if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0))
        points.push_back(corner[a] + (sa / (sa - sb)) * (corner[b] - corner[a]));
    }
  if (points.size() < 3) return {};
  // Order around the centroid by angle in the plane's (right, up) coordinates, then drop
  // repeats (a corner on the plane is found by each of its three edges).
  Vec3 centre{0, 0, 0};
  for (const Vec3& p : points) centre = centre + p;
  centre = (1.0 / double(points.size())) * centre;
  auto angle = [&](const Vec3& p) {
    return std::atan2(dot(p - centre, up), dot(p - centre, right));
  };
  std::sort(points.begin(), points.end(),
            [&](const Vec3& p, const Vec3& q) { return angle(p) < angle(q); });
  const double tolerance = 1e-12 * (1 + length(box.extent()));
  std::vector<Vec3> polygon;
  for (const Vec3& p : points)
    if (polygon.empty() || length(p - polygon.back()) > tolerance) polygon.push_back(p);
  while (polygon.size() > 1 && length(polygon.front() - polygon.back()) <= tolerance)
    polygon.pop_back();
  if (polygon.size() < 3) return {};
  return polygon;
}

}  // namespace funcvol
