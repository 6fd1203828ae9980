#include "histogram.h"

#include <algorithm>
#include <cmath>

#include "funcvol/core/error.h"

namespace funcvol::viewer {

std::vector<double> coarse_values(const Sequence& sequence, std::size_t t, int points) {
  return sequence.evaluate_grid(
      t, proportional_grid(sequence.info.world_bounds, sequence.info.domain, points));
}

std::uint32_t Histogram::max_count() const {
  return counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());
}

Histogram make_histogram(std::span<const double> values, double lo, double hi, int bins) {
  if (bins < 1 || !(hi > lo)) throw Error("histogram: needs bins ≥ 1 and lo < hi");
  Histogram h;
  h.lo = lo;
  h.hi = hi;
  h.counts.assign(std::size_t(bins), 0);
  const double per_bin = bins / (hi - lo);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    if (v < lo) {
      ++h.below;
    } else if (v > hi) {
      ++h.above;
    } else {
      ++h.counts[std::size_t(std::min(bins - 1, int((v - lo) * per_bin)))];
    }
  }
  return h;
}

}  // namespace funcvol::viewer
