#include "funcvol/fit/oriented_cost.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "funcvol/fit/normal_sums.h"

namespace funcvol {

namespace {

// [v]×, the cross-product matrix: [v]× w = v × w.
void skew(const double* v, double m[3][3]) {
  m[0][0] = 0, m[0][1] = -v[2], m[0][2] = v[1];
  m[1][0] = v[2], m[1][1] = 0, m[1][2] = -v[0];
  m[2][0] = -v[1], m[2][1] = v[0], m[2][2] = 0;
}

// a + b·[ω]× + c·[ω]×², the shape of both R(ω) and J_r(ω).
void series(const double* w, double a, double b, double c, double out[3][3]) {
  double k[3][3], k2[3][3];
  skew(w, k);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      k2[i][j] = 0;
      for (int l = 0; l < 3; ++l) k2[i][j] += k[i][l] * k[l][j];
    }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = (i == j ? a : 0.0) + b * k[i][j] + c * k2[i][j];
}

}  // namespace

Rot3 rodrigues(const double* w) {
  const double t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], t = std::sqrt(t2);
  // sin t / t and (1 − cos t)/t², by their series below 1e-4 (where the closed forms lose digits).
  const double b = t < 1e-4 ? 1 - t2 / 6 : std::sin(t) / t;
  const double c = t < 1e-4 ? 0.5 - t2 / 24 : (1 - std::cos(t)) / t2;
  Rot3 r;
  series(w, 1, b, c, r.m);
  return r;
}

void right_jacobian(const double* w, double jr[3][3]) {
  const double t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], t = std::sqrt(t2);
  // J_r = I − (1 − cos t)/t² [ω]× + (t − sin t)/t³ [ω]×².
  const double b = t < 1e-4 ? 0.5 - t2 / 24 : (1 - std::cos(t)) / t2;
  const double c = t < 1e-4 ? 1.0 / 6 - t2 / 120 : (t - std::sin(t)) / (t2 * t);
  series(w, 1, -b, c, jr);
}

void rotation_vector(const Rot3& r, double* w) {
  const auto& m = r.m;
  const double cos_t = std::clamp(0.5 * (m[0][0] + m[1][1] + m[2][2] - 1), -1.0, 1.0);
  const double t = std::acos(cos_t);
  const double v[3] = {m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1]};
  if (t < 1e-6) {  // R ≈ I + [ω]×
    for (int i = 0; i < 3; ++i) w[i] = 0.5 * v[i];
    return;
  }
  if (t > 3.14159) {  // near π: the axis from R + I's largest column
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (m[i][i] > m[k][k]) k = i;
    double a[3];
    for (int i = 0; i < 3; ++i) a[i] = m[i][k] + (i == k ? 1 : 0);
    const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int i = 0; i < 3; ++i) w[i] = t * a[i] / n;
    return;
  }
  const double s = t / (2 * std::sin(t));
  for (int i = 0; i < 3; ++i) w[i] = s * v[i];
}

