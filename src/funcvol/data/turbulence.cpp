#include "funcvol/data/turbulence.h"

#include <cmath>
#include <complex>
#include <string>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"

namespace funcvol {

namespace {

constexpr double kTwoPi = 2 * 3.14159265358979323846;

double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3 normalised(Vec3 a) { return (1.0 / std::sqrt(dot(a, a))) * a; }

// splitmix64 (Steele, Lea, Flood 2014) and the top 53 bits as a double in [0, 1): fixed bits on
// every platform, unlike std::uniform_real_distribution, whose algorithm the standard leaves open.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  double uniform() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return double(z >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

}  // namespace

void TurbulenceOptions::validate() const {
  if (shells < 1 || shells > 64)
    throw OptionError("shells", "must be in 1..64, got " + std::to_string(shells));
  if (modes_per_shell < 1 || modes_per_shell > 1024)
    throw OptionError("modes_per_shell",
                      "must be in 1..1024, got " + std::to_string(modes_per_shell));
  if (!(k_min > 0) || !(k_max > k_min) || !std::isfinite(k_max))
    throw OptionError("k_min", "and k_max need 0 < k_min < k_max, got " + std::to_string(k_min) +
                                   ", " + std::to_string(k_max));
  if (!(drift >= 0) || !std::isfinite(drift))
    throw OptionError("drift", "must be ≥ 0, got " + std::to_string(drift));
}

TurbulenceField::TurbulenceField(const TurbulenceOptions& options) : options_(options) {
  options_.validate();
  Random random(options_.seed);
  const int S = options_.shells, M = options_.modes_per_shell;
  const double ratio = std::pow(options_.k_max / options_.k_min, 1.0 / S);
  // E_n = ∫ k^(−5/3) dk over shell n = (3/2)(k_lo^(−2/3) − k_hi^(−2/3)); normalised below.
  std::vector<double> shell_energy(static_cast<std::size_t>(S));
  double total = 0;
  for (int n = 0; n < S; ++n) {
    const double lo = options_.k_min * std::pow(ratio, n), hi = lo * ratio;
    shell_energy[std::size_t(n)] = 1.5 * (std::pow(lo, -2.0 / 3) - std::pow(hi, -2.0 / 3));
    total += shell_energy[std::size_t(n)];
  }
  modes_.reserve(std::size_t(S) * std::size_t(M));
  for (int n = 0; n < S; ++n) {
    const double k = options_.k_min * std::pow(ratio, n + 0.5);
    // ⟨|u|²⟩ = Σ_m a_m²/2 = 1: each of the shell's M modes gets a²/2 = (E_n / total) / M.
    const double a = std::sqrt(2 * shell_energy[std::size_t(n)] / total / M);
    const double frequency = options_.drift * std::pow(k / options_.k_min, 2.0 / 3);
    for (int m = 0; m < M; ++m) {
      const double cz = 2 * random.uniform() - 1, az = kTwoPi * random.uniform();
      const double sz = std::sqrt(std::max(0.0, 1 - cz * cz));
      const Vec3 dir{sz * std::cos(az), sz * std::sin(az), cz};
      // Orthonormal e1, e2 ⟂ dir; ê at a uniform angle between them.
      const Vec3 helper = std::abs(dir.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      const Vec3 e1 = normalised(cross(dir, helper)), e2 = cross(dir, e1);
      const double psi = kTwoPi * random.uniform();
      FourierMode mode;
      mode.k = k * dir;
      mode.amplitude = a * (std::cos(psi) * e1 + std::sin(psi) * e2);
      mode.curl_factor = cross(mode.k, mode.amplitude);
      mode.phase = kTwoPi * random.uniform();
      mode.frequency = frequency;
      modes_.push_back(mode);
    }
  }
}

Vec3 TurbulenceField::velocity(Vec3 x, double t) const {
  Vec3 u{0, 0, 0};
  for (const FourierMode& m : modes_)
    u = u + std::cos(dot(m.k, x) + m.phase + m.frequency * t) * m.amplitude;
  return u;
}

Vec3 TurbulenceField::vorticity(Vec3 x, double t) const {
  // ∇×(a ê cos θ) = ∇(cos θ) × a ê = −sin θ (k × a ê).
  Vec3 w{0, 0, 0};
  for (const FourierMode& m : modes_)
    w = w - std::sin(dot(m.k, x) + m.phase + m.frequency * t) * m.curl_factor;
  return w;
}

std::vector<float> TurbulenceField::vorticity_magnitude(const Grid& grid, int t) const {
  using C = std::complex<double>;
  const std::size_t nm = modes_.size();
  const int nx = grid.dims[0], ny = grid.dims[1], nz = grid.dims[2];
  // Per-axis tables of e^{i k_a x_a}; the phase (φ + ω t) goes into the z table.
  std::vector<C> ex(nm * std::size_t(nx)), ey(nm * std::size_t(ny)), ez(nm * std::size_t(nz));
  for (std::size_t m = 0; m < nm; ++m) {
    const FourierMode& f = modes_[m];
    for (int i = 0; i < nx; ++i)
      ex[m * nx + i] = std::polar(1.0, f.k.x * (grid.origin.x + i * grid.spacing.x));
    for (int j = 0; j < ny; ++j)
      ey[m * ny + j] = std::polar(1.0, f.k.y * (grid.origin.y + j * grid.spacing.y));
    for (int k = 0; k < nz; ++k)
      ez[m * nz + k] =
          std::polar(1.0, f.k.z * (grid.origin.z + k * grid.spacing.z) + f.phase + f.frequency * t);
  }
  std::vector<float> out(grid.point_count());
  const std::size_t rows = std::size_t(ny) * std::size_t(nz);
  parallel_blocks(
      rows,
      [&](std::size_t r0, std::size_t r1, std::size_t) {
        std::vector<Vec3> w(static_cast<std::size_t>(nx));
        for (std::size_t r = r0; r < r1; ++r) {
          const int j = int(r % std::size_t(ny)), k = int(r / std::size_t(ny));
          std::fill(w.begin(), w.end(), Vec3{0, 0, 0});
          for (std::size_t m = 0; m < nm; ++m) {
            const C yz = ey[m * ny + j] * ez[m * nz + k];
            const Vec3 c = modes_[m].curl_factor;
            const C* row = &ex[m * nx];
            for (int i = 0; i < nx; ++i) {
              const double s = (row[i] * yz).imag();  // sin θ_m
              w[std::size_t(i)] = w[std::size_t(i)] - s * c;
            }
          }
          for (int i = 0; i < nx; ++i) {
            const Vec3 v = w[std::size_t(i)];
            out[grid.index(i, j, k)] = static_cast<float>(std::sqrt(dot(v, v)));
          }
        }
      },
      16);
  return out;
}

}  // namespace funcvol
