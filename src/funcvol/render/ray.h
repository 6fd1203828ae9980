// render/ray: the little vector algebra a renderer needs beyond core/vec3 (dot, cross, length),
// a ray, and the slab test of a ray against a box. Header only, no state; shared by the CPU
// renderer and whatever builds GL uniforms from a Camera.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "funcvol/core/vec3.h"

namespace funcvol {

constexpr double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(Vec3 a) { return std::sqrt(dot(a, a)); }
// a / |a|; the zero vector stays zero (callers validate directions before they get here).
inline Vec3 normalized(Vec3 a) {
  const double l = length(a);
  return l > 0 ? (1.0 / l) * a : a;
}

// The per-pixel start of the samples: the fraction of a step, in [0, 1), by which pixel (x, y)'s
// samples are shifted along its ray (ray casting: t = (k + jitter)·Δ; slicing: its planes at
// (k + jitter)·spacing). Without it every ray samples the same shells around the eye (or the
// same planes), which print as wood-grain bands on thin layers (a 3-D Bénard slab); with it
// they become fine noise of the same mean. A hash (lowbias32) of the pixel, the same in
// the GL shader (render/gl/shaders.cpp), so both backends sample the same points.
inline float ray_jitter(int x, int y) {
  std::uint32_t h = (std::uint32_t(x) * 0x8da6b343u) ^ (std::uint32_t(y) * 0xd8163841u);
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return float(h >> 8) * (1.0f / 16777216.0f);
}

// Points origin + t·direction, t ≥ 0; direction has unit length.
struct Ray {
  Vec3 origin;
  Vec3 direction{0, 0, 1};
  Vec3 at(double t) const { return origin + t * direction; }
};

// The parameter interval [t_near, t_far] (t_near ≥ 0) where the ray is inside the closed box,
// or nothing when it misses. Slab method; an axis-parallel ray outside a slab misses.
struct RayInterval {
  double t_near = 0, t_far = 0;
};
inline std::optional<RayInterval> intersect(const Ray& ray, const Box3& box) {
  if (box.empty()) return std::nullopt;
  double t0 = 0, t1 = 1e300;
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a], d = ray.direction[a];
    if (d == 0) {
      if (o < box.lo[a] || o > box.hi[a]) return std::nullopt;
      continue;
    }
    double ta = (box.lo[a] - o) / d, tb = (box.hi[a] - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return RayInterval{t0, t1};
}

}  // namespace funcvol
