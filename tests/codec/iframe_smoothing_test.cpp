// I-frame smoothing: on a tornado step fitted alone, with the error the step before left, the
// added functions keep every point under e_th by brute-force summation, lower max |e(t) − e(t − 1)|
// (measured by brute force too) and never raise any point's above the max before; the cap and a
// fit that missed e_th are honoured. In the encoder, the I-frame after a group of P-frames on the
// same points jumps less with smoothing than without, and everything before it is unchanged;
// points that moved are not smoothed against; on slowly moving
// Gaussians an I-frame continues its group (mode 2), still decodable alone.
#include "funcvol/codec/iframe_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fit/unit_problem.h"
#include "funcvol/codec/temporal_encoder.h"
#include "funcvol/data/generators.h"
#include "funcvol/fit/fitter.h"

namespace funcvol {
namespace {

using test::brute_force;
using test::Problem;

FitOptions quantised() {
  FitOptions o;
  o.quant_budget = 0.5;
  return o;
}

// r at every point of p (input order) after the truncated sum of fns.
std::vector<double> residual(const Problem& p, const std::vector<Gaussian>& fns, double cutoff) {
  std::vector<double> r(p.x.size());
  for (std::size_t i = 0; i < p.x.size(); ++i) {
    double f = 0;
    for (const Gaussian& g : fns)
      if (g.support(cutoff).contains(p.x[i])) f += g.value(p.x[i]);
    r[i] = p.y[i] - f;
  }
  return r;
}

struct Case {
  Problem step;
  std::vector<float> previous;  // e(t − 1) at the same points
  std::vector<Gaussian> fit;    // step t fitted alone
};

// Tornado steps 0 and 1 on 18³, each fitted alone: e(0) is the error step 1's I-frame follows.
Case tornado_case() {
  const FitOptions o = quantised();
  Case c;
  const Problem before =
      test::on_unit_grid(18, [](const Grid& g) { return tornado_magnitude(g.dims[0], 0); });
  c.step = test::on_unit_grid(18, [](const Grid& g) { return tornado_magnitude(g.dims[0], 1); });
  Fitter first(before.x, before.y, before.grad, o);
  std::vector<Gaussian> fns;
  first.run(fns);
  for (double r : residual(before, fns, o.cutoff)) c.previous.push_back(float(r));
  return c;
}

double max_difference(const std::vector<double>& r, const std::vector<float>& previous) {
  double d = 0;
  for (std::size_t i = 0; i < r.size(); ++i) d = std::max(d, std::abs(r[i] - previous[i]));
  return d;
}

TEST(IFrameSmoothing, LowersTheJumpAndKeepsTheBoundOnEveryPoint) {
  const FitOptions o = quantised();
  Case c = tornado_case();
  Fitter fitter(c.step.x, c.step.y, c.step.grad, o);
  fitter.run(c.fit);
  ASSERT_TRUE(fitter.converged());
  const std::vector<double> before = residual(c.step, c.fit, o.cutoff);
  const double d_before = max_difference(before, c.previous);
  const double target = 0.7 * d_before;
  std::vector<Gaussian> added;
  const SmoothingReport report = smooth_iframe(fitter, c.previous, 1.0, target, 1000, added);
  EXPECT_NEAR(report.d_before, d_before, 1e-6);
  ASSERT_GT(report.functions, 0u) << report.summary();
  EXPECT_EQ(report.functions, added.size());
  EXPECT_LT(report.over_after, report.over_before);
  for (const Gaussian& g : added) EXPECT_EQ(fitter.snap(g).weight, g.weight);
  std::vector<Gaussian> all = c.fit;
  all.insert(all.end(), added.begin(), added.end());
  EXPECT_LT(brute_force(c.step, all, o.cutoff).max, o.e_th);
  const std::vector<double> after = residual(c.step, all, o.cutoff);
  const double d_after = max_difference(after, c.previous);
  EXPECT_NEAR(report.d_after, d_after, 1e-6);
  EXPECT_LT(d_after, d_before);
  std::size_t over = 0;
  for (std::size_t i = 0; i < after.size(); ++i)
    over += std::abs(after[i] - c.previous[i]) > target;
  EXPECT_EQ(over, report.over_after);
  EXPECT_NEAR(fitter.residual_max(), brute_force(c.step, all, o.cutoff).max, 1e-9);
  // e(t − 1) given in other units (twice the fit's, as 2·e): the same functions.
  Fitter again(c.step.x, c.step.y, c.step.grad, o);
  std::vector<Gaussian> fit_again;
  again.run(fit_again);
  std::vector<float> doubled;
  for (float e : c.previous) doubled.push_back(2 * e);
  std::vector<Gaussian> added_again;
  (void)smooth_iframe(again, doubled, 2.0, target, 1000, added_again);
  ASSERT_EQ(added_again.size(), added.size());
  for (std::size_t j = 0; j < added.size(); ++j) EXPECT_EQ(added_again[j].center, added[j].center);
}

TEST(IFrameSmoothing, AddsAtMostTheCapAndNothingToAFitThatMissedTheBound) {
  const FitOptions o = quantised();
  Case c = tornado_case();
  Fitter fitter(c.step.x, c.step.y, c.step.grad, o);
  fitter.run(c.fit);
  std::vector<Gaussian> added;
  const double d = smooth_iframe(fitter, c.previous, 1.0, 1e-3, 0, added).d_before;
  EXPECT_TRUE(added.empty());
  (void)smooth_iframe(fitter, c.previous, 1.0, 0.5 * d, 2, added);
  EXPECT_LE(added.size(), 2u);
  FitOptions capped = o;
  capped.max_functions = 3;  // stops far over e_th
  Fitter short_fit(c.step.x, c.step.y, c.step.grad, capped);
  std::vector<Gaussian> few;
  short_fit.run(few);
  ASSERT_FALSE(short_fit.converged());
  added.clear();
  const SmoothingReport none = smooth_iframe(short_fit, c.previous, 1.0, 1e-3, 1000, added);
  EXPECT_TRUE(added.empty());
  EXPECT_EQ(none.functions, 0u);
  EXPECT_EQ(none.d_after, none.d_before);
}

// A series on 16³ encoded by a TemporalEncoder with smoothing on or off, and what its frames
// decode to.
class SmoothedSeries : public ::testing::Test {
 protected:
  void make(int count, std::vector<float> (*values)(const PointSet&, int)) {
    for (int t = 0; t < count; ++t) {
      Samples s;
      s.points = points_;
      s.time = t;
      s.values = values(*points_, t);
      steps_.push_back(s);
    }
  }
  Sequence encode(int gof, bool smooth) const {
    EncodeOptions options;
    options.settings.normalize = Normalize::Max;
    options.settings.gof = gof;
    options.smooth_iframes = smooth;
    TemporalEncoder encoder(domain_, options);
    Sequence seq;
    seq.info.domain = domain_;
    seq.info.settings = options.settings;
    for (const Samples& s : steps_) seq.frames.push_back(encoder.encode(s));
    return seq;
  }
  // e(t) in units of step t's max, from the frames alone.
  std::vector<double> errors(const Sequence& seq, std::size_t t) const {
    const std::vector<double> f = seq.evaluate(t, points_->positions);
    const double m = *std::max_element(steps_[t].values.begin(), steps_[t].values.end());
    std::vector<double> e(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) e[i] = (steps_[t].values[i] - f[i]) / m;
    return e;
  }
  // D(t) = max |e(t) − e(t − 1)|.
  double jump(const Sequence& seq, std::size_t t) const {
    const std::vector<double> a = errors(seq, t - 1), b = errors(seq, t);
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(b[i] - a[i]));
    return d;
  }
  void expect_every_step_meets_the_bound(const Sequence& seq) const {
    for (std::size_t t = 0; t < steps_.size(); ++t) {
      double worst = 0;
      for (double e : errors(seq, t)) worst = std::max(worst, std::abs(e));
      EXPECT_LT(worst, seq.info.settings.e_th) << "step " << t;
    }
  }
  std::shared_ptr<PointSet> points_ =
      std::make_shared<PointSet>(PointSet::from_grid(unit_grid(16)));
  Domain domain_ = Domain::fit(points_->bounds());
  std::vector<Samples> steps_;
};

// The tornado over steps 0–2 with GOF 2: step 2's I-frame follows e(1), the same with and
// without smoothing (the frames before it are equal), and jumps less with it; every step still
// meets e_th from the frames alone. Equal points in another object each step (as a reader that
// makes one per step) are still the same points; points that moved are not, and their I-frame is
// fitted alone.
TEST_F(SmoothedSeries, TheEncoderSmoothsAnIFrameAfterPFramesOnTheSamePoints) {
  make(3, [](const PointSet& p, int t) { return tornado_magnitude(p.grid->dims[0], t); });
  const Sequence on = encode(2, true), off = encode(2, false);
  auto expect_same_frame = [](const Frame& a, const Frame& b) {
    ASSERT_EQ(a.functions.size(), b.functions.size());
    for (std::size_t j = 0; j < a.functions.size(); ++j)
      EXPECT_EQ(a.functions[j].center, b.functions[j].center);
  };
  for (std::size_t t = 0; t < 2; ++t) expect_same_frame(on.frames[t], off.frames[t]);
  ASSERT_EQ(on.frames[1].type, FrameType::P);
  ASSERT_EQ(on.frames[2].type, FrameType::I);
  EXPECT_GT(on.frames[2].functions.size(), off.frames[2].functions.size());
  EXPECT_LT(jump(on, 2), jump(off, 2));
  expect_every_step_meets_the_bound(on);
  expect_every_step_meets_the_bound(off);

  for (Samples& s : steps_) s.points = std::make_shared<PointSet>(*points_);
  expect_same_frame(encode(2, true).frames[2], on.frames[2]);
  // Step 2 on points moved by up to a sixth of the spacing: not step 1's, so no smoothing.
  auto moved = std::make_shared<PointSet>(*points_);
  for (Vec3& x : moved->positions) x.x = 0.99 * x.x + 0.005;
  moved->grid.reset();
  steps_[2].points = moved;
  expect_same_frame(encode(2, true).frames[2], encode(2, false).frames[2]);
}

// `gen gaussians` with GOF 3: an I-frame at step 3, 6 or 9 continues f(t − 1) (mode 2 in the
// group's units) where that jumps less for at most 25 % more bytes; with smoothing off all are
// fresh (mode 3). Every step meets e_th from the frames alone, and each I-frame decodes alone.
TEST_F(SmoothedSeries, ASlowSeriesMayContinueItsGroupAtAnIFrame) {
  make(10, gaussians_field);
  const Sequence on = encode(3, true), off = encode(3, false);
  bool continued = false;
  for (std::size_t t : {3u, 6u, 9u}) {
    ASSERT_EQ(on.frames[t].type, FrameType::I);
    EXPECT_EQ(off.frames[t].mode, Mode::Independent);
    continued = continued || on.frames[t].mode == Mode::Reoptimise;
  }
  EXPECT_TRUE(continued);
  expect_every_step_meets_the_bound(on);
  expect_every_step_meets_the_bound(off);
  for (std::size_t t : {3u, 6u, 9u}) {  // the sequence of just that frame evaluates the same
    Sequence alone;
    alone.info = on.info;
    alone.frames = {on.frames[t]};
    EXPECT_EQ(alone.evaluate(0, points_->positions), on.evaluate(t, points_->positions));
  }
}

}  // namespace
}  // namespace funcvol
