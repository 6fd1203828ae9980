#include "funcvol/codec/sequence.h"

#include <algorithm>
#include <cmath>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/spatial/function_grid.h"

namespace funcvol {

const char* to_string(Normalize n) { return n == Normalize::Max ? "max" : "range"; }
const char* to_string(Norm n) { return n == Norm::H1 ? "h1" : "l2"; }

Domain Domain::fit(const Box3& world_bounds) {
  Domain d;
  if (world_bounds.empty()) return d;
  d.origin = world_bounds.lo;
  Vec3 e = world_bounds.extent();
  double s = std::max({e.x, e.y, e.z});
  d.scale = s > 0 ? s : 1.0;
  return d;
}

std::size_t Sequence::iframe_of(std::size_t t) const {
  if (t >= frames.size())
    throw Error("step " + std::to_string(t) + " out of range: the file has " +
                std::to_string(frames.size()) + " steps (0.." +
                std::to_string(frames.empty() ? 0 : frames.size() - 1) + ")");
  std::size_t i = t;
  while (i > 0 && frames[i].type == FrameType::P) --i;
  return i;
}

std::vector<Gaussian> Sequence::functions_for(std::size_t t) const {
  std::vector<Gaussian> all;
  for (std::size_t i = iframe_of(t); i <= t; ++i)
    all.insert(all.end(), frames[i].functions.begin(), frames[i].functions.end());
  return all;
}

std::uint64_t Sequence::total_functions() const {
  std::uint64_t n = 0;
  for (const Frame& f : frames) n += f.functions.size();
  return n;
}

double Sequence::evaluate(std::size_t t, Vec3 world) const {
  const Frame& base = frames[iframe_of(t)];
  auto functions = functions_for(t);
  return base.offset + base.scale * evaluate_sum(functions, info.domain.unit_from_world(world),
                                                 info.settings.cutoff);
}

std::vector<double> decode_points(std::span<const Gaussian> functions, double offset, double scale,
                                  const Domain& domain, double cutoff,
                                  std::span<const Vec3f> world) {
  const FunctionGrid grid(functions, cutoff);
  std::vector<double> out(world.size());
  parallel_blocks(world.size(), [&](std::size_t b0, std::size_t b1, std::size_t) {
    for (std::size_t i = b0; i < b1; ++i)
      out[i] = offset + scale * grid.evaluate(domain.unit_from_world(to_double(world[i])));
  });
  return out;
}

std::vector<double> Sequence::evaluate(std::size_t t, std::span<const Vec3f> world) const {
  const Frame& base = frames[iframe_of(t)];
  return decode_points(functions_for(t), base.offset, base.scale, info.domain,
                       info.settings.cutoff, world);
}

std::vector<double> Sequence::evaluate_grid(std::size_t t, const Grid& grid) const {
  const Frame& base = frames[iframe_of(t)];
  const auto functions = functions_for(t);
  const std::size_t nx = grid.dims[0], ny = grid.dims[1], nz = grid.dims[2];
  std::vector<double> sum(grid.point_count(), 0.0);
  // Splat each function over the grid points inside its support; z-slabs in parallel so that
  // every point accumulates its functions in the same order whatever the thread count.
  struct Range { int lo[3], hi[3]; };
  std::vector<Range> ranges(functions.size());
  for (std::size_t j = 0; j < functions.size(); ++j) {
    Box3 s = functions[j].support(info.settings.cutoff);
    Range& r = ranges[j];
    for (int a = 0; a < 3; ++a) {
      if (s.empty()) { r.lo[a] = 1; r.hi[a] = 0; continue; }
      double lo = info.domain.world_from_unit(s.lo)[a], hi = info.domain.world_from_unit(s.hi)[a];
      double o = grid.origin[a], h = grid.spacing[a];
      r.lo[a] = std::max(0, int(std::ceil((lo - o) / h)));
      r.hi[a] = std::min(grid.dims[a] - 1, int(std::floor((hi - o) / h)));
    }
  }
  parallel_blocks(nz, [&](std::size_t k0, std::size_t k1, std::size_t) {
    for (std::size_t j = 0; j < functions.size(); ++j) {
      const Range& r = ranges[j];
      const Box3 support = functions[j].support(info.settings.cutoff);
      for (int k = std::max<int>(r.lo[2], int(k0)); k <= std::min<int>(r.hi[2], int(k1) - 1); ++k)
        for (int jj = r.lo[1]; jj <= r.hi[1]; ++jj)
          for (int i = r.lo[0]; i <= r.hi[0]; ++i) {
            Vec3 u = info.domain.unit_from_world(grid.position(i, jj, k));
            if (!support.contains(u)) continue;  // round-off at the support's faces
            sum[i + nx * (jj + ny * std::size_t(k))] += functions[j].value(u);
          }
    }
  }, 1);
  std::vector<double> out(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i) out[i] = base.offset + base.scale * sum[i];
  return out;
}

}  // namespace funcvol
