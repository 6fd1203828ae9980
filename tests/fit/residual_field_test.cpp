// ResidualField: the residual it keeps equals target − Σφ summed by brute force (Gaussian::value
// on every point, input order) after adds and removals, on grids (separable updates) and scattered
// points; several terms in one pass give the same r as one by one; save/restore puts back the
// exact bits; a trial predicts what apply stores; residual_max and the window gathering agree with
// a scan of all points; the grid layout is used only where it holds; FitOptions rejects absurd
// settings by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "funcvol/core/error.h"
#include "funcvol/fit/fit_options.h"
#include "funcvol/fit/residual_field.h"

using namespace funcvol;

namespace {

struct Points {
  std::vector<Vec3> x;
  std::vector<double> y;
  std::vector<Vec3f> grad;
  std::array<int, 3> dims{0, 0, 0};
};

// An n×n×n grid of the unit cube (x fastest), or as many random points; y a smooth field.
Points make_points(int n, bool grid) {
  Points p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const std::size_t count = std::size_t(n) * std::size_t(n) * std::size_t(n);
  for (std::size_t i = 0; i < count; ++i) {
    Vec3 x;
    if (grid) {
      const std::size_t m = std::size_t(n);
      x = {double(i % m) / (n - 1), double((i / m) % m) / (n - 1), double(i / (m * m)) / (n - 1)};
    } else {
      x = {u(rng), u(rng), u(rng)};
    }
    p.x.push_back(x);
    p.y.push_back(0.5 * std::sin(3 * x.x) * std::cos(2 * x.y) + 0.2 * x.z);
    p.grad.push_back({float(1.5 * std::cos(3 * x.x) * std::cos(2 * x.y)),
                      float(-std::sin(3 * x.x) * std::sin(2 * x.y)), 0.2f});
  }
  if (grid) p.dims = {n, n, n};
  return p;
}

std::vector<Gaussian> some_functions() {
  std::vector<Gaussian> g;
  g.push_back({0.4f, {0.3f, 0.4f, 0.5f}, {0.08f, 0.12f, 0.1f}});
  g.push_back({-0.25f, {0.6f, 0.55f, 0.45f}, {0.15f, 0.05f, 0.09f}});
  g.push_back({0.1f, {0.9f, 0.1f, 0.2f}, {0.2f, 0.2f, 0.05f}});
  Gaussian rotated{0.3f, {0.5f, 0.5f, 0.5f}, {0.05f, 0.15f, 0.08f}};
  rotated.rotation = Quatf{0.9238795f, 0.f, 0.3826834f, 0.f};  // 45° about y
  g.push_back(rotated);
  return g;
}

// r at input point i by brute force: y_i − Σ_j λ_j φ_j(x_i) over the functions reaching x_i.
std::vector<double> brute_residual(const Points& p, const std::vector<Gaussian>& fns) {
  std::vector<double> r(p.y);
  for (const Gaussian& g : fns) {
    const Box3 s = g.support(kDefaultCutoff);
    for (std::size_t i = 0; i < p.x.size(); ++i)
      if (s.contains(p.x[i])) r[i] -= g.value(p.x[i]);
  }
  return r;
}

// The field's residual, back in input order.
std::vector<double> input_order(const ResidualField& f) {
  std::vector<double> r(f.size());
  const auto& order = f.index().order();
  for (std::size_t k = 0; k < f.size(); ++k) r[order[k]] = f.residual()[k];
  return r;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

TEST(ResidualField, AddAndRemoveMatchBruteForceOnGridAndScatteredPoints) {
  for (bool grid : {true, false}) {
    const Points p = make_points(20, grid);
    ResidualField f(p.x, p.y, p.grad, Norm::H1, kDefaultCutoff, p.dims);
    EXPECT_EQ(f.on_grid(), grid);
    EXPECT_EQ(max_diff(input_order(f), p.y), 0.0);  // the permutation loses nothing
    const std::vector<Gaussian> fns = some_functions();
    for (const Gaussian& g : fns) f.add(g);
    // A few ulp per term: the separable tables differ from Gaussian::value by rounding only.
    EXPECT_LT(max_diff(input_order(f), brute_residual(p, fns)), 1e-12) << grid;
    EXPECT_GT(max_diff(input_order(f), p.y), 0.01) << grid;  // the functions did reach points
    for (const Gaussian& g : fns) f.apply(g, -1.0);
    EXPECT_LT(max_diff(input_order(f), p.y), 1e-12) << grid;
  }
}

TEST(ResidualField, SeveralTermsInOnePassGiveTheSameResidualAsOneByOne) {
  for (bool grid : {true, false}) {
    const Points p = make_points(16, grid);
    ResidualField one(p.x, p.y, p.grad, Norm::H1, kDefaultCutoff, p.dims);
    ResidualField all(p.x, p.y, p.grad, Norm::H1, kDefaultCutoff, p.dims);
    std::vector<ResidualField::Term> terms;
    const std::vector<Gaussian> fns = some_functions();
    for (std::size_t j = 0; j < fns.size(); ++j) {
      const double sign = j % 2 ? -1.0 : 1.0;
      terms.push_back({fns[j], sign});
      one.apply(fns[j], sign);
    }
    all.apply(terms);
    ASSERT_EQ(one.size(), all.size());
    EXPECT_EQ(
        std::memcmp(one.residual().data(), all.residual().data(), one.size() * sizeof(double)), 0)
        << grid;
    // ∇r is rounded to float once in one pass and per term one by one.
    for (std::size_t k = 0; k < one.size(); ++k)
      for (int a = 0; a < 3; ++a) ASSERT_NEAR(one.gradients()[k][a], all.gradients()[k][a], 1e-5);
    EXPECT_EQ(one.residual_max(), all.residual_max());
  }
}

TEST(ResidualField, ATrialPredictsWhatApplyStoresAndChangesNothing) {
  for (bool grid : {true, false}) {
    // 32³ points: the swap of a wide function reaches more than 20,000 of them (the parallel
    // path); the narrow one's fewer (the serial path).
    const Points p = make_points(32, grid);
    ResidualField f(p.x, p.y, p.grad, Norm::H1, kDefaultCutoff, p.dims);
    const std::vector<Gaussian> fns = some_functions();
    for (const Gaussian& g : fns) f.add(g);
    Gaussian wide = fns[2];
    wide.sigma = {0.5f, 0.5f, 0.5f};
    Gaussian moved = fns[0];
    moved.center = {0.32f, 0.41f, 0.47f};
    for (const auto& [old, now] : {std::pair{fns[2], wide}, std::pair{fns[0], moved}}) {
      const std::vector<double> before(f.residual().begin(), f.residual().end());
      const ResidualField::Term terms[2] = {{old, -1.0}, {now, 1.0}};
      const ResidualField::Trial t = f.trial(terms);
      // Asked to stop below the max, it says so (max_abs ≥ the limit) and changes nothing either.
      EXPECT_GE(f.trial(terms, 0.5 * t.max_abs).max_abs, 0.5 * t.max_abs);
      EXPECT_EQ(f.trial(terms, 2 * t.max_abs).max_abs, t.max_abs);
      EXPECT_EQ(std::memcmp(f.residual().data(), before.data(), before.size() * sizeof(double)), 0);
      f.apply(terms);
      // Over the points either reaches (the only ones apply changes): the same max and Σ r².
      const Box3 a = old.support(kDefaultCutoff), b = now.support(kDefaultCutoff);
      double max = 0, change = 0;
      for (std::size_t k = 0; k < f.size(); ++k) {
        const Vec3 x = f.positions()[k];
        if (!a.contains(x) && !b.contains(x)) {
          EXPECT_EQ(f.residual()[k], before[k]);
          continue;
        }
        max = std::max(max, std::abs(f.residual()[k]));
        change += f.residual()[k] * f.residual()[k] - before[k] * before[k];
      }
      EXPECT_EQ(t.max_abs, max) << grid;
      EXPECT_NEAR(t.sum_sq_change, change, 1e-9 * (1 + std::abs(change))) << grid;
      EXPECT_GT(std::abs(change), 1e-6) << grid;  // the swap did change the residual
    }
  }
}

TEST(ResidualField, ResidualMaxAndTopAgreeWithAScanOfAllPoints) {
  const Points p = make_points(18, false);
  ResidualField f(p.x, p.y, {}, Norm::L2, kDefaultCutoff);
  EXPECT_TRUE(f.gradients().empty());
  for (const Gaussian& g : some_functions()) {
    f.add(g);
    double m = 0, sum = 0;
    for (double r : f.residual()) {
      m = std::max(m, std::abs(r));
      sum += r * r;
    }
    EXPECT_EQ(f.residual_max(), m);
    EXPECT_EQ(std::abs(f.residual()[f.top().point]), m);
    EXPECT_NEAR(f.residual_rms(), std::sqrt(sum / double(f.size())), 1e-12);
  }
}

TEST(ResidualField, SaveAndRestorePutBackTheExactBits) {
  const Points p = make_points(16, true);
  ResidualField f(p.x, p.y, p.grad, Norm::H1, kDefaultCutoff, p.dims);
  const std::vector<Gaussian> fns = some_functions();
  f.add(fns[0]);
  const std::vector<double> r(f.residual().begin(), f.residual().end());
  const std::vector<Vec3f> g(f.gradients().begin(), f.gradients().end());
  const double max_before = f.residual_max();
  const ResidualField::Saved saved = f.save(Box3{{0, 0, 0}, {1, 1, 1}});
  f.add(fns[1]);
  f.apply(fns[0], -1.0);
  EXPECT_NE(std::memcmp(r.data(), f.residual().data(), r.size() * sizeof(double)), 0);
  double m = 0;
  for (double v : f.residual()) m = std::max(m, std::abs(v));
  EXPECT_EQ(f.max_abs(saved), m);  // the box held every point
  f.restore(saved);
  EXPECT_EQ(std::memcmp(r.data(), f.residual().data(), r.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(g.data(), f.gradients().data(), g.size() * sizeof(Vec3f)), 0);
  EXPECT_EQ(f.residual_max(), max_before);
}

TEST(ResidualField, GatherHoldsExactlyThePointsOfTheWindow) {
  const Points p = make_points(20, false);
  ResidualField f(p.x, p.y, p.grad, Norm::H1, kDefaultCutoff);
  const Box3 window{{0.2, 0.3, 0.1}, {0.5, 0.45, 0.7}};
  std::vector<WindowPoint> points;
  const double m = f.gather(window, points);
  std::size_t count = 0;
  double brute_max = 0, brute_sum = 0, sum = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    if (window.contains(p.x[i])) {
      ++count;
      brute_max = std::max(brute_max, std::abs(p.y[i]));
      brute_sum += p.y[i];
    }
  for (const WindowPoint& w : points) {
    EXPECT_TRUE(window.contains(w.x));
    sum += w.r;
  }
  EXPECT_GT(count, 0u);
  EXPECT_EQ(points.size(), count);
  EXPECT_EQ(m, brute_max);
  EXPECT_NEAR(sum, brute_sum, 1e-9);
}

TEST(ResidualField, GatherUnionAddsBackTheFunctionsOfEachBox) {
  const Points p = make_points(16, true);
  ResidualField f(p.x, p.y, p.grad, Norm::H1, kDefaultCutoff, p.dims);
  const std::vector<Gaussian> fns = some_functions();
  for (const Gaussian& g : fns) f.add(g);
  // Taking out fns[0] and fns[1] over their supports: r as if only fns[2], fns[3] had been added.
  const std::vector<Box3> boxes{fns[0].support(kDefaultCutoff), fns[1].support(kDefaultCutoff)};
  Box3 all;
  for (const Box3& b : boxes) {
    all.expand(b.lo);
    all.expand(b.hi);
  }
  const std::vector<const Gaussian*> taken{&fns[0], &fns[1]};
  std::vector<WindowPoint> points;
  f.gather_union(all, boxes, taken, 0, points);
  const std::vector<double> rest = brute_residual(p, {fns[2], fns[3]});
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.x.size(); ++i)
    count += boxes[0].contains(p.x[i]) || boxes[1].contains(p.x[i]);
  ASSERT_EQ(points.size(), count);
  for (const WindowPoint& w : points) {
    std::size_t i = 0;
    while (!(p.x[i].x == w.x.x && p.x[i].y == w.x.y && p.x[i].z == w.x.z)) ++i;
    ASSERT_NEAR(w.r, rest[i], 1e-12);
  }
  // With a limit, every stride-th point: at most `limit` remain.
  f.gather_union(all, boxes, taken, 100, points);
  EXPECT_LE(points.size(), 100u);
  EXPECT_GE(points.size(), 50u);
}

TEST(ResidualField, GridLayoutIsUsedOnlyWhereItHolds) {
  Points p = make_points(12, true);
  EXPECT_TRUE(ResidualField(p.x, p.y, {}, Norm::L2, kDefaultCutoff, p.dims).on_grid());
  EXPECT_FALSE(ResidualField(p.x, p.y, {}, Norm::L2, kDefaultCutoff, {12, 12, 11}).on_grid());
  p.x[100].y += 1e-9;  // one point off its grid line
  EXPECT_FALSE(ResidualField(p.x, p.y, {}, Norm::L2, kDefaultCutoff, p.dims).on_grid());
}

TEST(ResidualField, InputsOfDifferentCountsAreRejected) {
  const Points p = make_points(8, false);
  std::vector<double> short_y(p.y.begin(), p.y.end() - 1);
  EXPECT_THROW(ResidualField(p.x, short_y, p.grad, Norm::H1, kDefaultCutoff), Error);
  EXPECT_THROW(ResidualField(p.x, p.y, {}, Norm::H1, kDefaultCutoff), Error);  // H1 needs ∇Y
}

TEST(FitOptions, AbsurdSettingsAndTuningAreRejectedByName) {
  auto option_of = [](const FitOptions& o) -> std::string {
    try {
      o.validate();
    } catch (const OptionError& e) {
      return e.option();
    }
    return "";
  };
  EXPECT_EQ(option_of(FitOptions{}), "");
  FitOptions o;
  o.e_th = 1.5;
  EXPECT_EQ(option_of(o), "e_th");
  o = {};
  o.cutoff = 0.06;
  EXPECT_EQ(option_of(o), "cutoff");
  o = {};
  o.coarse_levels = 7;
  EXPECT_EQ(option_of(o), "coarse_levels");
  o = {};
  o.tuning.window_scale = 0.5;
  EXPECT_EQ(option_of(o), "window_scale");
  o = {};
  o.tuning.joint_neighbours = 33;
  EXPECT_EQ(option_of(o), "joint_neighbours");
  o = {};
  o.tuning.joint_iterations = 0;
  EXPECT_EQ(option_of(o), "joint_iterations");
}
