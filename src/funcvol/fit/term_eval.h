// fit/term_eval: one term ±φ of a residual update, with its constants hoisted (λ, μ, 1/σ, 1/σ²:
// multiplications instead of Gaussian::value's divisions) and, when the points are a grid,
// separable: φ(x) = λ·e_x[i]·e_y[j]·e_z[k] with e_a = exp(−½((x_a − μ_a)/σ_a)²) tabulated over
// the support's axis coordinates, so a point costs two multiplications instead of an
// exponential. A rotated ellipsoid (core/rotation.h) is not separable; its points take the
// general path in the ellipsoid's axes. The values differ from Gaussian::value by rounding only
// (a few ulp), which the fitter's threshold margin covers.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "funcvol/core/gaussian.h"

namespace funcvol {

// The grid the points lie on: coordinates per axis (ascending) and each point's indices.
struct GridAxes {
  std::array<std::vector<double>, 3> axis;
  bool empty() const { return axis[0].empty(); }
};

using GridCell = std::array<std::uint16_t, 3>;

class TermEval {
 public:
  // The term −sign·φ (what r += does to subtract sign·φ). support = g.support(cutoff).
  TermEval(const Gaussian& g, double sign, const Box3& support, const GridAxes* grid) {
    minus_lambda_ = -sign * double(g.weight);
    for (int a = 0; a < 3; ++a) {
      mu_[a] = double(g.center[a]);
      inv_s_[a] = 1.0 / double(g.sigma[a]);
      inv_s2_[a] = inv_s_[a] * inv_s_[a];
    }
    if (!g.axis_aligned()) {
      rotated_ = true;
      r_ = rotation_matrix(g.rotation);
      return;
    }
    if (!grid || grid->empty() || support.empty()) return;
    separable_ = true;
    for (int a = 0; a < 3; ++a) {
      const std::vector<double>& ax = grid->axis[a];
      const auto lo = std::lower_bound(ax.begin(), ax.end(), support.lo[a]);
      const auto hi = std::upper_bound(ax.begin(), ax.end(), support.hi[a]);
      first_[a] = int(lo - ax.begin());
      for (auto it = lo; it < hi; ++it) {
        const double u = (*it - mu_[a]) * inv_s_[a];
        table_[a].push_back(std::exp(-0.5 * u * u));
      }
    }
  }

  // −sign·φ(x) for a point x inside the support (cell: its grid indices, if on a grid).
  double value(const Vec3& x, const GridCell* cell) const {
    if (separable_)
      return minus_lambda_ * table_[0][(*cell)[0] - first_[0]] * table_[1][(*cell)[1] - first_[1]] *
             table_[2][(*cell)[2] - first_[2]];
    if (rotated_) {
      const Vec3 u = r_.to_local(Vec3{x[0] - mu_[0], x[1] - mu_[1], x[2] - mu_[2]});
      double q = 0;
      for (int a = 0; a < 3; ++a) {
        const double w = u[a] * inv_s_[a];
        q += w * w;
      }
      return minus_lambda_ * std::exp(-0.5 * q);
    }
    double q = 0;
    for (int a = 0; a < 3; ++a) {
      const double u = (x[a] - mu_[a]) * inv_s_[a];
      q += u * u;
    }
    return minus_lambda_ * std::exp(-0.5 * q);
  }
  // ∇ of the term at x given v = value(x): −sign·∇φ = −v·(x − μ)/σ² (axis-aligned).
  double gradient(const Vec3& x, double v, int a) const {
    return -v * (x[a] - mu_[a]) * inv_s2_[a];
  }
  // All three components: −v·R (u/σ²) for a rotated ellipsoid.
  Vec3 gradient(const Vec3& x, double v) const {
    if (!rotated_) return {gradient(x, v, 0), gradient(x, v, 1), gradient(x, v, 2)};
    const Vec3 u = r_.to_local(Vec3{x[0] - mu_[0], x[1] - mu_[1], x[2] - mu_[2]});
    return r_.to_world({-v * u.x * inv_s2_[0], -v * u.y * inv_s2_[1], -v * u.z * inv_s2_[2]});
  }

 private:
  double minus_lambda_ = 0, mu_[3] = {}, inv_s_[3] = {}, inv_s2_[3] = {};
  bool separable_ = false, rotated_ = false;
  Rot3 r_;
  int first_[3] = {};
  std::array<std::vector<double>, 3> table_;
};

}  // namespace funcvol
