// render/cpu/value_grid: a scalar field pre-sampled on a regular grid in the unit frame, read
// back by trilinear interpolation — the CPU's stand-in for the paper's "render to 3D texture"
// (§4.3) that holds f(t − 1) for P-frame rendering. Nodes at origin + (i, j, k)·spacing, x fastest;
// points outside the grid take the value at the nearest face (a texture's clamp-to-edge).
#pragma once
#include <array>
#include <vector>

#include "funcvol/core/vec3.h"

namespace funcvol {

struct ValueGrid {
  std::array<int, 3> dims{0, 0, 0};  // ≥ 2 along each axis
  Vec3 origin;                       // unit coordinates of node (0, 0, 0)
  Vec3 spacing{1, 1, 1};
  std::vector<float> values;         // dims[0]·dims[1]·dims[2]

  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims[0]) * (std::size_t(j) + std::size_t(dims[1]) * k);
  }
  std::size_t size() const { return std::size_t(dims[0]) * dims[1] * dims[2]; }
  Vec3 position(int i, int j, int k) const {
    return {origin.x + i * spacing.x, origin.y + j * spacing.y, origin.z + k * spacing.z};
  }

  // Trilinear interpolation at a unit point (the inner loop of P-frame rendering: inline).
  float sample(float x, float y, float z) const {
    float f[3];
    int c[3];
    const float p[3] = {x, y, z};
    for (int a = 0; a < 3; ++a) {
      float u = (p[a] - float(origin[a])) / float(spacing[a]);
      u = u < 0 ? 0 : (u > float(dims[a] - 1) ? float(dims[a] - 1) : u);
      c[a] = int(u);
      if (c[a] > dims[a] - 2) c[a] = dims[a] - 2;
      f[a] = u - float(c[a]);
    }
    const std::size_t sx = 1, sy = std::size_t(dims[0]), sz = sy * std::size_t(dims[1]);
    const float* v = &values[index(c[0], c[1], c[2])];
    const float x00 = v[0] + f[0] * (v[sx] - v[0]);
    const float x10 = v[sy] + f[0] * (v[sy + sx] - v[sy]);
    const float x01 = v[sz] + f[0] * (v[sz + sx] - v[sz]);
    const float x11 = v[sz + sy] + f[0] * (v[sz + sy + sx] - v[sz + sy]);
    const float y0 = x00 + f[1] * (x10 - x00), y1 = x01 + f[1] * (x11 - x01);
    return y0 + f[2] * (y1 - y0);
  }

  // [min, max] of the nodes whose cells overlap `box`: every trilinear sample inside the box lies
  // in it (up to float rounding, which callers pad for).
  std::array<float, 2> range(const Box3& box) const;
};

}  // namespace funcvol
