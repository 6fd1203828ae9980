// fit/point_index: a uniform bucket grid over the points of one step, in unit coordinates. The
// fitter keeps its per-point arrays in bucket order, so the points of any box are a few
// contiguous ranges and a query costs O(points in the box + buckets it touches), never O(N).
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "funcvol/core/vec3.h"

namespace funcvol {

class PointIndex {
 public:
  PointIndex() = default;
  // Buckets of about `per_bucket` points on average.
  PointIndex(std::span<const Vec3f> points, double per_bucket = 8.0);

  // order()[k] is the input index of the k-th point in bucket order.
  const std::vector<std::uint32_t>& order() const { return order_; }
  std::size_t bucket_count() const { return start_.size() - 1; }
  std::size_t bucket_begin(std::size_t b) const { return start_[b]; }
  std::size_t bucket_end(std::size_t b) const { return start_[b + 1]; }
  // Typical distance between neighbouring points (grid spacing, or (volume/N)^(1/dim)).
  double spacing() const { return spacing_; }
  const Box3& bounds() const { return bounds_; }

  // Buckets overlapping a box, as inclusive index ranges per axis; false if none.
  bool bucket_range(const Box3& box, std::array<int, 3>& lo, std::array<int, 3>& hi) const;
  std::size_t bucket_id(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims_[0]) * (std::size_t(j) + std::size_t(dims_[1]) * k);
  }
  // Calls fn(bucket) for every bucket overlapping the box.
  template <class Fn>
  void for_each_bucket(const Box3& box, Fn&& fn) const {
    std::array<int, 3> lo, hi;
    if (!bucket_range(box, lo, hi)) return;
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) fn(bucket_id(i, j, k));
  }
  const std::array<int, 3>& dims() const { return dims_; }
  // One box reaching a bucket's cell: its index in the caller's list, and whether its points need
  // a test each (the box straddles the cell) or all lie inside it.
  struct Reach {
    std::uint32_t box;
    bool test;
  };
  // The boxes that reach bucket b's cell (bucket_box), in list order, into out.
  void reaching(std::size_t b, std::span<const Box3> boxes, std::vector<Reach>& out) const {
    out.clear();
    const Box3 cell = bucket_box(b);
    for (std::size_t s = 0; s < boxes.size(); ++s)
      if (boxes[s].overlaps(cell)) out.push_back({std::uint32_t(s), !boxes[s].contains(cell)});
  }
  // A box that holds every point of bucket b (its cell, grown by a margin that covers the
  // float → double difference of the positions the index was built from).
  Box3 bucket_box(std::size_t b) const {
    const std::size_t i = b % std::size_t(dims_[0]), jk = b / std::size_t(dims_[0]);
    const std::size_t c[3] = {i, jk % std::size_t(dims_[1]), jk / std::size_t(dims_[1])};
    Box3 box;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = bounds_.lo[a] + double(c[a]) * size_[a] - margin_;
      box.hi[a] = bounds_.lo[a] + double(c[a] + 1) * size_[a] + margin_;
    }
    return box;
  }
  double bucket_size(int axis) const { return size_[axis]; }

 private:
  Box3 bounds_;
  std::array<int, 3> dims_{1, 1, 1};
  std::array<double, 3> size_{1, 1, 1};
  double spacing_ = 1;
  double margin_ = 0;
  std::vector<std::uint32_t> start_;  // bucket b holds positions [start_[b], start_[b+1])
  std::vector<std::uint32_t> order_;
};

}  // namespace funcvol
