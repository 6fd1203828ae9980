// render/value_grid: a scalar field pre-sampled on a regular grid in the unit frame, read
// back by trilinear interpolation — what stands for the paper's "render to 3D texture"
// (§4.3) that holds f(t − 1) for P-frame rendering. Nodes at origin + (i, j, k)·spacing, x fastest;
// points outside the grid take the value at the nearest face (a texture's clamp-to-edge).
#pragma once
#include <array>
#include <vector>

#include "funcvol/core/size_limits.h"
#include "funcvol/core/vec3.h"

namespace funcvol {

struct ValueGrid {
  std::array<int, 3> dims{0, 0, 0};  // ≥ 2 along each axis
  Vec3 origin;                       // unit coordinates of node (0, 0, 0)
  Vec3 spacing{1, 1, 1};
  std::vector<float> values;  // dims[0]·dims[1]·dims[2]

  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims[0]) * (std::size_t(j) + std::size_t(dims[1]) * k);
  }
  // Throws Error when the node count overflows 64 bits (dims read from a file).
  std::size_t size() const { return grid_node_count(dims, "value grid"); }
  Vec3 position(int i, int j, int k) const {
    return {origin.x + i * spacing.x, origin.y + j * spacing.y, origin.z + k * spacing.z};
  }

  // Trilinear interpolation with everything the inner loop needs copied out of the grid, so a
  // render loop keeps it in registers (inline; the grid must outlive it).
  class Sampler {
   public:
    explicit Sampler(const ValueGrid& g) : values_(g.values.data()) {
      for (int a = 0; a < 3; ++a) {
        origin_[a] = float(g.origin[a]);
        inverse_[a] = float(1.0 / g.spacing[a]);
        top_[a] = float(g.dims[a] - 1);
        last_cell_[a] = g.dims[a] - 2;
      }
      sy_ = std::size_t(g.dims[0]);
      sz_ = sy_ * std::size_t(g.dims[1]);
    }
    float operator()(float x, float y, float z) const {
      float f[3];
      int c[3];
      const float p[3] = {x, y, z};
      for (int a = 0; a < 3; ++a) {
        float u = (p[a] - origin_[a]) * inverse_[a];
        u = u > 0 ? (u < top_[a] ? u : top_[a]) : 0;  // clamp to edge (NaN → 0)
        c[a] = int(u);
        if (c[a] > last_cell_[a]) c[a] = last_cell_[a];
        f[a] = u - float(c[a]);
      }
      const float* v =
          values_ + (std::size_t(c[0]) + sy_ * std::size_t(c[1]) + sz_ * std::size_t(c[2]));
      const std::size_t sy = sy_, sz = sz_;
      const float x00 = v[0] + f[0] * (v[1] - v[0]);
      const float x10 = v[sy] + f[0] * (v[sy + 1] - v[sy]);
      const float x01 = v[sz] + f[0] * (v[sz + 1] - v[sz]);
      const float x11 = v[sz + sy] + f[0] * (v[sz + sy + 1] - v[sz + sy]);
      const float y0 = x00 + f[1] * (x10 - x00), y1 = x01 + f[1] * (x11 - x01);
      return y0 + f[2] * (y1 - y0);
    }

   private:
    const float* values_;
    float origin_[3], inverse_[3], top_[3];
    int last_cell_[3];
    std::size_t sy_ = 1, sz_ = 1;
  };

  // Trilinear interpolation at a unit point.
  float sample(float x, float y, float z) const { return Sampler(*this)(x, y, z); }

  // [min, max] of the nodes whose cells overlap `box`: every trilinear sample inside the box lies
  // in it (up to float rounding, which callers pad for).
  std::array<float, 2> range(const Box3& box) const;
};

}  // namespace funcvol
