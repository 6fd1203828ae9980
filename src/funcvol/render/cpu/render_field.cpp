#include "funcvol/render/cpu/render_field.h"

#include <algorithm>
#include <cmath>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/spatial/hierarchy.h"

namespace funcvol {

namespace {

// v rounded to a float on the side of `towards` (the box's other face): rounding a support box
// to float must not make it larger.
float inward(double v, double towards) {
  float f = float(v);
  if (towards > v && double(f) < v) f = std::nextafter(f, HUGE_VALF);
  if (towards < v && double(f) > v) f = std::nextafter(f, -HUGE_VALF);
  return f;
}

}  // namespace

PackedGaussian PackedGaussian::pack(const Gaussian& g, double scale, double cutoff) {
  PackedGaussian p;
  p.cx = g.center.x;
  p.cy = g.center.y;
  p.cz = g.center.z;
  p.weight = float(scale * double(g.weight));
  p.kx = float(0.5 / (double(g.sigma.x) * g.sigma.x));
  p.ky = float(0.5 / (double(g.sigma.y) * g.sigma.y));
  p.kz = float(0.5 / (double(g.sigma.z) * g.sigma.z));
  const Box3 s = g.support(cutoff);
  if (s.empty()) {
    p.lox = p.loy = p.loz = 1;  // lo > hi: value() is 0 everywhere
    p.hix = p.hiy = p.hiz = 0;
    return p;
  }
  p.lox = inward(s.lo.x, s.hi.x);
  p.loy = inward(s.lo.y, s.hi.y);
  p.loz = inward(s.lo.z, s.hi.z);
  p.hix = inward(s.hi.x, s.lo.x);
  p.hiy = inward(s.hi.y, s.lo.y);
  p.hiz = inward(s.hi.z, s.lo.z);
  return p;
}

RenderField RenderField::global(std::span<const Gaussian> functions, FieldSetup setup) {
  if (setup.box.empty()) throw Error("render: the data box is empty");
  RenderField f;
  f.frame_ = setup.frame;
  f.domain_ = setup.box;
  f.base_ = std::move(setup.base);
  f.function_count_ = functions.size();
  f.packed_.reserve(functions.size());
  for (const Gaussian& g : functions)
    f.packed_.push_back(PackedGaussian::pack(g, setup.scale, setup.cutoff));
  return f;
}

RenderField RenderField::hierarchical(const Hierarchy& hierarchy, FieldSetup setup) {
  if (setup.box.empty()) throw Error("render: the data box is empty");
  RenderField f;
  f.frame_ = setup.frame;
  f.domain_ = setup.box;
  f.base_ = std::move(setup.base);
  f.hierarchical_ = true;
  f.function_count_ = hierarchy.functions().size();
  const double cutoff = hierarchy.options().cutoff;
  const double scale = setup.scale;
  // Paper Fig. 6: each leaf's list laid out consecutively, addressed by (first, count).
  const auto functions = hierarchy.functions();
  const auto ids = hierarchy.function_ids();
  f.packed_.reserve(ids.size());
  for (std::uint32_t id : ids) f.packed_.push_back(PackedGaussian::pack(functions[id], scale, cutoff));
  for (const HierarchyCell& c : hierarchy.cells()) f.leaf_.push_back({c.first, c.count});
  f.n_ = hierarchy.index_size();
  f.index_bounds_ = hierarchy.bounds();
  for (int a = 0; a < 3; ++a) {
    const double e = f.index_bounds_.extent()[a];
    f.lo_[a] = float(f.index_bounds_.lo[a]);
    f.voxel_[a] = float(e / f.n_);
    f.inv_voxel_[a] = e > 0 ? float(f.n_ / e) : 0.0f;
  }
  const auto index = hierarchy.index_grid();
  f.leaf_of_voxel_.assign(index.begin(), index.end());
  f.index_voxels(cutoff * std::abs(scale));
  return f;
}

const ValueGrid& RenderField::Sampler::empty_grid() {
  static const ValueGrid grid{{2, 2, 2}, {}, {1, 1, 1}, std::vector<float>(8, 0.0f)};
  return grid;
}

namespace {

// The largest |φ| of a packed function over a box: at the box point nearest its centre.
double peak_over(const PackedGaussian& g, const Box3& box) {
  const double c[3] = {g.cx, g.cy, g.cz}, k[3] = {g.kx, g.ky, g.kz};
  double q = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = std::max({0.0, box.lo[a] - c[a], c[a] - box.hi[a]});
    q += k[a] * d * d;
  }
  return std::abs(double(g.weight)) * std::exp(-q);
}

bool reaches(const PackedGaussian& g, const Box3& b) {
  return !(g.empty() || g.hix < b.lo.x || g.lox > b.hi.x || g.hiy < b.lo.y || g.loy > b.hi.y ||
           g.hiz < b.lo.z || g.loz > b.hi.z);
}

}  // namespace

