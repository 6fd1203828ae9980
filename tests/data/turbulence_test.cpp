// Synthetic turbulence: the documented properties (divergence-free velocity, vorticity = curl of
// the velocity, Kolmogorov spectrum, smooth drift in time) checked against independent
// computations — finite differences of the velocity, a log-log fit of the modes' energies.
#include "funcvol/data/turbulence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/data/generators.h"

namespace funcvol {
namespace {

double norm(Vec3 v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

// ∂u_i/∂x_j by central differences of the velocity (second order).
std::array<Vec3, 3> jacobian(const TurbulenceField& f, Vec3 x, double t, double h) {
  std::array<Vec3, 3> d{};  // d[j] = ∂u/∂x_j
  for (int j = 0; j < 3; ++j) {
    Vec3 a = x, b = x;
    a[j] -= h;
    b[j] += h;
    d[std::size_t(j)] = (0.5 / h) * (f.velocity(b, t) - f.velocity(a, t));
  }
  return d;
}

std::vector<Vec3> sample_points(int n) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i)  // a fixed, irregular set inside [0,1]³
    p.push_back({std::fmod(0.137 + 0.618 * i, 1.0), std::fmod(0.271 + 0.414 * i, 1.0),
                 std::fmod(0.059 + 0.732 * i, 1.0)});
  return p;
}

TEST(Turbulence, VelocityIsDivergenceFree) {
  const TurbulenceField field;
  for (Vec3 x : sample_points(25)) {
    const auto d = jacobian(field, x, 3.0, 1e-5);
    const double div = d[0].x + d[1].y + d[2].z;
    double scale = 0;  // size of the velocity gradient, so the bound is relative
    for (const Vec3& c : d) scale += std::abs(c.x) + std::abs(c.y) + std::abs(c.z);
    ASSERT_GT(scale, 1.0);
    EXPECT_LT(std::abs(div), 1e-6 * scale) << x.x << " " << x.y << " " << x.z;
  }
}

TEST(Turbulence, VorticityEqualsTheFiniteDifferenceCurl) {
  const TurbulenceField field;
  for (Vec3 x : sample_points(25)) {
    const auto d = jacobian(field, x, 7.0, 1e-5);
    const Vec3 curl{d[1].z - d[2].y, d[2].x - d[0].z, d[0].y - d[1].x};
    const Vec3 w = field.vorticity(x, 7.0);
    EXPECT_LT(norm(curl - w), 1e-6 * (1 + norm(w)));
  }
}

// The grid path (tabulated separable factors) against finite differences of the per-point
// velocity on a fine grid: |curl u| at the interior points of a 9³ patch with spacing 1/2048.
TEST(Turbulence, GridVorticityMagnitudeEqualsTheCurlOfTheVelocityOnAFineGrid) {
  const TurbulenceField field;
  const double h = 1.0 / 2048;
  for (Vec3 corner : {Vec3{0.1, 0.2, 0.3}, Vec3{0.6, 0.45, 0.8}, Vec3{0.9, 0.05, 0.5}}) {
    Grid g;
    g.dims = {9, 9, 9};
    g.origin = corner;
    g.spacing = {h, h, h};
    const int t = 11;
    const auto values = field.vorticity_magnitude(g, t);
    std::vector<Vec3> u(g.point_count());
    for (int k = 0; k < 9; ++k)
      for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i) u[g.index(i, j, k)] = field.velocity(g.position(i, j, k), t);
    double worst = 0, largest = 0;
    for (int k = 1; k < 8; ++k)
      for (int j = 1; j < 8; ++j)
        for (int i = 1; i < 8; ++i) {
          auto du = [&](int axis) {  // ∂u/∂x_axis, central difference on the grid
            const int di = axis == 0, dj = axis == 1, dk = axis == 2;
            return (0.5 / h) *
                   (u[g.index(i + di, j + dj, k + dk)] - u[g.index(i - di, j - dj, k - dk)]);
          };
          const Vec3 dx = du(0), dy = du(1), dz = du(2);
          const Vec3 curl{dy.z - dz.y, dz.x - dx.z, dx.y - dy.x};
          worst = std::max(worst, std::abs(norm(curl) - double(values[g.index(i, j, k)])));
          largest = std::max(largest, norm(curl));
        }
    ASSERT_GT(largest, 1.0);
    // Truncation error of the central difference: h² |k|³ |u| / 6 ≈ 4e-4 relative at k_max.
    EXPECT_LT(worst, 2e-3 * largest)
        << "patch at " << corner.x << " " << corner.y << " " << corner.z;
  }
}

