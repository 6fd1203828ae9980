#include "funcvol/spatial/function_grid.h"

#include <algorithm>
#include <cmath>

namespace funcvol {

FunctionGrid::FunctionGrid(std::span<const Gaussian> functions, double cutoff, int cells) {
  functions_.assign(functions.begin(), functions.end());
  supports_.reserve(functions_.size());
  for (const Gaussian& g : functions_) {
    supports_.push_back(g.support(cutoff));
    if (!supports_.back().empty()) {
      bounds_.expand(supports_.back().lo);
      bounds_.expand(supports_.back().hi);
    }
  }
  if (cells <= 0) cells = std::clamp(int(std::cbrt(double(functions_.size())) * 2), 1, 64);
  n_ = cells;
  for (int a = 0; a < 3; ++a)
    size_[a] = bounds_.empty() ? 1.0 : std::max(bounds_.extent()[a] / n_, 1e-300);
  const std::size_t total = std::size_t(n_) * n_ * n_;
  std::vector<std::vector<std::uint32_t>> lists(total);
  auto cell = [&](double v, int a) {
    return std::clamp(int(std::floor((v - bounds_.lo[a]) / size_[a])), 0, n_ - 1);
  };
  for (std::size_t j = 0; j < functions_.size(); ++j) {
    const Box3& s = supports_[j];
    if (s.empty()) continue;
    for (int k = cell(s.lo.z, 2); k <= cell(s.hi.z, 2); ++k)
      for (int jj = cell(s.lo.y, 1); jj <= cell(s.hi.y, 1); ++jj)
        for (int i = cell(s.lo.x, 0); i <= cell(s.hi.x, 0); ++i)
          lists[i + std::size_t(n_) * (jj + std::size_t(n_) * k)].push_back(std::uint32_t(j));
  }
  start_.assign(total + 1, 0);
  for (std::size_t c = 0; c < total; ++c) start_[c + 1] = start_[c] + std::uint32_t(lists[c].size());
  list_.reserve(start_.back());
  for (const auto& l : lists) list_.insert(list_.end(), l.begin(), l.end());
}

double FunctionGrid::evaluate(Vec3 u) const {
  if (!bounds_.contains(u)) return 0;
  std::size_t c = 0, stride = 1;
  for (int a = 0; a < 3; ++a) {
    c += stride * std::size_t(std::clamp(int(std::floor((u[a] - bounds_.lo[a]) / size_[a])), 0, n_ - 1));
    stride *= std::size_t(n_);
  }
  double sum = 0;
  for (std::uint32_t i = start_[c]; i < start_[c + 1]; ++i) {
    const std::uint32_t j = list_[i];
    if (supports_[j].contains(u)) sum += functions_[j].value(u);
  }
  return sum;
}

}  // namespace funcvol
