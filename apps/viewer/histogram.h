// viewer/histogram: the distribution of a step's values under the transfer function editor's
// opacity curve, so the user sees where the data lies when placing control points. The step is
// evaluated on a coarse lattice (Sequence::evaluate_grid) — a few tens of thousands of points,
// not the renderer's samples — and binned over the transfer function's value range. No window.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "funcvol/codec/sequence.h"

namespace funcvol::viewer {

// Step t's values at the nodes of proportional_grid(info.world_bounds, info.domain, points).
std::vector<double> coarse_values(const Sequence& sequence, std::size_t t, int points = 32);

struct Histogram {
  double lo = 0, hi = 1;
  std::vector<std::uint32_t> counts;   // bins of equal width over [lo, hi]
  std::uint64_t below = 0, above = 0;  // values outside [lo, hi]
  std::uint32_t max_count() const;
};

// Bins `values` over [lo, hi] (hi included in the last bin); non-finite values are not counted.
Histogram make_histogram(std::span<const double> values, double lo, double hi, int bins);

}  // namespace funcvol::viewer
