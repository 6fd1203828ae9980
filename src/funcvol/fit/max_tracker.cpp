#include "funcvol/fit/max_tracker.h"

namespace funcvol {

MaxTracker::MaxTracker(std::size_t buckets) {
  while (leaves_ < buckets) leaves_ *= 2;
  tree_.assign(2 * leaves_, Entry{});
}

void MaxTracker::set(std::size_t bucket, Entry e) {
  std::size_t i = leaves_ + bucket;
  tree_[i] = e;
  // Once a parent comes out unchanged, so do all its ancestors: most updates stop early.
  for (i /= 2; i >= 1; i /= 2) {
    const Entry next = better(tree_[2 * i], tree_[2 * i + 1]);
    if (next.value == tree_[i].value && next.point == tree_[i].point) break;
    tree_[i] = next;
  }
}

}  // namespace funcvol
