#include "funcvol/codec/sequence.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "funcvol/codec/frame_bytes.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/spatial/hierarchy.h"

namespace funcvol {

Grid proportional_grid(const Box3& world, const Domain& domain, int longest) {
  if (world.empty()) throw Error("the data's box is empty");
  const Vec3 e = world.extent();
  const Vec3 weighted = hadamard(e, domain.axis_scale);
  const double top = std::max({weighted.x, weighted.y, weighted.z});
  Grid g;
  g.origin = world.lo;
  for (int a = 0; a < 3; ++a) {
    g.dims[a] = top > 0 ? std::max(2, int(std::lround((longest - 1) * weighted[a] / top)) + 1) : 2;
    g.spacing[a] = e[a] > 0 ? e[a] / (g.dims[a] - 1) : 1.0;
  }
  return g;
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
  const QuantRules rules = quant_rules();
  for (std::size_t i = iframe_of(t); i <= t; ++i)
    all = next_list(std::move(all), frames[i], rules, "step " + std::to_string(i));
  return all;
}

QuantRules Sequence::quant_rules() const { return quant_rules_for(info.settings); }

double EncoderSettings::e_th_for(double scale) const {
  if (!(abs_error > 0)) return e_th;
  const double absolute = scale > 0 ? abs_error / scale : 0.5;
  return std::min(0.5, e_th > 0 ? std::min(e_th, absolute) : absolute);
}

std::string EncoderSettings::bound_text() const {
  const std::string relative = fmt::format("e_th {:g}", e_th);
  const std::string absolute = fmt::format("|error| ≤ {:g}", abs_error);
  if (!(abs_error > 0)) return relative;
  return e_th > 0 ? relative + " and " + absolute : absolute;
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
                                  std::span<const Vec3> world) {
  // Through the BSP tree (paper §4.1): a point costs the functions of its leaf, not all M.
  HierarchyOptions options;
  options.cutoff = cutoff;
  const Hierarchy hierarchy(functions, Box3{}, options);
  std::vector<double> out(world.size());
  parallel_blocks(world.size(), [&](std::size_t b0, std::size_t b1, std::size_t) {
    for (std::size_t i = b0; i < b1; ++i)
      out[i] = offset + scale * hierarchy.evaluate(domain.unit_from_world(world[i]));
  });
  return out;
}

std::vector<double> Sequence::evaluate(std::size_t t, std::span<const Vec3> world) const {
  const Frame& base = frames[iframe_of(t)];
  return decode_points(functions_for(t), base.offset, base.scale, info.domain, info.settings.cutoff,
                       world);
}

std::vector<double> Sequence::evaluate_grid(std::size_t t, const Grid& grid,
                                            const MemoryBudget& budget) const {
  const Frame& base = frames[iframe_of(t)];
  // The lattice sum and the result, 8 bytes each per node.
  budget.require(checked_mul(grid_node_count(grid.dims, "grid"), 16),
                 "a " + std::to_string(grid.dims[0]) + "×" + std::to_string(grid.dims[1]) + "×" +
                     std::to_string(grid.dims[2]) + " grid");
  const auto functions = functions_for(t);
  // The lattice's unit coordinates per axis, computed exactly as unit_from_world(position) is.
  std::array<std::vector<double>, 3> axes;
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < grid.dims[a]; ++i)
      axes[a].push_back(info.domain.unit_axis(a, grid.origin[a] + i * grid.spacing[a]));
  HierarchyOptions options;
  options.cutoff = info.settings.cutoff;
  const std::vector<double> sum = Hierarchy(functions, Box3{}, options).evaluate_lattice(axes);
  std::vector<double> out(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i) out[i] = base.offset + base.scale * sum[i];
  return out;
}

}  // namespace funcvol
