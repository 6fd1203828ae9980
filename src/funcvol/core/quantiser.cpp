#include "funcvol/core/quantiser.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace funcvol {

namespace {

constexpr double kE = 2.718281828459045;       // e
constexpr double kSqrtE = 1.6487212707001282;  // e^{1/2}
constexpr double kSqrt3 = 1.7320508075688772;  // √3
// Caps: no step coarser than a quarter of ln σ, a quarter radian, or σ itself.
constexpr double kMaxLogSigmaStep = 0.25;
constexpr double kMaxRotationStep = 0.25;
constexpr double kMaxCentreRatio = 1.0;
// Floors: a code round-trips through float32 (relative rounding 2⁻²⁴, far under half a step).
constexpr double kMinRelativeStep = 1.0 / 65536;  // 2⁻¹⁶ for ln σ and the rotation
constexpr double kMinCentreStep = 1.0 / 1048576;  // 2⁻²⁰ for μ (|μ| ≤ 4: float ulp ≤ 2⁻²¹)
constexpr double kCentreLimit = 4;                // μ is clamped to [−4, 4] (unit cube: [0, 1])
// Version 8, a rotated function: |(Rᵀμ)_a| ≤ 4.6 instead, on its own axes (with the codes
// floored, so decoding stays there and quantising again is idempotent); then |μ| ≤ √3·4.6 < 8,
// inside what a decoder accepts.
constexpr double kOwnAxesCentreLimit = 4.6;
constexpr std::int64_t kMaxLambdaCode = std::int64_t(1) << 22;  // float(k·Δλ) is exact to k
constexpr double kLogSigmaLimit = 40;                           // σ ∈ [e⁻⁴⁰, e⁴⁰]

// NaN (an LM fit that diverged, which the fitter then discards) codes 0 rather than reaching an
// undefined conversion; ±∞ clamp to the limit.
std::int64_t code_of(double v, double step, double limit) {
  const double ratio = v / step;
  if (std::isnan(ratio)) return 0;
  return std::int64_t(std::nearbyint(std::clamp(ratio, -limit, limit)));
}

// g(ρ) of the rotation's bound (the header comment), ρ = σ_max/σ_min.
double anisotropy(Vec3f sigma, RotatedSteps steps) {
  const double rho =
      double(std::max({sigma.x, sigma.y, sigma.z})) / double(std::min({sigma.x, sigma.y, sigma.z}));
  const double legacy = rho * rho - 1;
  if (steps == RotatedSteps::Legacy) return legacy;
  return std::min(legacy, (2 / kSqrt3) * (rho - 1 / rho));
}

}  // namespace

Quantiser::Quantiser(double budget, QuantRules rules)
    : budget_(float(budget)), rotated_(rules.rotated), steps_(rules.steps) {
  if (!(std::isfinite(budget_) && budget_ > 0))
    throw std::invalid_argument("Quantiser: the error budget must be finite and > 0");
  share_ = double(budget_) / (rotated_ ? 10 : 7);
  lambda_step_ = 2 * share_;
}

double Quantiser::log_sigma_step(double abs_lambda) const {
  return std::clamp(kE * 3 * share_ / abs_lambda, kMinRelativeStep, kMaxLogSigmaStep);
}

double Quantiser::rotation_step(double abs_lambda, Vec3f sigma) const {
  const double g = anisotropy(sigma, steps_);
  if (!(g > 0)) return kMaxRotationStep;
  return std::clamp(2 * kE * 3 * share_ / (kSqrt3 * abs_lambda * g), kMinRelativeStep,
                    kMaxRotationStep);
}

double Quantiser::centre_step(double abs_lambda, Vec3f sigma, int axis) const {
  const double c = std::min(kMaxCentreRatio, 2 * kSqrtE * 3 * share_ / (kSqrt3 * abs_lambda));
  const double s = rotated_ && steps_ == RotatedSteps::Legacy
                       ? double(std::min({sigma.x, sigma.y, sigma.z}))
                       : double(sigma[axis]);
  return std::max(c * s, kMinCentreStep);
}

