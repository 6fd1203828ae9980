// core/gaussian: the paper's basis function (§3.3), an ellipsoidal Gaussian
//   φ(x) = λ · exp(−Σ_a u_a² / (2 σ_a²)),   u = Rᵀ (x − μ)
// with 7 parameters (λ, μ, σ) stored as float32 (what the container and the GPU hold) and an
// orientation R (core/rotation.h): the identity for the paper's axis-aligned ellipsoid (u = x − μ),
// or any rotation for the "arbitrary directional ellipsoids" §3.3 names as a drop-in basis (4 more
// floats, a unit quaternion). Every axis-aligned computation is exactly the 7-parameter formula, so
// axis-aligned results are unchanged by the orientation's existence. Evaluation is in
// double. The representation is *truncated*: φ is zero outside support(cutoff), the box where
// |φ| ≥ cutoff (paper §4.1, cutoff 0.001 of the normalisation). Encoder, evaluator, exporter and
// renderers all use this same definition, so the encoder's residual is exactly what decoding gives.
#pragma once
#include <array>
#include <cmath>
#include <span>

#include "funcvol/core/rotation.h"
#include "funcvol/core/vec3.h"

namespace funcvol {

inline constexpr double kDefaultCutoff = 1e-3;

struct Gaussian {
  float weight = 0;  // λ
  Vec3f center;      // μ
  Vec3f sigma;       // σ, > 0, along the ellipsoid's own axes
  Quatf rotation;    // R: identity = axis-aligned (the paper's basis)

  Gaussian() = default;
  // {λ, μ, σ} is the paper's axis-aligned function; a fourth argument rotates it.
  Gaussian(float weight_, Vec3f center_, Vec3f sigma_, Quatf rotation_ = {})
      : weight(weight_), center(center_), sigma(sigma_), rotation(rotation_) {}

  bool axis_aligned() const { return rotation.identity(); }

  // Half-width of the support along world axis a: |φ| ≥ cutoff ⇔ Σ(u_a/σ_a)² ≤ 2 ln(|λ|/cutoff);
  // for a rotated ellipsoid, the half-width of its bounding box: ρ·√(Σ_b R_ab² σ_b²).
  double support_radius(int axis, double cutoff = kDefaultCutoff) const {
    return support_radius(axis, cutoff, axis_aligned() ? Rot3{} : axes());
  }
  double support_radius(int axis, double cutoff, const Rot3& r) const {
    double ratio = std::abs(double(weight)) / cutoff;
    if (ratio <= 1) return -1;  // nowhere above the cutoff: empty support
    return extent(axis, r) * std::sqrt(2.0 * std::log(ratio));
  }
  // The ellipsoid's bounding-box half-width along world axis a per unit of Σ(u_a/σ_a)² = 1:
  // σ_a when axis-aligned, √(Σ_b R_ab² σ_b²) otherwise (r = axes()).
  double extent(int axis, const Rot3& r) const {
    if (axis_aligned()) return double(sigma[axis]);
    double s2 = 0;
    for (int b = 0; b < 3; ++b)
      s2 += r.m[axis][b] * r.m[axis][b] * double(sigma[b]) * double(sigma[b]);
    return std::sqrt(s2);
  }
  Box3 support(double cutoff = kDefaultCutoff) const {
    Box3 box;
    const Rot3 r = axis_aligned() ? Rot3{} : axes();
    if (support_radius(0, cutoff, r) < 0) return box;
    for (int a = 0; a < 3; ++a) {
      double ra = support_radius(a, cutoff, r);
      box.lo[a] = double(center[a]) - ra;
      box.hi[a] = double(center[a]) + ra;
    }
    return box;
  }
  // R as a matrix: callers that evaluate one function at many points compute it once and pass it
  // to value(x, r) / gradient_from_value(x, v, r) (unused when axis-aligned).
  Rot3 axes() const { return rotation_matrix(rotation); }

