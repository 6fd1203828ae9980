// fit/normal_sums: ½ Σ residual² and the normal equations JᵀJ, Jᵀr of a P-parameter fit, summed
// point by point (never a Jacobian in memory) in fixed blocks folded in block order, so the sums
// are bit-identical for any thread count. Shared by GaussianCost (P = 7) and
// OrientedGaussianCost (P = 10); `point(i, r, j)` gives point i's residuals r[per_point] and, when
// j is not null, their Jacobian j[per_point × P] (row-major) in θ; dθ/dp scales its columns.
#pragma once
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "funcvol/core/parallel.h"

namespace funcvol {

template <int P, class PointFn>
double sum_normal_equations(std::size_t n, int per_point, double gradient_weight,
                            const double* dtheta, PointFn&& point, double* jtj, double* jtr) {
  constexpr int kUpper = P * (P + 1) / 2;
  const bool normal = jtj != nullptr;
  struct Partial {
    double a[kUpper] = {};  // upper triangle of JᵀJ, row by row
    double g[P] = {};
    double cost = 0;
  };
  // Blocks of 2,048 points: a fit of 8,192 points is 4 blocks for the threads to share.
  constexpr std::size_t kBlock = 2048;
  std::vector<Partial> partial((n + kBlock - 1) / kBlock);
  parallel_blocks(
      n,
      [&](std::size_t b0, std::size_t b1, std::size_t bi) {
        Partial acc;
        double r[4], j[4 * P];
        for (std::size_t i = b0; i < b1; ++i) {
          point(i, r, normal ? j : nullptr);
          for (int k = 0; k < per_point; ++k) {
            const double w = k == 0 ? 1.0 : gradient_weight;
            const double rk = w * r[k];
            acc.cost += rk * rk;
            if (!normal) continue;
            double jk[P];
            for (int c = 0; c < P; ++c) jk[c] = w * j[P * k + c] * dtheta[c];
            int e = 0;
            for (int c = 0; c < P; ++c) {
              acc.g[c] += jk[c] * rk;
              for (int d = c; d < P; ++d) acc.a[e++] += jk[c] * jk[d];
            }
          }
        }
        partial[bi] = acc;
      },
      kBlock);
  Partial total;
  for (const Partial& part : partial) {
    total.cost += part.cost;
    for (int e = 0; e < kUpper; ++e) total.a[e] += part.a[e];
    for (int c = 0; c < P; ++c) total.g[c] += part.g[c];
  }
  if (normal) {
    int e = 0;
    for (int c = 0; c < P; ++c)
      for (int d = c; d < P; ++d, ++e) jtj[P * c + d] = jtj[P * d + c] = total.a[e];
    for (int c = 0; c < P; ++c) jtr[c] = total.g[c];
  }
  const double cost = 0.5 * total.cost;
  return std::isfinite(cost) ? cost : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace funcvol
