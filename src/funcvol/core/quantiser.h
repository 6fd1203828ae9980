// core/quantiser: the quantisation of a Gaussian's parameters in format version 3 and later
// (docs/FORMAT.md, "Quantisation"; version 8 for rotated functions). Steps come from an error
// budget b per function (b = β·e_th, β the stated fraction of e_th, stored per frame as a
// float32), not from fixed bit counts. Each parameter group (λ; σ; the rotation; μ) gets a share s
// of b in proportion to the numbers it holds (1 : 3 : 3 : 3 of 7, or of 10 when rotated): with the
// error linear in each step and the bits falling as −log₂ of it, that split spends the fewest bits
// for the total. A group's step is the largest whose rounding error (half a step) moves φ by at
// most its share s anywhere, to first order:
//   λ:        |δφ| ≤ |δλ|                                   → Δλ = 2s
//   ln σ:     |δφ| ≤ |λ|·(2/e)·max_a |δ ln σ_a|             → Δ_lnσ = e·s / |λ|
//             (max of t² e^{−t²/2} is 2/e, for the sum Σ t_a² as for one axis)
//   rotation: |δφ| ≤ |λ|·ε·g(ρ)/e, ε ≤ ‖δr‖ ≤ (√3/2)Δ_r     → Δ_r = 2e·s / (√3 |λ| g(ρ))
//             (r the rotation vector, ρ = σ_max/σ_min; an isotropic function has no orientation).
//             Versions 3–7: g = ρ² − 1. Version 8: g = min(ρ² − 1, (2/√3)(ρ − 1/ρ)) — turning
//             the ellipsoid by ε about a unit axis n changes its exponent by ε·uᵀMu (u = the
//             point in σ units, M trace-free with off-diagonals n_k(σ_j/σ_i − σ_i/σ_j)/2), and
//             |uᵀMu| ≤ |u|²·√(2/3)‖M‖_F ≤ |u|²(ρ − 1/ρ)/√3, with max |u|² e^{−|u|²/2} = 2/e
//   μ:        |δφ| ≤ |λ|·e^{−1/2}·‖δu‖ ≤ |λ| e^{−1/2} (√3/2) c  → Δ_a = c·σ′_a, c = 2 e^{1/2}
//   s/(√3|λ|)
//             (δu = δμ in σ units: axis-aligned, μ_a on the world axes with σ′_a = σ_a; rotated,
//             versions 3–7, μ_a on the world axes with σ′_a = σ_min; version 8, the codes are
//             the coordinates of μ on the function's own axes, Rᵀμ, with σ′_a = σ_a, and
//             limited to ±4.6 there instead of clamping μ to [−4, 4]: snap() stays idempotent
//             and |μ| ≤ √3·4.6 < 8, which a decoder accepts)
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

// How a rotated function's rotation and centre steps are derived (the header comment): Legacy in
// format versions 3–7, Principal from version 8. Axis-aligned functions quantise alike in both.
enum class RotatedSteps : std::uint8_t { Legacy, Principal };
constexpr RotatedSteps rotated_steps_for(std::uint32_t format_version) {
  return format_version >= 8 ? RotatedSteps::Principal : RotatedSteps::Legacy;
}

// A file's quantisation apart from each frame's budget: its basis (rotated: oriented) and its
// format version's rules.
struct QuantRules {
  bool rotated = false;
  RotatedSteps steps = RotatedSteps::Principal;
};

struct QuantCodes {
  std::int64_t lambda = 0;                 // λ / Δλ
  std::array<std::int64_t, 3> sigma{};     // ln σ_a / Δ_lnσ
  std::array<std::int64_t, 3> rotation{};  // rotation vector / Δ_r (0 when axis-aligned)
  std::array<std::int64_t, 3> centre{};  // μ_a / Δμ_a, or (Rᵀμ)_a / Δμ_a (Principal, rotated)
  friend bool operator==(const QuantCodes&, const QuantCodes&) = default;
};

class Quantiser {
 public:
  // budget: b in the functions' units (normalised values), > 0 and finite; stored as float32,
  // so the encoder and a decoder derive the same steps.
  Quantiser(double budget, QuantRules rules);
  float budget() const { return budget_; }
  bool rotated() const { return rotated_; }
  RotatedSteps steps() const { return steps_; }

  // The steps, from what is decoded before each (see the header comment).
  double lambda_step() const { return lambda_step_; }
  double log_sigma_step(double abs_lambda) const;
  double rotation_step(double abs_lambda, Vec3f sigma) const;
  double centre_step(double abs_lambda, Vec3f sigma, int axis) const;
  // The point m in the centre codes' units of a function whose λ (|λ| = abs_lambda), σ and
  // rotation are `shape`'s: m_a / Δμ_a, or (Rᵀm)_a / Δμ_a where the codes lie on the function's
  // own axes. A prediction of the centre codes from m rounds these.
  Vec3 centre_in_steps(Vec3 m, double abs_lambda, const Gaussian& shape) const;

  // The codes of g (finite, σ > 0). λ codes 0 when |λ| < Δλ/2: the function vanishes.
  QuantCodes quantise(const Gaussian& g) const;
  // The function the codes stand for; λ = 0 gives a function with λ = 0 (empty support).
  Gaussian dequantise(const QuantCodes& c) const;
  Gaussian snap(const Gaussian& g) const { return dequantise(quantise(g)); }

  // The largest |code| a decoder accepts per parameter (codes beyond are corrupt).
  static constexpr std::int64_t kMaxCode = std::int64_t(1) << 40;

 private:
  // Whether the centre codes of a function with this rotation lie on its own axes.
  bool centre_on_own_axes(const Quatf& rotation) const {
    return rotated_ && steps_ == RotatedSteps::Principal && !rotation.identity();
  }

  float budget_;
  bool rotated_;
  RotatedSteps steps_;
  double share_;        // b/7 (axis) or b/10 (rotated): λ's share; σ, rotation and μ get 3 each
  double lambda_step_;  // Δλ = 2 s_λ
};

}  // namespace funcvol