  // Untruncated value; callers decide about the support.
  double value(Vec3 x) const { return axis_aligned() ? value(x, Rot3{}) : value(x, axes()); }
  double value(Vec3 x, const Rot3& r) const {
    Vec3 d = x - to_double(center);
    if (!axis_aligned()) d = r.to_local(d);
    double q = 0;
    for (int a = 0; a < 3; ++a) {
      double u = d[a] / double(sigma[a]);
      q += u * u;
    }
    return double(weight) * std::exp(-0.5 * q);
  }
  // ∇φ(x) = −φ(x) R (u_a/σ_a²) ; untruncated.
  Vec3 gradient(Vec3 x) const { return gradient_from_value(x, value(x)); }
  // ∇φ(x) given v = value(x): one exponential for both (bit-identical to gradient(x)).
  Vec3 gradient_from_value(Vec3 x, double v) const {
    return axis_aligned() ? gradient_from_value(x, v, Rot3{}) : gradient_from_value(x, v, axes());
  }
  Vec3 gradient_from_value(Vec3 x, double v, const Rot3& r) const {
    if (axis_aligned()) {
      Vec3 g;
      for (int a = 0; a < 3; ++a) {
        double s = double(sigma[a]);
        g[a] = -v * (x[a] - double(center[a])) / (s * s);
      }
      return g;
    }
    const Vec3 u = r.to_local(x - to_double(center));
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      double s = double(sigma[a]);
      g[a] = -v * u[a] / (s * s);
    }
    return r.to_world(g);
  }
};

// The same ellipsoid in the frame of its axes that turns least. Relabelling the axes — σ
// permuted, R's columns permuted and signed (det +1) — gives 24 frames of one function; this is
// the one whose R has the largest trace (the smallest rotation angle θ, trace = 1 + 2 cos θ,
// θ ≤ 62.8°), so that the rotation codes of a quantised function (core/quantiser.h), which grow
// with θ, stay small and neighbours' σ_a measure similar world directions. g itself, bit for
// bit, when axis-aligned or already least turned (another frame must beat it by 1e-9).
inline Gaussian least_turned(const Gaussian& g) {
  if (g.axis_aligned()) return g;
  const Rot3 r = g.axes();
  static constexpr int kPerms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1},
                                       {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  double best = r.m[0][0] + r.m[1][1] + r.m[2][2] + 1e-9;
  int best_perm = -1;
  std::array<double, 3> best_signs{};
  for (int p = 0; p < 6; ++p) {
    // Column a of R' is s_a · column π(a) of R; trace R' = Σ s_a R[a][π(a)]; det R' = +1 needs
    // Π s_a = sign(π) (even permutations first). Best signs: each s_a = sign R[a][π(a)], then, if
    // the product is wrong, the smallest term's sign flipped.
    const int* pi = kPerms[p];
    const double parity = p < 3 ? 1 : -1;
    std::array<double, 3> s{};
    double trace = 0, product = 1;
    int smallest = 0;
    for (int a = 0; a < 3; ++a) {
      const double m = r.m[a][pi[a]];
      s[std::size_t(a)] = m < 0 ? -1 : 1;
      trace += std::abs(m);
      product *= s[std::size_t(a)];
      if (std::abs(m) < std::abs(r.m[smallest][pi[smallest]])) smallest = a;
    }
    if (product != parity) {
      trace -= 2 * std::abs(r.m[smallest][pi[smallest]]);
      s[std::size_t(smallest)] = -s[std::size_t(smallest)];
    }
    if (trace > best) best = trace, best_perm = p, best_signs = s;
  }
  if (best_perm < 0) return g;
  Rot3 turned;
  Vec3f sigma;
  for (int a = 0; a < 3; ++a) {
    const int from = kPerms[best_perm][a];
    sigma[a] = g.sigma[from];
    for (int row = 0; row < 3; ++row)
      turned.m[row][a] = best_signs[std::size_t(a)] * r.m[row][from];
  }
  return Gaussian(g.weight, g.center, sigma, quaternion_of(turned));
}

// Truncated sum f(x) = Σ λ_j φ_j(x) over functions whose support contains x (paper Eq. 1).
inline double evaluate_sum(std::span<const Gaussian> functions, Vec3 x,
                           double cutoff = kDefaultCutoff) {
  double sum = 0;
  for (const Gaussian& g : functions)
    if (g.support(cutoff).contains(x)) sum += g.value(x);
  return sum;
}

}  // namespace funcvol
