// Ray casting (paper §4; Hadwiger et al.'s front-to-back GPU ray caster [11]): samples at
// t = k·Δ along each ray, Δ = box diagonal / S, so neighbouring rays sample on concentric shells
// and a skip never shifts the lattice (skipping changes no pixel).
#include <cmath>

#include "funcvol/render/cpu/compositing.h"

namespace funcvol::cpu_detail {

namespace {

// Parameter where the ray leaves index voxel cell c (the pbrt-style DDA step, one voxel at a time).
float voxel_exit(const RenderField& field, std::array<int, 3> c, const float o[3], const float d[3]) {
  float t = HUGE_VALF;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) continue;
    const float face = field.voxel_lo(a, d[a] > 0 ? c[std::size_t(a)] + 1 : c[std::size_t(a)]);
    t = std::min(t, (face - o[a]) / d[a]);
  }
  return t;
}

}  // namespace

void raycast_rows(const Frame& frame, int y0, int y1, Image& image, BlockStats& stats) {
  const RenderField& field = frame.field;
  const Shading& shading = frame.shading;
  const int samples = frame.options.samples;
  const double step = frame.diagonal / samples;
  // Each sample stands for one step: kReferenceSamples/S reference steps (transfer_function.h).
  const float ratio = float(double(kReferenceSamples) / samples);
  const float stop = float(frame.options.termination_opacity);
  const bool hierarchical = field.is_hierarchical();
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < image.width; ++x) {
      Ray ray = frame.rays(x, y);
      ray.origin = field.frame().unit_from_world(ray.origin);  // one scale: directions keep
      const auto hit = intersect(ray, field.domain());
      Accumulator acc;
      if (hit) {
        ++stats.rays;
        const float o[3] = {float(ray.origin.x), float(ray.origin.y), float(ray.origin.z)};
        const float d[3] = {float(ray.direction.x), float(ray.direction.y), float(ray.direction.z)};
        const long k_end = long(std::floor(hit->t_far / step));
        for (long k = long(std::ceil(hit->t_near / step)); k <= k_end;) {
          const float t = float(double(k) * step);
          const float px = o[0] + t * d[0], py = o[1] + t * d[1], pz = o[2] + t * d[2];
          float value;
          if (hierarchical) {
            const auto cell = field.voxel_cell(px, py, pz);
            const int voxel = field.voxel_index(cell);
            if (shading.clear(voxel)) {
              // Every value in this voxel is transparent: go on at the first sample beyond it.
              const long next = std::max(k + 1, long(std::ceil(double(voxel_exit(field, cell, o, d)) / step)));
              stats.skipped += std::uint64_t(std::min(next, k_end + 1) - k);
              k = next;
              continue;
            }
            value = field.value_in_voxel(voxel, px, py, pz, &stats.support_tests);
          } else {
            value = field.value(px, py, pz, &stats.support_tests);
          }
          ++stats.samples;
          acc.add(shading, value, ratio);
          if (acc.a >= stop) {
            ++stats.terminated;
            break;
          }
          ++k;
        }
      }
      image.at(x, y) = acc.over(frame.scene.background);
    }
}

}  // namespace funcvol::cpu_detail
