// Continuous time (codec/continuous_time.h): at a step's time the field is that step's, bit for
// bit; between steps of a group, functions an update frame moves move (and beat linear
// interpolation of decoded steps on a moving Gaussian, against the analytic field); appended
// functions fade in, so a residual frame's in-between is exactly the linear blend of its two
// steps; across an I-frame the steps blend; times outside the series or not increasing are
// errors.
#include "funcvol/codec/continuous_time.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/temporal_encoder.h"
#include "funcvol/core/error.h"
#include "funcvol/core/quantiser.h"
#include "funcvol/data/generators.h"

namespace funcvol {
namespace {

// One Gaussian drifting along x, 0.03 per unit of time, on a 16³ grid: its analytic value at
// any time is known.
Gaussian drifting(double time) {
  return {1.0f, {float(0.35 + 0.03 * time), 0.5f, 0.5f}, {0.15f, 0.12f, 0.2f}};
}

struct Drift {
  std::shared_ptr<PointSet> points = std::make_shared<PointSet>(PointSet::from_grid(unit_grid(16)));
  Sequence seq;
  explicit Drift(int steps, int gof) {
    EncodeOptions options;
    options.settings.normalize = Normalize::Max;
    options.settings.gof = gof;
    seq.info.domain = Domain::fit(points->bounds());
    seq.info.settings = options.settings;
    TemporalEncoder encoder(seq.info.domain, options);
    for (int t = 0; t < steps; ++t) seq.frames.push_back(encoder.encode(step(t)));
  }
  std::vector<double> truth(double time) const {
    const Gaussian g = drifting(time);
    std::vector<double> v;
    for (const Vec3& p : points->positions) v.push_back(g.value(p));
    return v;
  }
  Samples step(int t) const {
    Samples s;
    s.points = points;
    s.time = t;
    for (double v : truth(t)) s.values.push_back(float(v));
    return s;
  }
};

TEST(ContinuousTime, AtAStepsTimeItIsThatStepBitForBit) {
  const Drift d(9, 4);
  for (std::size_t t = 0; t < d.seq.size(); ++t) {
    const std::vector<double> a = evaluate_at_time(d.seq, double(t), d.points->positions);
    const std::vector<double> b = d.seq.evaluate(t, d.points->positions);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << "step " << t;
  }
}

TEST(ContinuousTime, AMovingFunctionMovesAndBeatsBlendingTheDecodedSteps) {
  const Drift d(6, 16);
  double moved = 0, blended = 0;
  std::size_t updates = 0;
  for (std::size_t t = 0; t + 1 < d.seq.size(); ++t) {
    if (d.seq.frames[t + 1].mode != Mode::Update) continue;
    ++updates;
    const double half = double(t) + 0.5;
    const auto at = evaluate_at_time(d.seq, half, d.points->positions);
    const auto a = d.seq.evaluate(t, d.points->positions);
    const auto b = d.seq.evaluate(t + 1, d.points->positions);
    const auto y = d.truth(half);
    for (std::size_t i = 0; i < y.size(); ++i) {
      moved += (at[i] - y[i]) * (at[i] - y[i]);
      const double lin = 0.5 * (a[i] + b[i]);
      blended += (lin - y[i]) * (lin - y[i]);
    }
  }
  ASSERT_GT(updates, 0u) << "no update frame: nothing moved";
  std::printf("RMS at t + 1/2 over %zu update frames: moved %.5f, blended %.5f\n", updates,
              std::sqrt(moved / double(updates * d.points->size())),
              std::sqrt(blended / double(updates * d.points->size())));
  EXPECT_LT(moved, blended);
}

// Hand-made frames: an I-frame, a residual P-frame, then a new I-frame.
Sequence three_frames() {
  Sequence s;
  s.info.domain = Domain{{0, 0, 0}, 1};
  Frame i0;
  i0.time = 0;
  i0.offset = 0.5;
  i0.scale = 2;
  i0.functions = {{0.8f, {0.3f, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f}}};
  Frame p1;
  p1.type = FrameType::P;
  p1.mode = Mode::Residual;
  p1.time = 2;
  p1.functions = {{0.3f, {0.7f, 0.4f, 0.5f}, {0.08f, 0.1f, 0.1f}}};
  Frame i2;
  i2.time = 3;
  i2.offset = 0.25;
  i2.scale = 3;
  i2.functions = {{0.6f, {0.5f, 0.5f, 0.4f}, {0.2f, 0.1f, 0.1f}}};
  s.frames = {i0, p1, i2};
  return s;
}

TEST(ContinuousTime, AppendedFunctionsFadeInAndIFramesBlend) {
  const Sequence s = three_frames();
  std::vector<Vec3> points;
  for (int i = 0; i <= 10; ++i) points.push_back({0.1 * i, 0.45, 0.5});
  const auto f0 = s.evaluate(0, points), f1 = s.evaluate(1, points), f2 = s.evaluate(2, points);
  const auto at1 = evaluate_at_time(s, 1.5, points);  // s = 0.75 of the way to step 1
  const auto at2 = evaluate_at_time(s, 2.4, points);  // 0.4 of the way across the I-frame
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(at1[i], 0.25 * f0[i] + 0.75 * f1[i], 1e-6) << i;
    EXPECT_NEAR(at2[i], 0.6 * f1[i] + 0.4 * f2[i], 1e-12) << i;
  }
  // The renderers' one-sum form of the blend across the I-frame: the same field, up to the
  // support cutoff of the rescaled functions.
  const TimeField one = field_at_time(s, 2.4);
  const auto summed = decode_points(one.functions, one.offset, one.scale, s.info.domain,
                                    s.info.settings.cutoff, points);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(summed[i], at2[i], 4 * s.info.settings.cutoff * 3) << i;
  EXPECT_EQ(locate_time(s, 3).step, 2u);
  EXPECT_EQ(locate_time(s, 3).s, 0);
}

// A replacement that jumps (here by 4σ) is not a motion: the old function fades out where it was
// and the new one fades in where it is, after the list.
TEST(ContinuousTime, AReplacementThatJumpsIsCrossFaded) {
  const float budget = 0.02f;
  const Quantiser q(budget, QuantRules{});
  const std::vector<Gaussian> list = {q.snap({0.8f, {0.3f, 0.5f, 0.5f}, {0.05f, 0.05f, 0.05f}}),
                                      q.snap({0.4f, {0.6f, 0.5f, 0.5f}, {0.05f, 0.05f, 0.05f}})};
  const Gaussian near = q.snap({0.8f, {0.31f, 0.5f, 0.5f}, {0.05f, 0.05f, 0.05f}});
  const Gaussian far = q.snap({0.4f, {0.8f, 0.5f, 0.5f}, {0.05f, 0.05f, 0.05f}});
  EXPECT_TRUE(moves_smoothly(list[0], near));
  EXPECT_FALSE(moves_smoothly(list[1], far));
  Frame next;
  next.type = FrameType::P;
  next.mode = Mode::Update;
  next.budget = budget;
  next.base = 2;
  next.changes = {replacement(0, list[0], near, q), replacement(1, list[1], far, q)};
  const std::vector<Gaussian> mid = interpolated_list(list, next, 0.25, QuantRules{}, "test");
  ASSERT_EQ(mid.size(), 3u);
  EXPECT_NEAR(mid[0].center.x, 0.25 * near.center.x + 0.75 * list[0].center.x, 1e-6);
  EXPECT_EQ(mid[1].center.x, list[1].center.x);
  EXPECT_NEAR(mid[1].weight, 0.75 * list[1].weight, 1e-6);
  EXPECT_EQ(mid[2].center.x, far.center.x);
  EXPECT_NEAR(mid[2].weight, 0.25 * far.weight, 1e-6);
}

TEST(ContinuousTime, TimesOutsideTheSeriesOrNotIncreasingAreErrors) {
  Sequence s = three_frames();
  auto message = [&](double time) {
    try {
      (void)locate_time(s, time);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(-0.5).find("time -0.5 is outside the series' times [0, 3]"), std::string::npos);
  EXPECT_NE(message(3.5).find("outside"), std::string::npos);
  EXPECT_NE(message(std::nan("")).find("not a finite number"), std::string::npos);
  s.frames[1].time = 3;  // times 0, 3, 3
  EXPECT_NE(message(1.5).find("do not increase"), std::string::npos) << message(1.5);
}

TEST(ContinuousTime, BlendGoesFromOneStateToTheOtherAlongTheShorterArc) {
  const Gaussian a{1.0f, {0.2f, 0.3f, 0.4f}, {0.1f, 0.2f, 0.4f}, {0.9238795f, 0, 0, 0.3826834f}};
  Gaussian b{0.5f, {0.4f, 0.3f, 0.2f}, {0.4f, 0.2f, 0.1f}, {0.7071068f, 0, 0, 0.7071068f}};
  const Gaussian mid = blend(a, b, 0.5);
  EXPECT_FLOAT_EQ(mid.weight, 0.75f);
  EXPECT_FLOAT_EQ(mid.center.x, 0.3f);
  EXPECT_NEAR(mid.sigma.x, 0.2, 1e-6);  // geometric mean of 0.1 and 0.4
  EXPECT_NEAR(mid.sigma.y, 0.2, 1e-6);
  // 45° and 90° about z: halfway is 67.5° (half-angle 33.75°), whichever sign b's quaternion has.
  const double half_angle = 33.75 * M_PI / 180;
  EXPECT_NEAR(std::abs(mid.rotation.z), std::sin(half_angle), 2e-3);
  b.rotation = {-b.rotation.w, 0, 0, -b.rotation.z};
  const Gaussian flipped = blend(a, b, 0.5);
  EXPECT_NEAR(flipped.rotation.w, mid.rotation.w, 1e-6);
  EXPECT_NEAR(flipped.rotation.z, mid.rotation.z, 1e-6);
  const Gaussian start = blend(a, b, 0);
  EXPECT_EQ(std::memcmp(&start.center, &a.center, sizeof a.center), 0);
  EXPECT_EQ(std::memcmp(&start.sigma, &a.sigma, sizeof a.sigma), 0);
}

}  // namespace
}  // namespace funcvol
