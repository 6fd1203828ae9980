// data/turbulence: synthetic turbulence — the stand-in for the paper's turbulent vortex data set
// (§5, 128³ × 80 steps) — as a sum of random Fourier modes in the manner of kinematic simulations
// (Kraichnan 1970; Fung et al. 1992). A pure function of (seed, x, t); it knows nothing of files.
//
// Velocity, at a point x of [0,1]³ and integer step t:
//
//   u(x, t) = Σ_m a_m ê_m cos θ_m,    θ_m = k_m·x + φ_m + ω_m t
//
// with ê_m ⟂ k_m (so ∇·u = Σ_m −a_m (k_m·ê_m) sin θ_m = 0: divergence-free by construction).
// The scalar stored is the vorticity magnitude, from the analytic curl
//
//   ω(x, t) = ∇×u = −Σ_m a_m sin θ_m (k_m × ê_m),     value = |ω|.
//
// Spectrum: S shells with edges log-spaced on [k_min, k_max]; shell n holds M modes with
// |k_m| = the shell's geometric centre, directions uniform on the sphere and ê_m at a uniform angle
// in the plane ⟂ k_m. Each mode carries the energy of its shell, split evenly:
// a_m²/2 = E_n / M with E_n = ∫_shell k^(−5/3) dk (Kolmogorov), scaled so that ⟨|u|²⟩ = 1.
// Phases φ_m are uniform in [0, 2π); each drifts at ω_m = drift · (|k_m| / k_min)^(2/3) radians per
// step (the eddy-turnover rate √(k³E(k)) ∝ k^(2/3) of kinematic simulations), so small eddies
// change faster than large ones and step t+1 differs from step t by O(drift).
// Random numbers come from splitmix64 with our own conversion to doubles, so the modes are the same
// bits on every platform and library; evaluation is per point, so any thread count gives the same
// values.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "funcvol/core/vec3.h"
#include "funcvol/data/samples.h"

namespace funcvol {

struct TurbulenceOptions {
  std::uint64_t seed = 1;
  int shells = 4;           // S
  int modes_per_shell = 8;  // M
  // Wavenumbers in radians per unit length on [0,1]³: wavelengths 1 … 1/4 of the domain, which a
  // 32³ grid resolves with ≥ 8 points per wavelength. One 128³ step then needs ~1,300 functions at
  // e_th 5 % (the paper's vortex: ~4,250 per step with IE); larger k_max/k_min gives more.
  double k_min = 2 * 3.14159265358979323846;
  double k_max = 4 * 2 * 3.14159265358979323846;
  double drift = 0.03;  // phase drift of the largest eddies, radians per step
  void validate() const;
};

struct FourierMode {
  Vec3 k;                // wave vector
  Vec3 amplitude;        // a_m ê_m, ⟂ k
  Vec3 curl_factor;      // k × a_m ê_m
  double phase = 0;      // φ_m
  double frequency = 0;  // ω_m, radians per step
};

class TurbulenceField {
 public:
  explicit TurbulenceField(const TurbulenceOptions& options = {});
  Vec3 velocity(Vec3 x, double t) const;
  Vec3 vorticity(Vec3 x, double t) const;
  std::span<const FourierMode> modes() const { return modes_; }
  const TurbulenceOptions& options() const { return options_; }
  // |ω| at every grid point (x fastest), in double, stored as float. Uses the separable factors
  // e^{i k·x} = e^{i k_x x} e^{i k_y y} e^{i k_z z}, tabulated per axis: the same formula, ~5×
  // fewer transcendental calls than per-point evaluation. Threads; deterministic.
  std::vector<float> vorticity_magnitude(const Grid& grid, int t) const;

 private:
  TurbulenceOptions options_;
  std::vector<FourierMode> modes_;
};

}  // namespace funcvol
