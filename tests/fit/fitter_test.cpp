// Fitter: recovers known Gaussians, meets e_th on every point of a tornado step (checked by
// brute-force summation of the returned functions), keeps its residual bookkeeping equal to a
// recomputation, and gives bit-identical output for 1 and 2 threads.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "fit/unit_problem.h"
#include "funcvol/core/error.h"
#include "funcvol/core/parallel.h"
#include "funcvol/data/generators.h"
#include "funcvol/data/gradients.h"
#include "funcvol/data/turbulence.h"
#include "funcvol/fit/fitter.h"

using namespace funcvol;

namespace {

using test::on_unit_grid;
using test::Problem;
using test::tornado;

// Turbulence step 0 (data/turbulence.h): a smooth field.
Problem turbulence(int n) {
  return on_unit_grid(n, [](const Grid& g) {
    return TurbulenceField(TurbulenceOptions{}).vorticity_magnitude(g, 0);
  });
}

using test::brute_force;
using test::Errors;

std::vector<Gaussian> fit(const Problem& p, const FitOptions& o, FitReport* report = nullptr,
                          double* tracked_max = nullptr, double* tracked_rms = nullptr,
                          std::array<int, 3> grid = {0, 0, 0}) {
  Fitter f(p.x, p.y, p.grad, o, grid);
  EXPECT_EQ(f.on_grid(), grid[0] > 0);
  std::vector<Gaussian> out;
  FitReport r = f.run(out);
  if (report) *report = r;
  if (tracked_max) *tracked_max = f.residual_max();
  if (tracked_rms) *tracked_rms = f.residual_rms();
  return out;
}

}  // namespace

TEST(Fitter, RecoversThreeGaussians) {
  const Grid grid = unit_grid(24);
  const PointSet ps = PointSet::from_grid(grid);
  const std::vector<float> v = gaussians_field(ps, 0);
  const auto truth = moving_gaussians(0);
  double m = 0;
  for (float a : v) m = std::max(m, std::abs(double(a)));
  Problem p;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Vec3 x = ps.positions[i];
    p.x.push_back(x);
    p.y.push_back(v[i] / m);
    Vec3 g;
    for (const Gaussian& t : truth) g = g + t.gradient(x);
    p.grad.push_back(to_float((1 / m) * g));
  }
  FitOptions o;
  o.e_th = 0.01;
  FitReport report;
  const auto fns = fit(p, o, &report);
  EXPECT_EQ(report.status, FitStatus::Converged);
  EXPECT_LE(fns.size(), 6u);
  EXPECT_LT(brute_force(p, fns, o.cutoff).max, 0.01);
}

TEST(Fitter, TornadoMeetsThresholdEverywhereAndBookkeepingIsExact) {
  const Problem p = tornado(32);
  FitOptions o;
  FitReport report;
  double tracked_max = 0, tracked_rms = 0;
  const auto fns = fit(p, o, &report, &tracked_max, &tracked_rms);
  ASSERT_EQ(report.status, FitStatus::Converged);
  EXPECT_EQ(report.functions, fns.size());
  const Errors e = brute_force(p, fns, o.cutoff);
  EXPECT_LT(e.max, o.e_th);
  // The incrementally kept residual equals a from-scratch recomputation.
  EXPECT_NEAR(tracked_max, e.max, 1e-9);
  EXPECT_NEAR(tracked_rms, e.rms, 1e-9);
  EXPECT_NEAR(report.residual_max, e.max, 1e-9);
}

TEST(Fitter, SameOutputForOneAndTwoThreads) {
  const Problem p = tornado(16);
  // Also the oriented basis with H1: its 10-parameter sums and the rotated rows of joint fits.
  for (bool oriented : {false, true}) {
    FitOptions o;
    o.basis = oriented ? Basis::Oriented : Basis::Axis;
    set_default_threads(1);
    const auto a = fit(p, o);
    set_default_threads(2);
    const auto b = fit(p, o);
    set_default_threads(0);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 0u);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Gaussian)), 0) << oriented;
  }
}

TEST(Fitter, OnAGridSeparableUpdatesMeetThresholdAndBookkeepingIsExact) {
  // The separable (tabulated) residual updates against brute-force Gaussian::value sums.
  const Problem p = tornado(32);
  FitOptions o;
  FitReport grid_report, scattered_report;
  double tracked_max = 0, tracked_rms = 0;
  const auto fns = fit(p, o, &grid_report, &tracked_max, &tracked_rms, {32, 32, 32});
  ASSERT_EQ(grid_report.status, FitStatus::Converged);
  const Errors e = brute_force(p, fns, o.cutoff);
  EXPECT_LT(e.max, o.e_th);
  EXPECT_NEAR(tracked_max, e.max, 1e-9);
  EXPECT_NEAR(tracked_rms, e.rms, 1e-9);
  // Rounding differs from the direct path, the result hardly.
  const auto direct = fit(p, o, &scattered_report);
  EXPECT_NEAR(double(fns.size()), double(direct.size()), 0.1 * double(direct.size()));
}

TEST(Fitter, GridLayoutIsCheckedNotTrusted) {
  Problem p = tornado(16);
  FitOptions o;
  EXPECT_TRUE(Fitter(p.x, p.y, p.grad, o, {16, 16, 16}).on_grid());
  EXPECT_FALSE(Fitter(p.x, p.y, p.grad, o, {8, 32, 16}).on_grid());   // other dimensions
  EXPECT_FALSE(Fitter(p.x, p.y, p.grad, o, {16, 16, 15}).on_grid());  // other count
  p.x[1000].y += 1e-12;                                               // one point off its line
  EXPECT_FALSE(Fitter(p.x, p.y, p.grad, o, {16, 16, 16}).on_grid());
  // Many blocks checked by two threads: one point off in any of them is found.
  Problem q = tornado(32);
  set_default_threads(2);
  for (std::size_t bad : {std::size_t(5000), std::size_t(17000), std::size_t(32767)}) {
    Problem r = q;
    r.x[bad].z += 1e-12;
    EXPECT_FALSE(Fitter(r.x, r.y, r.grad, o, {32, 32, 32}).on_grid()) << bad;
  }
  EXPECT_TRUE(Fitter(q.x, q.y, q.grad, o, {32, 32, 32}).on_grid());
  set_default_threads(0);
}