namespace {

// One point, with R(ω) and J_r(ω) computed once per evaluation of the cost.
void point_residuals(const double* theta, const Rot3& r, const double (&jr)[3][3],
                     const WindowPoint& q, bool h1, double* out_r, double* out_j) {
  const double lambda = theta[0];
  const Vec3 u = r.to_local(q.x - Vec3{theta[1], theta[2], theta[3]});
  double inv_s[3], w[3], q2 = 0;
  for (int a = 0; a < 3; ++a) {
    inv_s[a] = 1.0 / theta[4 + a];
    w[a] = u[a] * inv_s[a] * inv_s[a];  // u_a / σ_a²
    q2 += u[a] * w[a];
  }
  const double e = std::exp(-0.5 * q2);
  const double phi = lambda * e;
  out_r[0] = phi - q.r;
  double ux[3][3] = {};
  if (out_j) {
    const double uu[3] = {u.x, u.y, u.z};
    skew(uu, ux);
    double* row = out_j;
    row[0] = e;
    const Vec3 dmu = r.to_world({phi * w[0], phi * w[1], phi * w[2]});  // ∂φ/∂μ = R (φ w)
    for (int a = 0; a < 3; ++a) {
      row[1 + a] = dmu[a];
      row[4 + a] = phi * u[a] * u[a] * inv_s[a] * inv_s[a] * inv_s[a];  // φ u_a²/σ_a³
    }
    // ∂φ/∂ω = −φ wᵀ [u]× J_r
    double wu[3];
    for (int c = 0; c < 3; ++c) wu[c] = w[0] * ux[0][c] + w[1] * ux[1][c] + w[2] * ux[2][c];
    for (int c = 0; c < 3; ++c)
      row[7 + c] = -phi * (wu[0] * jr[0][c] + wu[1] * jr[1][c] + wu[2] * jr[2][c]);
  }
  if (!h1) return;
  const double g[3] = {-phi * w[0], -phi * w[1], -phi * w[2]};  // ∇_u φ
  const Vec3 gw = r.to_world({g[0], g[1], g[2]});
  for (int b = 0; b < 3; ++b) out_r[1 + b] = gw[b] - q.grad_r[b];
  if (!out_j) return;
  // Local derivatives of g (3 × 10), then rotated to the world: rows 1..3 = R · local.
  double loc[3][10] = {};
  double hm[3][3];  // H = ∂g/∂u = φ w wᵀ − φ diag(1/σ²)
  for (int b = 0; b < 3; ++b)
    for (int c = 0; c < 3; ++c)
      hm[b][c] = phi * w[b] * w[c] - (b == c ? phi * inv_s[b] * inv_s[b] : 0.0);
  for (int b = 0; b < 3; ++b) {
    loc[b][0] = -e * w[b];
    // ∂g/∂μ = H ∂u/∂μ = −H Rᵀ
    for (int i = 0; i < 3; ++i) {
      double s = 0;
      for (int c = 0; c < 3; ++c) s += hm[b][c] * r.m[i][c];
      loc[b][1 + i] = -s;
    }
    // ∂g_b/∂σ_a = g_b u_a²/σ_a³ − δ_ab 2 g_b/σ_b
    for (int a = 0; a < 3; ++a)
      loc[b][4 + a] = g[b] * u[a] * u[a] * inv_s[a] * inv_s[a] * inv_s[a] -
                      (a == b ? 2 * g[b] * inv_s[b] : 0.0);
  }
  // ∂G/∂ω = R (−[g]× + H [u]×) J_r; the R is applied with the others below.
  double gx[3][3], m[3][3];
  skew(g, gx);
  for (int b = 0; b < 3; ++b)
    for (int c = 0; c < 3; ++c) {
      double s = -gx[b][c];
      for (int l = 0; l < 3; ++l) s += hm[b][l] * ux[l][c];
      m[b][c] = s;
    }
  for (int b = 0; b < 3; ++b)
    for (int c = 0; c < 3; ++c)
      loc[b][7 + c] = m[b][0] * jr[0][c] + m[b][1] * jr[1][c] + m[b][2] * jr[2][c];
  // ∂G/∂μ is already in world terms on its column side; every row needs R on the left.
  for (int b = 0; b < 3; ++b) {
    double* row = out_j + 10 * (1 + b);
    for (int k = 0; k < 10; ++k)
      row[k] = r.m[b][0] * loc[0][k] + r.m[b][1] * loc[1][k] + r.m[b][2] * loc[2][k];
  }
}

}  // namespace

void oriented_point_residuals(const double* theta, const WindowPoint& q, bool h1, double* out_r,
                              double* out_j) {
  double jr[3][3];
  right_jacobian(theta + 7, jr);
  point_residuals(theta, rodrigues(theta + 7), jr, q, h1, out_r, out_j);
}

void OrientedGaussianCost::natural(const double* p, double* theta, double* d) const {
  bounds_.natural(p, theta, d);
  for (int k = 7; k < 10; ++k) {
    theta[k] = p[k];
    if (d) d[k] = 1;
  }
}

double OrientedGaussianCost::normal_equations(const double* p, double* jtj, double* jtr) const {
  double theta[10], dtheta[10];
  natural(p, theta, dtheta);
  const bool h1 = per_point_ == 4;
  const Rot3 rot = rodrigues(theta + 7);  // once per evaluation, not per point
  double jr[3][3];
  right_jacobian(theta + 7, jr);
  return sum_normal_equations<10>(
      points_.size(), per_point_, gradient_weight_, dtheta,
      [&](std::size_t i, double* r, double* j) {
        point_residuals(theta, rot, jr, points_[i], h1, r, j);
      },
      jtj, jtr);
}

}  // namespace funcvol
