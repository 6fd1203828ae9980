// fit/max_tracker: the largest |residual| over all points, kept up to date per bucket. A
// tournament tree over bucket maxima gives the global argmax in O(1) and an update of one
// bucket in O(log buckets), so finding the next insertion point (paper §3.3: "at the largest
// error points") never scans all N points. Ties go to the lower point index (deterministic).
#pragma once
#include <cstdint>
#include <vector>

namespace funcvol {

class MaxTracker {
 public:
  struct Entry {
    double value = -1;  // |r|, −1 for an empty bucket
    std::uint32_t point = 0xffffffffu;
  };
  explicit MaxTracker(std::size_t buckets = 0);
  void set(std::size_t bucket, Entry e);
  Entry top() const { return tree_.empty() ? Entry{} : tree_[1]; }

 private:
  static Entry better(const Entry& a, const Entry& b) {
    if (a.value != b.value) return a.value > b.value ? a : b;
    return a.point < b.point ? a : b;
  }
  std::size_t leaves_ = 1;
  std::vector<Entry> tree_;  // 1-based heap layout, leaves at [leaves_, 2·leaves_)
};

}  // namespace funcvol
