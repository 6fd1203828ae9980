#include "funcvol/fit/gaussian_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "funcvol/core/parallel.h"
#include "funcvol/fit/normal_sums.h"

namespace funcvol {

void GaussianBounds::natural(const double* p, double* theta, double* d) const {
  const double tl = std::tanh(p[0]);
  theta[0] = lambda_max * tl;
  if (d) d[0] = lambda_max * (1 - tl * tl);
  for (int a = 0; a < 3; ++a) {
    const double tm = std::tanh(p[1 + a]);
    theta[1 + a] = centre[a] + centre_range[a] * tm;
    const double sg = 1.0 / (1.0 + std::exp(-p[4 + a]));
    const double span = sigma_hi[a] - sigma_lo[a];
    theta[4 + a] = sigma_lo[a] + span * sg;
    if (d) {
      d[1 + a] = centre_range[a] * (1 - tm * tm);
      d[4 + a] = span * sg * (1 - sg);
    }
  }
}

void GaussianBounds::free(const double* theta, double* p) const {
  constexpr double inside = 1 - 1e-6;
  p[0] = std::atanh(std::clamp(theta[0] / lambda_max, -inside, inside));
  for (int a = 0; a < 3; ++a) {
    p[1 + a] =
        std::atanh(std::clamp((theta[1 + a] - centre[a]) / centre_range[a], -inside, inside));
    const double u =
        std::clamp((theta[4 + a] - sigma_lo[a]) / (sigma_hi[a] - sigma_lo[a]), 1 - inside, inside);
    p[4 + a] = std::log(u / (1 - u));
  }
}

void gaussian_point_residuals(const double* theta, const WindowPoint& q, bool h1, double* out_r,
                              double* out_j) {
  const double lambda = theta[0];
  double d[3], inv_s[3], q2 = 0;
  for (int a = 0; a < 3; ++a) {
    inv_s[a] = 1.0 / theta[4 + a];
    d[a] = (q.x[a] - theta[1 + a]) * inv_s[a];
    q2 += d[a] * d[a];
  }
  const double e = std::exp(-0.5 * q2);
  const double phi = lambda * e;
  out_r[0] = phi - q.r;
  if (out_j) {
    out_j[0] = e;  // ∂φ/∂λ
    for (int a = 0; a < 3; ++a) {
      out_j[1 + a] = phi * d[a] * inv_s[a];         // ∂φ/∂μ_a
      out_j[4 + a] = phi * d[a] * d[a] * inv_s[a];  // ∂φ/∂σ_a
    }
  }
  if (!h1) return;
  for (int b = 0; b < 3; ++b) {
    // G_b = ∂φ/∂x_b = −φ d_b / σ_b
    const double g = -phi * d[b] * inv_s[b];
    out_r[1 + b] = g - q.grad_r[b];
    if (!out_j) continue;
    double* row = out_j + 7 * (1 + b);
    row[0] = -e * d[b] * inv_s[b];
    for (int a = 0; a < 3; ++a) {
      const double common = d[a] * d[b] * inv_s[a] * inv_s[b];
      // ∂G_b/∂μ_a = −φ d_a d_b/(σ_a σ_b) + φ δ_ab/σ_b²
      row[1 + a] = -phi * common + (a == b ? phi * inv_s[b] * inv_s[b] : 0.0);
      // ∂G_b/∂σ_a = −φ d_a² d_b/(σ_a σ_b) + 2 φ δ_ab d_b/σ_b²
      row[4 + a] = -phi * common * d[a] + (a == b ? 2 * phi * d[b] * inv_s[b] * inv_s[b] : 0.0);
    }
  }
}

bool GaussianCost::operator()(const double* p, double* residuals, double* jacobian) const {
  double theta[7], dtheta[7];
  bounds_.natural(p, theta, dtheta);
  const std::size_t n = points_.size();
  const std::size_t rows = n * per_point_;
  const bool h1 = per_point_ == 4;
  // Each point writes its own rows: parallel over points is deterministic.
  parallel_blocks(
      n,
      [&](std::size_t b0, std::size_t b1, std::size_t) {
        double r[4], j[28];
        for (std::size_t i = b0; i < b1; ++i) {
          gaussian_point_residuals(theta, points_[i], h1, r, jacobian ? j : nullptr);
          for (int k = 0; k < per_point_; ++k) {
            const std::size_t row = i * per_point_ + k;
            const double w = k == 0 ? 1.0 : gradient_weight_;
            residuals[row] = w * r[k];
            if (jacobian)
              for (int c = 0; c < 7; ++c) jacobian[c * rows + row] = w * j[7 * k + c] * dtheta[c];
          }
        }
      },
      8192);
  for (std::size_t i = 0; i < rows; ++i)
    if (!std::isfinite(residuals[i])) return false;
  return true;
}

double GaussianCost::normal_equations(const double* p, double* jtj, double* jtr) const {
  double theta[7], dtheta[7];
  bounds_.natural(p, theta, dtheta);
  const bool h1 = per_point_ == 4;
  return sum_normal_equations<7>(
      points_.size(), per_point_, gradient_weight_, dtheta,
      [&](std::size_t i, double* r, double* j) {
        gaussian_point_residuals(theta, points_[i], h1, r, j);
      },
      jtj, jtr);
}

double GaussianCost::cost_without_function() const {
  double c = 0;
  for (const WindowPoint& q : points_) {
    c += q.r * q.r;
    if (per_point_ == 4)
      c += gradient_weight_ * gradient_weight_ *
           (q.grad_r.x * q.grad_r.x + q.grad_r.y * q.grad_r.y + q.grad_r.z * q.grad_r.z);
  }
  return 0.5 * c;
}

// Keeps every k-th point (in bucket order, so spread evenly over space) when a window holds more
// than `limit`: LM on a large, smooth function needs its shape, not all 10^6 of its points. The
// residual update that follows still visits every point of the support.
void thin(std::vector<WindowPoint>& points, std::size_t limit) {
  if (limit == 0 || points.size() <= limit) return;
  const std::size_t stride = (points.size() + limit - 1) / limit;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points.size(); i += stride) points[kept++] = points[i];
  points.resize(kept);
}

}  // namespace funcvol