TEST(Fitter, OnAGridSameOutputForOneAndTwoThreads) {
  const Problem p = tornado(16);
  FitOptions o;
  set_default_threads(1);
  const auto a = fit(p, o, nullptr, nullptr, nullptr, {16, 16, 16});
  set_default_threads(2);
  const auto b = fit(p, o, nullptr, nullptr, nullptr, {16, 16, 16});
  set_default_threads(0);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 0u);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Gaussian)), 0);
}

TEST(Fitter, CoarseToFineMeetsThresholdEverywhereOnGridsAndScatteredPoints) {
  // Coarse levels fit a subsample first; the threshold must still hold on every point, checked
  // by brute force, and the incremental residual must equal a recomputation.
  const Problem p = turbulence(32);
  FitOptions o;
  o.coarse_levels = 1;  // 16³ first
  for (std::array<int, 3> grid : {std::array<int, 3>{32, 32, 32}, std::array<int, 3>{0, 0, 0}}) {
    FitReport report;
    double tracked_max = 0, tracked_rms = 0;
    const auto fns = fit(p, o, &report, &tracked_max, &tracked_rms, grid);
    ASSERT_EQ(report.status, FitStatus::Converged);
    EXPECT_EQ(report.functions, fns.size());
    const Errors e = brute_force(p, fns, o.cutoff);
    EXPECT_LT(e.max, o.e_th) << (grid[0] ? "grid" : "scattered");
    EXPECT_NEAR(tracked_max, e.max, 1e-9);
    EXPECT_NEAR(tracked_rms, e.rms, 1e-9);
  }
}

TEST(Fitter, CoarseToFineSameOutputForOneAndTwoThreads) {
  const Problem p = turbulence(32);
  FitOptions o;
  o.coarse_levels = 1;
  set_default_threads(1);
  const auto a = fit(p, o, nullptr, nullptr, nullptr, {32, 32, 32});
  set_default_threads(2);
  const auto b = fit(p, o, nullptr, nullptr, nullptr, {32, 32, 32});
  set_default_threads(0);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Gaussian)), 0);
}

TEST(Fitter, CoarseLevelsOutOfRangeAreRejected) {
  FitOptions o;
  o.coarse_levels = 7;
  EXPECT_THROW(o.validate(), Error);
  o.coarse_levels = -1;
  EXPECT_THROW(o.validate(), Error);
}

// The oriented basis (FitOptions::basis = Basis::Oriented): e_th on every point by brute force
// (Gaussian::value with the rotation), exact bookkeeping, functions actually rotated, and fewer of
// them than axis-aligned on the tornado's tilted shell (measured: 246 against 438 with L2).
TEST(Fitter, OrientedMeetsThresholdEverywhereWithFewerFunctions) {
  const Problem p = tornado(32);
  for (bool grid : {false, true}) {
    FitOptions o;
    o.norm = Norm::L2;
    o.basis = Basis::Oriented;
    FitReport report;
    double tracked_max = 0, tracked_rms = 0;
    const std::array<int, 3> dims =
        grid ? std::array<int, 3>{32, 32, 32} : std::array<int, 3>{0, 0, 0};
    const auto fns = fit(p, o, &report, &tracked_max, &tracked_rms, dims);
    ASSERT_EQ(report.status, FitStatus::Converged);
    const Errors e = brute_force(p, fns, o.cutoff);
    EXPECT_LT(e.max, o.e_th);
    EXPECT_NEAR(tracked_max, e.max, 1e-9);
    EXPECT_NEAR(tracked_rms, e.rms, 1e-9);
    std::size_t rotated = 0;
    for (const Gaussian& g : fns) rotated += !g.axis_aligned();
    EXPECT_GT(rotated, fns.size() / 4);
    FitOptions axis = o;
    axis.basis = Basis::Axis;
    EXPECT_LT(fns.size(), 0.8 * double(fit(p, axis, nullptr, nullptr, nullptr, dims).size()));
  }
}

TEST(Fitter, TrySwapRefusesWhatBreaksTheBoundAndLeavesTheResidualExactly) {
  const Problem p = tornado(16);
  FitOptions o;
  Fitter f(p.x, p.y, p.grad, o);
  std::vector<Gaussian> fns;
  f.run(fns);
  ASSERT_TRUE(f.converged());
  const std::vector<double> r0(f.field().residual().begin(), f.field().residual().end());
  // Doubling a function's weight puts points over e_th where it reaches: refused, untouched.
  Gaussian doubled = fns[0];
  doubled.weight *= 2;
  EXPECT_FALSE(f.try_swap(fns[0], doubled, 1e300));
  EXPECT_EQ(std::memcmp(f.field().residual().data(), r0.data(), r0.size() * sizeof(double)), 0);
  // The same function again: taken, and the bookkeeping stays exact.
  EXPECT_TRUE(f.try_swap(fns[0], fns[0], 1e-12));  // (r + φ − φ may differ from r in the last bit)
  const Errors e = brute_force(p, fns, o.cutoff);
  EXPECT_LT(e.max, o.e_th);
  EXPECT_NEAR(f.residual_max(), e.max, 1e-9);
}
