#include "funcvol/fit/point_index.h"

#include <algorithm>
#include <cmath>

#include "funcvol/core/error.h"

namespace funcvol {

PointIndex::PointIndex(std::span<const Vec3f> points, double per_bucket) {
  const std::size_t n = points.size();
  if (n == 0) throw Error("point index: no points");
  if (n >= (std::size_t(1) << 32) - 1)
    throw Error("point index: more than 2^32 points in one step");
  for (const Vec3f& p : points) bounds_.expand(to_double(p));
  const Vec3 e = bounds_.extent();
  const double emax = std::max({e.x, e.y, e.z});
  // Dimension-aware spacing: a plane of points has an area, not a volume.
  double measure = 1;
  int dim = 0;
  for (int a = 0; a < 3; ++a)
    if (e[a] > 1e-9 * std::max(emax, 1e-300)) {
      measure *= e[a];
      ++dim;
    }
  spacing_ = dim == 0 ? 1.0 : std::pow(measure / double(n), 1.0 / dim);
  const double bucket_edge = spacing_ * std::pow(per_bucket, 1.0 / std::max(dim, 1));
  std::size_t total = 1;
  for (int a = 0; a < 3; ++a) {
    double cells = e[a] > 1e-9 * std::max(emax, 1e-300) ? std::floor(e[a] / bucket_edge) : 0.0;
    dims_[a] = std::clamp(int(cells) + 1, 1, 1 << 12);
    total *= std::size_t(dims_[a]);
  }
  while (total > n + 1) {  // never more buckets than points
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, dims_[a] / 2);
    total = std::size_t(dims_[0]) * dims_[1] * dims_[2];
  }
  for (int a = 0; a < 3; ++a) size_[a] = e[a] > 0 ? e[a] / dims_[a] : 1.0;
  // float positions are within 2^-24 relative of the callers' doubles; cells are computed in
  // double. 2^-20 of the largest coordinate (and of a cell) is a safe margin for bucket_box().
  double largest = 0;
  for (int a = 0; a < 3; ++a)
    largest = std::max({largest, std::abs(bounds_.lo[a]), std::abs(bounds_.hi[a]), size_[a]});
  margin_ = std::ldexp(largest, -20);

  // Counting sort of the points into buckets (stable: input order within a bucket).
  std::vector<std::uint32_t> bucket(n);
  start_.assign(total + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(int((double(points[i][a]) - bounds_.lo[a]) / size_[a]), 0, dims_[a] - 1);
    bucket[i] = std::uint32_t(bucket_id(c[0], c[1], c[2]));
    ++start_[bucket[i] + 1];
  }
  for (std::size_t b = 0; b < total; ++b) start_[b + 1] += start_[b];
  order_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[bucket[i]]++] = std::uint32_t(i);
}

bool PointIndex::bucket_range(const Box3& box, std::array<int, 3>& lo,
                              std::array<int, 3>& hi) const {
  if (box.empty()) return false;
  for (int a = 0; a < 3; ++a) {
    if (box.hi[a] + margin_ < bounds_.lo[a] || box.lo[a] - margin_ > bounds_.hi[a]) return false;
    // Grown by the margin: points were filed by their float positions, the box is in double.
    lo[a] = std::clamp(int(std::floor((box.lo[a] - margin_ - bounds_.lo[a]) / size_[a])), 0,
                       dims_[a] - 1);
    hi[a] = std::clamp(int(std::floor((box.hi[a] + margin_ - bounds_.lo[a]) / size_[a])), 0,
                       dims_[a] - 1);
  }
  return true;
}

}  // namespace funcvol
