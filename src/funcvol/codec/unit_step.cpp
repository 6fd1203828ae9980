#include "funcvol/codec/unit_step.h"

#include "funcvol/core/parallel.h"

namespace funcvol {

UnitStep make_unit_step(const Samples& samples, const Domain& domain, const ValueScaling& norm,
                        bool with_gradients) {
  const std::size_t n = samples.size();
  const auto& world = samples.points->positions;
  UnitStep u;
  u.x.resize(n);
  u.y.resize(n);
  if (with_gradients) u.gradient.resize(n);
  // ∇ in unit coordinates of the normalised value: ∂(y/scale)/∂u_a with
  // u_a = (x_a − origin_a) · axis_scale_a / domain.scale.
  Vec3 factor;
  for (int a = 0; a < 3; ++a) factor[a] = domain.scale / (domain.axis_scale[a] * norm.scale);
  parallel_blocks(n, [&](std::size_t b0, std::size_t b1, std::size_t) {
    for (std::size_t i = b0; i < b1; ++i) {
      // The same expression as decode_points, so encoder and decoder see identical coordinates.
      u.x[i] = domain.unit_from_world(world[i]);
      u.y[i] = (double(samples.values[i]) - norm.offset) / norm.scale;
      if (with_gradients) {
        const Vec3f g = samples.gradients[i];
        u.gradient[i] = {float(g.x * factor.x), float(g.y * factor.y), float(g.z * factor.z)};
      }
    }
  });
  if (samples.points->grid) u.grid_dims = samples.points->grid->dims;
  return u;
}

}  // namespace funcvol
