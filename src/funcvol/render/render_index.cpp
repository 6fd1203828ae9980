// RenderField::hierarchical: the paper's 3D index (§4.2, Fig. 6) as both renderers read it.
// The hierarchy's own index grid spans bounds() — the data box and every support, which an
// elongated P-frame function can stretch far beyond the data — so the renderer lays a grid of
// 2^L_max per side over the data box, where rays sample, and lists per voxel the functions
// of the hierarchy's leaves under it that reach the voxel, in function order. A sample then tests
// a handful of functions, sums them in the order of the global sum (bit-identical: what is left
// out is exactly 0 there), and the per-voxel bounds tell where the field is transparent.
#include <algorithm>
#include <cmath>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/render/render_field.h"
#include "funcvol/spatial/hierarchy.h"

namespace funcvol {

namespace {

// A lower bound of q(x) = dᵀAd, d = x − μ, over a box, for a rotated function (A not diagonal).
// q is convex, so its tangent plane at any x₀ lies below it: min_box q ≥ q(x₀) + min_box ∇q(x₀)·(x
// − x₀), and the linear minimum over a box is at a corner. x₀ comes from a few sweeps of exact
// coordinate minimisation clamped to the box, which makes the bound close to the true minimum.
double quadratic_min_over(const PackedGaussian& g, const Box3& box) {
  const double c[3] = {g.cx, g.cy, g.cz};
  const double a[3][3] = {{g.kx, 0.5 * g.kxy, 0.5 * g.kxz},
                          {0.5 * g.kxy, g.ky, 0.5 * g.kyz},
                          {0.5 * g.kxz, 0.5 * g.kyz, g.kz}};
  double d[3];
  for (int i = 0; i < 3; ++i) d[i] = std::clamp(c[i], box.lo[i], box.hi[i]) - c[i];
  for (int sweep = 0; sweep < 4; ++sweep)
    for (int i = 0; i < 3; ++i) {
      if (!(a[i][i] > 0)) continue;
      double off = 0;
      for (int j = 0; j < 3; ++j)
        if (j != i) off += a[i][j] * d[j];
      d[i] = std::clamp(-off / a[i][i], box.lo[i] - c[i], box.hi[i] - c[i]);
    }
  double q = 0, linear = 0;
  for (int i = 0; i < 3; ++i) {
    double ad = 0;
    for (int j = 0; j < 3; ++j) ad += a[i][j] * d[j];
    q += d[i] * ad;
    const double grad = 2 * ad, x0 = c[i] + d[i];
    linear += std::min(grad * (box.lo[i] - x0), grad * (box.hi[i] - x0));
  }
  // A hair lower, so that rounding keeps it a lower bound.
  return std::max(0.0, (q + linear) * (1 - 1e-9) - 1e-12);
}

// An upper bound of |φ| of a packed function over a box. Axis-aligned: exact, at the box point
// nearest its centre. Rotated: from a lower bound of the quadratic form over the box.
double peak_over(const PackedGaussian& g, const Box3& box) {
  if (g.kxy != 0 || g.kxz != 0 || g.kyz != 0)
    return std::abs(double(g.weight)) * std::exp(-quadratic_min_over(g, box));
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

RenderField RenderField::hierarchical(const Hierarchy& hierarchy, FieldSetup setup) {
  if (setup.box.empty()) throw Error("render: the data box is empty");
  RenderField f;
  f.frame_ = setup.frame;
  f.domain_ = setup.box;
  f.base_ = std::move(setup.base);
  f.hierarchical_ = true;
  f.function_count_ = hierarchy.functions().size();
  const double cutoff = hierarchy.options().cutoff;
  for (const Gaussian& g : hierarchy.functions())
    f.packed_.push_back(PackedGaussian::pack(g, setup.scale, cutoff));
  // As fine as the hierarchy may split (2^L_max), whatever depth it reached: the voxels are
  // also the unit of empty-space skipping.
  f.n_ = 1 << hierarchy.options().max_level;
  f.index_bounds_ = f.domain_;
  for (int a = 0; a < 3; ++a) {
    const double e = f.index_bounds_.extent()[a];
    f.lo_[a] = float(f.index_bounds_.lo[a]);
    f.voxel_[a] = float(e / f.n_);
    f.inv_voxel_[a] = e > 0 ? float(f.n_ / e) : 0.0f;
  }
  f.index_voxels(hierarchy, cutoff * std::abs(setup.scale));
  return f;
}

void RenderField::index_voxels(const Hierarchy& hierarchy, double cutoff_value) {
  const std::size_t voxels = std::size_t(n_) * n_ * n_;
  voxel_range_.assign(voxels, {0, 0});
  voxel_entry_.assign(voxels, {});
  const Box3 hb = hierarchy.bounds();
  const int hn = hierarchy.index_size();
  const auto index = hierarchy.index_grid();
  // Blocks of voxels in parallel, each with its own lists; joined in block order.
  const std::size_t block = 4096;
  std::vector<std::vector<std::uint32_t>> lists((voxels + block - 1) / block);
  parallel_blocks(
      voxels,
      [&](std::size_t v0, std::size_t v1, std::size_t b) {
        std::vector<std::uint32_t> leaves, ids;
        for (std::size_t v = v0; v < v1; ++v) {
          const std::array<int, 3> c{int(v % n_), int(v / n_ % n_),
                                     int(v / (std::size_t(n_) * n_))};
          // The voxel grown by a margin far above the rounding of a sample's voxel lookup: a
          // function that does not reach it is exactly 0 at every sample the lookup puts here.
          Box3 box;
          int h0[3], h1[3];
          for (int a = 0; a < 3; ++a) {
            box.lo[a] = index_bounds_.lo[a] + c[a] * double(voxel_[a]) - 1e-4 * voxel_[a];
            box.hi[a] = index_bounds_.lo[a] + (c[a] + 1) * double(voxel_[a]) + 1e-4 * voxel_[a];
            const double hv = hb.extent()[a] / hn;
            h0[a] =
                hv > 0 ? std::clamp(int(std::floor((box.lo[a] - hb.lo[a]) / hv)), 0, hn - 1) : 0;
            h1[a] =
                hv > 0 ? std::clamp(int(std::floor((box.hi[a] - hb.lo[a]) / hv)), 0, hn - 1) : 0;
          }
          // The hierarchy's leaves under the voxel, and their functions that reach it.
          leaves.clear();
          for (int k = h0[2]; k <= h1[2]; ++k)
            for (int j = h0[1]; j <= h1[1]; ++j)
              for (int i = h0[0]; i <= h1[0]; ++i) {
                const std::uint32_t leaf =
                    index[std::size_t(i) +
                          std::size_t(hn) * (std::size_t(j) + std::size_t(hn) * k)];
                if (std::find(leaves.begin(), leaves.end(), leaf) == leaves.end())
                  leaves.push_back(leaf);
              }
          ids.clear();
          for (std::uint32_t leaf : leaves)
            for (std::uint32_t id : hierarchy.cell_functions(leaf))
              if (reaches(packed_[id], box)) ids.push_back(id);
          std::sort(ids.begin(), ids.end());  // function order: the global sum's order
          ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
          lists[b].insert(lists[b].end(), ids.begin(), ids.end());
          voxel_entry_[v].count = std::uint32_t(ids.size());
          // Bounds: each function lies between 0 and its peak over the voxel (0 where truncated).
          double lo = base_.offset, hi = base_.offset, negative = 0, positive = 0;
          if (base_.grid) {
            const auto r = base_.grid->range(box);
            lo = r[0];
            hi = r[1];
          }
          for (std::uint32_t id : ids)
            (packed_[id].weight < 0 ? negative : positive) +=
                std::copysign(peak_over(packed_[id], box), double(packed_[id].weight));
          // Pad for float rounding of the samples and sums (the functions' and the cache's), and
          // for a function whose float support a sample just outside the voxel's box would reach.
          const double pad =
              1e-5 * (std::abs(lo) + std::abs(hi) + positive - negative) + 4 * cutoff_value;
          voxel_entry_[v].lo = float(negative - pad);
          voxel_entry_[v].hi = float(positive + pad);
          voxel_range_[v] = {float(lo + negative - pad), float(hi + positive + pad)};
        }
      },
      block);
  std::uint32_t total = 0;
  for (VoxelEntry& e : voxel_entry_) {
    e.first = total;
    total += e.count;
  }
  voxel_functions_.reserve(total);
  for (const auto& l : lists) voxel_functions_.insert(voxel_functions_.end(), l.begin(), l.end());
}

}  // namespace funcvol
