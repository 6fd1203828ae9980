// core/quantiser: the quantisation of a Gaussian's parameters in format version 3 (docs/FORMAT.md,
// "Quantisation"). Steps come from an error budget b per function (b = β·e_th, β the stated
// fraction of e_th, stored per frame as a float32), not from fixed bit counts. Each parameter
// group (λ; σ; the rotation; μ) gets a share s of b in proportion to the numbers it holds
// (1 : 3 : 3 : 3 of 7, or of 10 when rotated): with the error linear in each step and the bits
// falling as −log₂ of it, that split spends the fewest bits for the total. A group's step is the
// largest whose rounding error (half a step) moves φ by at most its share s anywhere, to first
// order:
//   λ:        |δφ| ≤ |δλ|                                   → Δλ = 2s
//   ln σ:     |δφ| ≤ |λ|·(2/e)·max_a |δ ln σ_a|             → Δ_lnσ = e·s / |λ|
//             (max of t² e^{−t²/2} is 2/e, for the sum Σ t_a² as for one axis)
//   rotation: |δφ| ≤ |λ|·ε·(ρ² − 1)/e, ε ≤ ‖δr‖ ≤ (√3/2)Δ_r  → Δ_r = 2e·s / (√3 |λ| (ρ² − 1))
//             (r the rotation vector, ρ = σ_max/σ_min; an isotropic function has no orientation)
//   μ:        |δφ| ≤ |λ|·e^{−1/2}·‖δμ/σ‖ ≤ |λ| e^{−1/2} (√3/2) c  → Δμ_a = c·σ_a, c = 2 e^{1/2}
//   s/(√3|λ|)
//             (σ_a for axis-aligned functions, σ_min for rotated ones)
// so quantising all of a function's parameters moves it by at most ≈ b (tests/core measure the
// ratio). Each step uses only parameters decoded before it (λ, then σ, then the rotation, then μ),
// so a decoder derives every step from b and the codes. Steps are capped (no parameter coarser
// than a fixed fraction of itself) and floored (every code round-trips through float32 exactly:
// snap() is idempotent). The encoder applies snap() to every function before it touches the
// residual (fit/fitter), so what it measures is what a decoder reconstructs.
#pragma once
#include <array>
#include <cstdint>

#include "funcvol/core/gaussian.h"

namespace funcvol {

// x rounded to the nearest float32, as a double. Through a volatile: GCC 12 at -O2 dropped a plain
// double(float(x)) in codec/temporal_encoder (the frame's scale then differed from what format 3
// stores).
inline double round_to_float32(double x) {
  volatile float f = static_cast<float>(x);
  return static_cast<double>(f);
}

struct QuantCodes {
  std::int64_t lambda = 0;                 // λ / Δλ
  std::array<std::int64_t, 3> sigma{};     // ln σ_a / Δ_lnσ
  std::array<std::int64_t, 3> rotation{};  // rotation vector / Δ_r (0 when axis-aligned)
  std::array<std::int64_t, 3> centre{};    // μ_a / Δμ_a
  friend bool operator==(const QuantCodes&, const QuantCodes&) = default;
};

class Quantiser {
 public:
  // budget: b in the functions' units (normalised values), > 0 and finite; stored as float32,
  // so the encoder and a decoder derive the same steps. rotated: the oriented basis.
  Quantiser(double budget, bool rotated);
  float budget() const { return budget_; }
  bool rotated() const { return rotated_; }

  // The steps, from what is decoded before each (see the header comment).
  double lambda_step() const { return lambda_step_; }
  double log_sigma_step(double abs_lambda) const;
  double rotation_step(double abs_lambda, Vec3f sigma) const;
  double centre_step(double abs_lambda, Vec3f sigma, int axis) const;

  // The codes of g (finite, σ > 0). λ codes 0 when |λ| < Δλ/2: the function vanishes.
  QuantCodes quantise(const Gaussian& g) const;
  // The function the codes stand for; λ = 0 gives a function with λ = 0 (empty support).
  Gaussian dequantise(const QuantCodes& c) const;
  Gaussian snap(const Gaussian& g) const { return dequantise(quantise(g)); }

  // The largest |code| a decoder accepts per parameter (codes beyond are corrupt).
  static constexpr std::int64_t kMaxCode = std::int64_t(1) << 40;

 private:
  float budget_;
  bool rotated_;
  double share_;        // b/7 (axis) or b/10 (rotated): λ's share; σ, rotation and μ get 3 each
  double lambda_step_;  // Δλ = 2 s_λ
};

}  // namespace funcvol