Vec3 Quantiser::centre_in_steps(Vec3 m, double abs_lambda, const Gaussian& shape) const {
  const Vec3 u =
      centre_on_own_axes(shape.rotation) ? rotation_matrix(shape.rotation).to_local(m) : m;
  Vec3 k;
  for (int a = 0; a < 3; ++a) k[a] = u[a] / centre_step(abs_lambda, shape.sigma, a);
  return k;
}

QuantCodes Quantiser::quantise(const Gaussian& g) const {
  QuantCodes c;
  c.lambda = code_of(double(g.weight), lambda_step_, double(kMaxLambdaCode));
  if (c.lambda == 0) return c;
  const double abs_lambda = double(std::abs(c.lambda)) * lambda_step_;
  const double ds = log_sigma_step(abs_lambda);
  for (int a = 0; a < 3; ++a)
    c.sigma[a] = code_of(std::log(double(g.sigma[a])), ds, kLogSigmaLimit / ds);
  // The steps that follow use the decoded σ (version 8's μ also the decoded rotation), as a
  // decoder has them.
  const Gaussian decoded = dequantise(c);
  if (rotated_ && !g.axis_aligned()) {
    // r = θ·v/|v| with θ = 2 atan2(|v|, w) ∈ [0, 2π]: no sign flip of q, so that decoding and
    // quantising again gives the same codes even where θ rounds past π.
    const Quatf& q = g.rotation;
    const double n =
        std::sqrt(double(q.w) * q.w + double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z);
    const double v[3] = {q.x / n, q.y / n, q.z / n};
    const double vn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (vn > 0) {
      const double theta = 2 * std::atan2(vn, double(q.w) / n);
      const double dr = rotation_step(abs_lambda, decoded.sigma);
      for (int a = 0; a < 3; ++a) c.rotation[a] = code_of(theta * v[a] / vn, dr, 8 / dr);
    }
  }
  if (rotated_ && steps_ == RotatedSteps::Principal) {
    const Gaussian shape = dequantise(c);  // with its rotation
    if (centre_on_own_axes(shape.rotation)) {
      const Vec3 u = rotation_matrix(shape.rotation).to_local(to_double(g.center));
      for (int a = 0; a < 3; ++a) {
        const double dm = centre_step(abs_lambda, shape.sigma, a);
        c.centre[a] = code_of(u[a], dm, std::floor(kOwnAxesCentreLimit / dm));
      }
      return c;
    }
  }
  for (int a = 0; a < 3; ++a) {
    const double dm = centre_step(abs_lambda, decoded.sigma, a);
    c.centre[a] = code_of(std::clamp(double(g.center[a]), -kCentreLimit, kCentreLimit), dm,
                          kCentreLimit / dm);
  }
  return c;
}

Gaussian Quantiser::dequantise(const QuantCodes& c) const {
  Gaussian g;
  g.weight = float(double(c.lambda) * lambda_step_);
  if (c.lambda == 0) return g;
  const double abs_lambda = double(std::abs(c.lambda)) * lambda_step_;
  const double ds = log_sigma_step(abs_lambda);
  for (int a = 0; a < 3; ++a) g.sigma[a] = float(std::exp(double(c.sigma[a]) * ds));
  if (rotated_ && (c.rotation[0] || c.rotation[1] || c.rotation[2])) {
    const double dr = rotation_step(abs_lambda, g.sigma);
    const double r[3] = {double(c.rotation[0]) * dr, double(c.rotation[1]) * dr,
                         double(c.rotation[2]) * dr};
    const double theta = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double s = std::sin(0.5 * theta) / theta;
    g.rotation = {float(std::cos(0.5 * theta)), float(r[0] * s), float(r[1] * s), float(r[2] * s)};
  }
  Vec3 u;
  for (int a = 0; a < 3; ++a) u[a] = double(c.centre[a]) * centre_step(abs_lambda, g.sigma, a);
  g.center = to_float(centre_on_own_axes(g.rotation) ? rotation_matrix(g.rotation).to_world(u) : u);
  return g;
}

}  // namespace funcvol
