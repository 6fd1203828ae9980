// core/gaussian: the paper's basis function (§3.3), an axis-aligned ellipsoidal Gaussian
//   φ(x) = λ · exp(−Σ_a (x_a − μ_a)² / (2 σ_a²))
// with 7 parameters stored as float32 (what the container and the GPU hold). Evaluation is in
// double. The representation is *truncated*: φ is zero outside support(cutoff), the box where
// |φ| ≥ cutoff (paper §4.1, cutoff 0.001 of the normalisation). Encoder, evaluator, exporter and
// renderers all use this same definition, so the encoder's residual is exactly what decoding gives.
#pragma once
#include <cmath>
#include <span>

#include "funcvol/core/vec3.h"

namespace funcvol {

inline constexpr double kDefaultCutoff = 1e-3;

struct Gaussian {
  float weight = 0;  // λ
  Vec3f center;      // μ
  Vec3f sigma;       // σ, > 0

  // Half-width of the support along axis a: |φ| ≥ cutoff ⇔ Σ(...)² ≤ 2 ln(|λ|/cutoff).
  double support_radius(int axis, double cutoff = kDefaultCutoff) const {
    double ratio = std::abs(double(weight)) / cutoff;
    if (ratio <= 1) return -1;  // nowhere above the cutoff: empty support
    return double(sigma[axis]) * std::sqrt(2.0 * std::log(ratio));
  }
  Box3 support(double cutoff = kDefaultCutoff) const {
    Box3 box;
    double r = support_radius(0, cutoff);
    if (r < 0) return box;
    for (int a = 0; a < 3; ++a) {
      double ra = support_radius(a, cutoff);
      box.lo[a] = double(center[a]) - ra;
      box.hi[a] = double(center[a]) + ra;
    }
    return box;
  }
  // Untruncated value; callers decide about the support.
  double value(Vec3 x) const {
    double q = 0;
    for (int a = 0; a < 3; ++a) {
      double d = (x[a] - double(center[a])) / double(sigma[a]);
      q += d * d;
    }
    return double(weight) * std::exp(-0.5 * q);
  }
  // ∇φ(x) = −φ(x) (x_a − μ_a)/σ_a² ; untruncated.
  Vec3 gradient(Vec3 x) const { return gradient_from_value(x, value(x)); }
  // ∇φ(x) given v = value(x): one exponential for both (bit-identical to gradient(x)).
  Vec3 gradient_from_value(Vec3 x, double v) const {
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      double s = double(sigma[a]);
      g[a] = -v * (x[a] - double(center[a])) / (s * s);
    }
    return g;
  }
};

// Truncated sum f(x) = Σ λ_j φ_j(x) over functions whose support contains x (paper Eq. 1).
inline double evaluate_sum(std::span<const Gaussian> functions, Vec3 x,
                           double cutoff = kDefaultCutoff) {
  double sum = 0;
  for (const Gaussian& g : functions)
    if (g.support(cutoff).contains(x)) sum += g.value(x);
  return sum;
}

}  // namespace funcvol
