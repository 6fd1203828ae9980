// View-aligned slicing (paper §4; Westermann and Ertl [48]): S planes perpendicular to the view
// direction, spaced evenly across the data box's depth, drawn one after another from the front.
// On a GPU each plane is a proxy polygon whose fragments sample the field and blend; here each
// plane is intersected with every pixel's ray of the block and composited, plane by plane, in
// the same order. A pixel's segment between planes grows off-axis (spacing / cos θ), so its
// opacity correction does too.
#include <cmath>
#include <vector>

#include "funcvol/render/cpu/compositing.h"

namespace funcvol::cpu_detail {

void slice_rows(const Frame& frame, int y0, int y1, Image& image, BlockStats& stats) {
  const RenderField& field = frame.field;
  const Shading& shading = frame.shading;
  const int planes = frame.options.samples;
  const float stop = float(frame.options.termination_opacity);
  const Domain& unit = field.frame();
  const Vec3 eye = unit.unit_from_view(frame.rays.eye());
  const Vec3 forward = frame.rays.basis().forward;
  // The planes span the box's depth range along the view direction.
  const Box3& box = field.domain();
  double d_min = 1e300, d_max = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p{corner & 1 ? box.hi.x : box.lo.x, corner & 2 ? box.hi.y : box.lo.y,
                 corner & 4 ? box.hi.z : box.lo.z};
    d_min = std::min(d_min, dot(p - eye, forward));
    d_max = std::max(d_max, dot(p - eye, forward));
  }
  const double spacing = (d_max - d_min) / planes;
  const double reference = frame.diagonal / kReferenceSamples;

  struct Pixel {
    float o[3], d[3];
    float inv_cos = 1, ratio = 1;
    float shift = 0;           // (j − ½)·spacing: the pixel's planes off the polygons' depths
    int first = 0, last = -1;  // planes whose intersection lies on the ray's chord in the box
    Accumulator acc;
  };
  std::vector<Pixel> pixels;
  pixels.reserve(std::size_t(y1 - y0) * image.width);
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < image.width; ++x) {
      Ray ray = frame.rays(x, y);
      ray.origin = unit.unit_from_view(ray.origin);
      Pixel p;
      for (int a = 0; a < 3; ++a) {
        p.o[a] = float(ray.origin[a]);
        p.d[a] = float(ray.direction[a]);
      }
      const double cos_theta = dot(ray.direction, forward);  // > 0 inside the field of view
      const auto hit = intersect(ray, box);
      if (hit && cos_theta > 0) {
        ++stats.rays;
        p.inv_cos = float(1 / cos_theta);
        p.ratio = float(spacing / cos_theta / reference);
        // Plane k sits at depth d_min + (k + j)·spacing, j = ½ or, with jitter, the pixel's
        // ray_jitter (against bands on thin layers, as ray casting); its point on the ray at
        // t = depth / cos θ.
        const double j = frame.options.jitter ? double(ray_jitter(x, y)) : 0.5;
        p.shift = float((j - 0.5) * spacing);
        p.first = std::max(0, int(ceil_long((hit->t_near * cos_theta - d_min) / spacing - j)));
        p.last =
            std::min(planes - 1, int(floor_long((hit->t_far * cos_theta - d_min) / spacing - j)));
      }
      pixels.push_back(p);
    }

  const bool hierarchical = field.is_hierarchical();
  const RenderField::Sampler sampler(field);
  std::uint64_t tests = 0, evaluated = 0, skipped = 0, culled = 0;
  // The pixels each plane starts to cover (a counting sort by first plane), and those it still
  // covers: a plane visits only the pixels its polygon would rasterise.
  std::vector<std::uint32_t> starts(std::size_t(planes) + 1, 0), order(pixels.size());
  for (const Pixel& p : pixels)
    if (p.first <= p.last) ++starts[std::size_t(p.first) + 1];
  for (int k = 0; k < planes; ++k) starts[std::size_t(k) + 1] += starts[std::size_t(k)];
  {
    std::vector<std::uint32_t> next(starts.begin(), starts.end() - 1);
    for (std::uint32_t i = 0; i < pixels.size(); ++i)
      if (pixels[i].first <= pixels[i].last) order[next[std::size_t(pixels[i].first)]++] = i;
  }
  std::vector<std::uint32_t> active;
  for (int k = 0; k < planes; ++k) {
    active.insert(active.end(), order.begin() + starts[std::size_t(k)],
                  order.begin() + starts[std::size_t(k) + 1]);
    const float depth = float(d_min + (k + 0.5) * spacing);
    for (std::size_t a = 0; a < active.size();) {
      Pixel& p = pixels[active[a]];
      if (k > p.last) {  // past its chord, or terminated: drop it (order among pixels is free)
        active[a] = active.back();
        active.pop_back();
        continue;
      }
      ++a;
      const float t = (depth + p.shift) * p.inv_cos;
      const float x = p.o[0] + t * p.d[0], y = p.o[1] + t * p.d[1], z = p.o[2] + t * p.d[2];
      const int voxel = hierarchical ? sampler.voxel_index(sampler.voxel_cell(x, y, z)) : 0;
      float value;
      // A fragment known to add nothing is not evaluated (the plane still visits it).
      const SampleResult r =
          sample_value(sampler, shading, frame.empty, hierarchical, voxel, x, y, z, value, tests);
      if (r != SampleResult::Value) {
        ++(r == SampleResult::Culled ? culled : skipped);
        continue;
      }
      ++evaluated;
      p.acc.add(shading, value, p.ratio);
      if (p.acc.a >= stop) {
        ++stats.terminated;
        p.last = -1;  // early ray termination: no later plane touches this pixel
      }
    }
  }
  stats.support_tests += tests;
  stats.samples += evaluated;
  stats.skipped += skipped;
  stats.culled += culled;
  std::size_t i = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < image.width; ++x)
      image.at(x, y) = pixels[i++].acc.over(frame.scene.background);
}

}  // namespace funcvol::cpu_detail