void RenderField::index_voxels(double cutoff_value) {
  const std::size_t voxels = std::size_t(n_) * n_ * n_;
  voxel_range_.assign(voxels, {0, 0});
  function_range_.assign(voxels, {0, 0});
  voxel_first_.assign(voxels + 1, 0);
  // The voxel grown by a margin far above the rounding of a sample's voxel lookup: a function
  // that does not reach it is exactly 0 at every sample the lookup puts in the voxel.
  auto grown_box = [&](std::size_t v) {
    const std::array<int, 3> c{int(v % n_), int(v / n_ % n_), int(v / (std::size_t(n_) * n_))};
    Box3 box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = index_bounds_.lo[a] + c[a] * double(voxel_[a]) - 1e-4 * voxel_[a];
      box.hi[a] = index_bounds_.lo[a] + (c[a] + 1) * double(voxel_[a]) + 1e-4 * voxel_[a];
    }
    return box;
  };
  // Pass 1: bounds, and how many of its leaf's functions reach each voxel.
  parallel_blocks(voxels, [&](std::size_t v0, std::size_t v1, std::size_t) {
    for (std::size_t v = v0; v < v1; ++v) {
      const Box3 box = grown_box(v);
      double lo = base_.offset, hi = base_.offset;
      if (base_.grid) {
        const auto r = base_.grid->range(box);
        lo = r[0];
        hi = r[1];
      }
      // Each function lies between 0 and its peak over the voxel (0 where truncated).
      double negative = 0, positive = 0;
      std::uint32_t reaching = 0;
      const auto l = leaf_[leaf_of_voxel_[v]];
      for (std::uint32_t i = l[0]; i < l[0] + l[1]; ++i) {
        if (!reaches(packed_[i], box)) continue;
        (packed_[i].weight < 0 ? negative : positive) +=
            std::copysign(peak_over(packed_[i], box), double(packed_[i].weight));
        ++reaching;
      }
      voxel_first_[v + 1] = reaching;
      // Pad for float rounding of the samples and sums (the functions' and the cache's), and
      // for a function whose float support a sample just outside the voxel's box would reach.
      const double pad = 1e-5 * (std::abs(lo) + std::abs(hi) + positive - negative) + 4 * cutoff_value;
      function_range_[v] = {float(negative - pad), float(positive + pad)};
      voxel_range_[v] = {float(lo + negative - pad), float(hi + positive + pad)};
    }
  });
  for (std::size_t v = 0; v < voxels; ++v) voxel_first_[v + 1] += voxel_first_[v];
  // Pass 2: each voxel's list, in its leaf's order (so its sum is the leaf's sum, term by term).
  voxel_functions_.resize(voxel_first_.back());
  parallel_blocks(voxels, [&](std::size_t v0, std::size_t v1, std::size_t) {
    for (std::size_t v = v0; v < v1; ++v) {
      const Box3 box = grown_box(v);
      std::uint32_t out = voxel_first_[v];
      const auto l = leaf_[leaf_of_voxel_[v]];
      for (std::uint32_t i = l[0]; i < l[0] + l[1]; ++i)
        if (reaches(packed_[i], box)) voxel_functions_[out++] = i;
    }
  });
}

}  // namespace funcvol