TEST(Turbulence, GridPathEqualsPointwiseEvaluation) {
  const TurbulenceField field;
  const Grid g = unit_grid(13);
  const auto values = field.vorticity_magnitude(g, 4);
  for (int k = 0; k < 13; k += 3)
    for (int j = 0; j < 13; j += 2)
      for (int i = 0; i < 13; ++i) {
        const double w = norm(field.vorticity(g.position(i, j, k), 4));
        EXPECT_NEAR(values[g.index(i, j, k)], w, 1e-5 * (1 + w));  // float storage
      }
}

// Energy per shell divided by the shell's width follows k^(−5/3): least-squares slope in log-log.
TEST(Turbulence, ShellEnergiesFollowTheKolmogorovSpectrum) {
  TurbulenceOptions o;
  o.shells = 10;
  o.k_max = 64 * o.k_min;
  const TurbulenceField field(o);
  const double ratio = std::pow(o.k_max / o.k_min, 1.0 / o.shells);
  std::vector<double> lk, le;
  double total = 0;
  for (int n = 0; n < o.shells; ++n) {
    double e = 0, k = 0;
    for (int m = 0; m < o.modes_per_shell; ++m) {
      const FourierMode& mode = field.modes()[std::size_t(n * o.modes_per_shell + m)];
      const double a = norm(mode.amplitude);
      e += a * a / 2;
      k = norm(mode.k);
      // ê ⟂ k to rounding, the divergence-free construction.
      EXPECT_LT(std::abs(mode.k.x * mode.amplitude.x + mode.k.y * mode.amplitude.y +
                         mode.k.z * mode.amplitude.z),
                1e-12 * k * a);
    }
    total += e;
    const double lo = o.k_min * std::pow(ratio, n);
    lk.push_back(std::log(k));
    le.push_back(std::log(e / (lo * ratio - lo)));
  }
  EXPECT_NEAR(total, 1.0, 1e-12);  // ⟨|u|²⟩ = Σ a²/2 = 1
  const double n = double(lk.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < lk.size(); ++i) {
    sx += lk[i];
    sy += le[i];
    sxx += lk[i] * lk[i];
    sxy += lk[i] * le[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_NEAR(slope, -5.0 / 3.0, 0.02);
}

TEST(Turbulence, SameSeedSameBitsAnyThreadCount) {
  TurbulenceOptions o;
  o.seed = 7;
  const Grid g = unit_grid(20);
  set_default_threads(1);
  const auto a = TurbulenceField(o).vorticity_magnitude(g, 5);
  set_default_threads(2);
  const auto b = TurbulenceField(o).vorticity_magnitude(g, 5);
  set_default_threads(0);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0);
  o.seed = 8;
  const auto c = TurbulenceField(o).vorticity_magnitude(g, 5);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(float)), 0);
}

// Phases drift slowly: consecutive steps are close (relative RMS change of a few %), distant steps
// are not, and the field does change from step to step.
TEST(Turbulence, ConsecutiveStepsAreClose) {
  const TurbulenceField field;
  const Grid g = unit_grid(24);
  auto relative_change = [&](int t0, int t1) {
    const auto a = field.vorticity_magnitude(g, t0), b = field.vorticity_magnitude(g, t1);
    double d = 0, s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      d += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
      s += double(a[i]) * a[i];
    }
    return std::sqrt(d / s);
  };
  const double step = relative_change(40, 41), far = relative_change(40, 80);
  EXPECT_GT(step, 1e-3);
  EXPECT_LT(step, 0.1);
  EXPECT_GT(far, 5 * step);
}

TEST(Turbulence, RejectsBadOptions) {
  TurbulenceOptions o;
  o.k_max = o.k_min;
  EXPECT_THROW(TurbulenceField{o}, Error);
  o = {};
  o.shells = 0;
  EXPECT_THROW(TurbulenceField{o}, Error);
  o = {};
  o.drift = -1;
  EXPECT_THROW(TurbulenceField{o}, Error);
}

}  // namespace
}  // namespace funcvol
