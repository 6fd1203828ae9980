// Ray casting (paper §4; Hadwiger et al.'s front-to-back GPU ray caster [11]): samples at
// t = k·Δ along each ray, Δ = box diagonal / S, so neighbouring rays sample on concentric shells
// and a skip never shifts the lattice (skipping changes no pixel).
#include <cmath>

#include "funcvol/render/cpu/compositing.h"

namespace funcvol::cpu_detail {

namespace {

// Parameter where the ray leaves the block of 2^m index voxels per side holding voxel cell c
// (a DDA step over a min-mip, as pbrt-v4 walks its majorant grid).
float block_exit(const RenderField::Sampler& field, std::array<int, 3> c, int m, const float o[3],
                 const float d[3]) {
  float t = HUGE_VALF;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) continue;
    const int first = (c[std::size_t(a)] >> m) << m;
    const float face = field.voxel_face(a, d[a] > 0 ? first + (1 << m) : first);
    t = std::min(t, (face - o[a]) / d[a]);
  }
  return t;
}

}  // namespace

void raycast_rows(const Frame& frame, int y0, int y1, Image& image, BlockStats& stats) {
  const RenderField& field = frame.field;
  const RenderField::Sampler sampler(field);
  const Shading& shading = frame.shading;
  const int samples = frame.options.samples;
  const double step = frame.diagonal / samples;
  const float stop = float(frame.options.termination_opacity);
  const bool hierarchical = field.is_hierarchical();
  std::uint64_t tests = 0, evaluated = 0, skipped = 0, culled = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < image.width; ++x) {
      Ray ray = frame.rays(x, y);
      ray.origin = field.frame().unit_from_view(ray.origin);  // one scale: directions keep
      const auto hit = intersect(ray, field.domain());
      Accumulator acc;
      if (hit) {
        ++stats.rays;
        const float o[3] = {float(ray.origin.x), float(ray.origin.y), float(ray.origin.z)};
        const float d[3] = {float(ray.direction.x), float(ray.direction.y), float(ray.direction.z)};
        const double j = frame.options.jitter ? double(ray_jitter(x, y)) : 0.0;
        const long k_end = floor_long(hit->t_far / step - j);
        for (long k = ceil_long(hit->t_near / step - j); k <= k_end; ++k) {
          const float t = float((double(k) + j) * step);
          const float px = o[0] + t * d[0], py = o[1] + t * d[1], pz = o[2] + t * d[2];
          std::array<int, 3> cell{};
          int voxel = 0;
          if (hierarchical) {
            cell = sampler.voxel_cell(px, py, pz);
            voxel = sampler.voxel_index(cell);
            if (frame.empty.clear(voxel)) {
              // Every value in this voxel — or in the largest clear block around it — is
              // transparent: go on at the first sample beyond it.
              const float exit = block_exit(sampler, cell, frame.empty.block_level(voxel), o, d);
              const long next = std::max(k + 1, ceil_long(double(exit) / step - j));
              skipped += std::uint64_t(std::min(next, k_end + 1) - k);
              k = next - 1;
              continue;
            }
          }
          float value;
          const SampleResult r = sample_value(sampler, shading, frame.empty, hierarchical, voxel,
                                              px, py, pz, value, tests);
          if (r != SampleResult::Value) {
            ++(r == SampleResult::Culled ? culled : skipped);
            continue;
          }
          ++evaluated;
          acc.add_fixed(shading, value);
          if (acc.a >= stop) {
            ++stats.terminated;
            break;
          }
        }
      }
      image.at(x, y) = acc.over(frame.scene.background);
    }
  stats.support_tests += tests;
  stats.samples += evaluated;
  stats.skipped += skipped;
  stats.culled += culled;
}

}  // namespace funcvol::cpu_detail
