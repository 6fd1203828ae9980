#include "funcvol/codec/temporal_encoder.h"

#include <gtest/gtest.h>

#include "funcvol/codec/function_list.h"
#include "funcvol/data/generators.h"

namespace funcvol {
namespace {

// Steps built from known Gaussians on a 16³ grid, so that each case's e^prev is predictable.
class TemporalModes : public ::testing::Test {
 protected:
  void SetUp() override {
    points_ = std::make_shared<PointSet>(PointSet::from_grid(unit_grid(16)));
    domain_ = Domain::fit(points_->bounds());
    options_.settings.normalize = Normalize::Max;
  }
  Samples step(const std::vector<Gaussian>& gs, double time) const {
    Samples s;
    s.points = points_;
    s.time = time;
    for (const Vec3& p : points_->positions) {
      double v = 0;
      for (const Gaussian& g : gs) v += g.value(p);
      s.values.push_back(float(v));
    }
    return s;
  }
  // Encodes the steps, returning the frames as a sequence (what a file would hold).
  Sequence encode(const std::vector<Samples>& steps) const {
    TemporalEncoder encoder(domain_, options_);
    Sequence seq;
    seq.info.domain = domain_;
    seq.info.settings = options_.settings;
    for (const Samples& s : steps) seq.frames.push_back(encoder.encode(s));
    return seq;
  }
  double decoded_error(const Sequence& seq, std::size_t t, const Samples& s) const {
    const auto values = seq.evaluate(t, s.points->positions);
    const double ymax = *std::max_element(s.values.begin(), s.values.end());
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      worst = std::max(worst, std::abs(s.values[i] - values[i]) / ymax);
    return worst;
  }
  void check_series_meets_threshold();
  std::shared_ptr<PointSet> points_;
  Domain domain_;
  EncodeOptions options_;
  const std::vector<Gaussian> base_ = {{1.0f, {0.4f, 0.5f, 0.5f}, {0.15f, 0.12f, 0.2f}},
                                       {0.5f, {0.7f, 0.3f, 0.6f}, {0.08f, 0.1f, 0.07f}}};
};

// The paper's rules (--modes paper).
TEST_F(TemporalModes, IdenticalStepsPickMode2) {
  options_.settings.modes = Modes::Paper;
  const Sequence seq = encode({step(base_, 0), step(base_, 1)});
  EXPECT_EQ(seq.frames[0].mode, Mode::Independent);
  EXPECT_LT(seq.frames[1].stats.e_max_prev, options_.settings.e_th);
  EXPECT_EQ(seq.frames[1].mode, Mode::Reoptimise);
  EXPECT_EQ(seq.frames[1].type, FrameType::I);
  // Mode 2 never keeps more functions than f(t−1) had unless it had to insert.
  EXPECT_LE(seq.frames[1].functions.size(), seq.frames[0].functions.size());
  EXPECT_LT(decoded_error(seq, 1, step(base_, 1)), options_.settings.e_th);
}

// The paper's mode 2 on a still series (as a real simulation that stops changing): each step
// re-stores f(t−1), never more functions than the first fit made.
TEST_F(TemporalModes, Mode2OnAStillSeriesDoesNotGrow) {
  options_.settings.modes = Modes::Paper;
  const Sequence seq =
      encode({step(base_, 0), step(base_, 1), step(base_, 2), step(base_, 3), step(base_, 4)});
  for (std::size_t t = 1; t < seq.size(); ++t) {
    EXPECT_EQ(seq.frames[t].mode, Mode::Reoptimise) << "step " << t;
    EXPECT_LE(seq.frames[t].functions.size(), seq.frames[0].functions.size()) << "step " << t;
    EXPECT_LT(decoded_error(seq, t, step(base_, double(t))), options_.settings.e_th);
  }
}

TEST_F(TemporalModes, Mode2RefinesRotatedFunctionsFromTheirOrientation) {
  options_.settings.modes = Modes::Paper;
  // The oriented basis on data made of tilted ellipsoids: the I-frame rotates its functions, and
  // mode 2 re-optimises them from where they are (rotation kept as the start, not reset).
  options_.settings.basis = Basis::Oriented;
  auto tilted = base_;
  tilted[0].rotation = {0.9238795f, 0.0f, 0.0f, 0.3826834f};  // 45° about z
  tilted[1].rotation = {0.8660254f, 0.5f, 0.0f, 0.0f};        // 60° about x
  const Sequence seq = encode({step(tilted, 0), step(tilted, 1)});
  std::size_t rotated = 0;
  for (const Gaussian& g : seq.frames[0].functions) rotated += !g.axis_aligned();
  EXPECT_GT(rotated, 0u);
  EXPECT_EQ(seq.frames[1].mode, Mode::Reoptimise);
  EXPECT_LE(seq.frames[1].functions.size(), seq.frames[0].functions.size());
  std::size_t kept = 0;
  for (const Gaussian& g : seq.frames[1].functions) kept += !g.axis_aligned();
  EXPECT_GT(kept, 0u);
  EXPECT_LT(decoded_error(seq, 0, step(tilted, 0)), options_.settings.e_th);
  EXPECT_LT(decoded_error(seq, 1, step(tilted, 1)), options_.settings.e_th);
}

// Rate modes (the default): a step that f(t−1) already meets costs a skip frame.
TEST_F(TemporalModes, RateModesCodeUnchangedStepsAsSkipFrames) {
  const Sequence seq = encode({step(base_, 0), step(base_, 1), step(base_, 2), step(base_, 3)});
  EXPECT_EQ(seq.frames[0].mode, Mode::Independent);
  for (std::size_t t = 1; t < 4; ++t) {
    const Frame& f = seq.frames[t];
    EXPECT_EQ(frame_kind(f), std::string("skip")) << "step " << t;
    EXPECT_EQ(f.type, FrameType::P);
    EXPECT_TRUE(f.functions.empty() && f.changes.empty());
    EXPECT_LT(f.stats.e_max_prev, options_.settings.e_th);
    EXPECT_NEAR(f.stats.e_max_curr, f.stats.e_max_prev, 1e-12);
    EXPECT_EQ(seq.functions_for(t).size(), seq.frames[0].functions.size());
    EXPECT_NEAR(decoded_error(seq, t, step(base_, double(t))), f.stats.e_max_curr, 1e-9);
  }
}

TEST_F(TemporalModes, RateModesStillForceMode3EveryGofthStep) {
  options_.settings.gof = 2;
  const Sequence seq = encode({step(base_, 0), step(base_, 1), step(base_, 2), step(base_, 3)});
  EXPECT_EQ(seq.frames[0].mode, Mode::Independent);
  EXPECT_EQ(frame_kind(seq.frames[1]), std::string("skip"));
  EXPECT_EQ(seq.frames[2].mode, Mode::Independent);
  EXPECT_EQ(seq.frames[2].stats.e_max_prev, -1);
  EXPECT_EQ(frame_kind(seq.frames[3]), std::string("skip"));
}

// One Gaussian that drifts a little each step: refitting it in place (an update frame, mode 4)
// is what f(t) needs, not a new function per step; every step still meets e_th, and random
// access through the update chain equals what the encoder measured sequentially.
TEST_F(TemporalModes, RateModesCodeADriftingGaussianAsUpdatesOfItsFunction) {
  std::vector<Samples> steps;
  for (int t = 0; t < 6; ++t) {
    const Gaussian g{1.0f, {0.4f + 0.01f * float(t), 0.5f, 0.5f}, {0.15f, 0.12f, 0.2f}};
    steps.push_back(step({g}, t));
  }
  const Sequence seq = encode(steps);
  std::size_t updates = 0;
  for (std::size_t t = 0; t < steps.size(); ++t) {
    const Frame& f = seq.frames[t];
    updates += f.mode == Mode::Update;
    if (f.mode == Mode::Update) {
      EXPECT_EQ(f.base, seq.functions_for(t - 1).size()) << "step " << t;
      EXPECT_FALSE(f.changes.empty()) << "step " << t;
      // The drift is coded by changing the functions there are, with few or none added.
      EXPECT_LE(f.functions.size(), f.changes.size()) << "step " << t;
    }
    EXPECT_LT(f.stats.e_max_curr, options_.settings.e_th) << "step " << t;
    EXPECT_NEAR(decoded_error(seq, t, steps[t]), f.stats.e_max_curr, 1e-9) << "step " << t;
    EXPECT_EQ(f.stats.evaluated, seq.functions_for(t).size()) << "step " << t;
  }
  EXPECT_GT(updates, 0u);
  // The list stays the size of the first fit: updates replace, they do not pile up.
  EXPECT_LE(seq.functions_for(steps.size() - 1).size(), 2 * seq.frames[0].functions.size());
}

TEST_F(TemporalModes, SmallLocalChangePicksMode1AndThePFrameEncodesTheResidual) {
  auto changed = base_;
  changed.push_back({0.2f, {0.2f, 0.8f, 0.3f}, {0.04f, 0.04f, 0.04f}});  // a local bump
  const Samples s0 = step(base_, 0), s1 = step(changed, 1);
  const Sequence seq = encode({s0, s1});
  const Frame& p = seq.frames[1];
  EXPECT_GT(p.stats.e_max_prev, options_.settings.e_th);
  EXPECT_LT(p.stats.e_rms_prev, options_.settings.alpha * options_.settings.e_th);
  ASSERT_EQ(p.mode, Mode::Residual);
  EXPECT_EQ(p.type, FrameType::P);
  EXPECT_GT(p.functions.size(), 0u);
  // f(1) = f(0) + new functions (Eq. 2): the P-frame's functions alone reproduce the change.
  EXPECT_EQ(seq.functions_for(1).size(), seq.frames[0].functions.size() + p.functions.size());
  const Vec3 bump_centre{0.2, 0.8, 0.3};
  const double f0 = seq.evaluate(0, bump_centre), f1 = seq.evaluate(1, bump_centre);
  EXPECT_NEAR(f1 - f0, 0.2, 0.05 * 1.0 * 2);
  EXPECT_LT(decoded_error(seq, 1, s1), options_.settings.e_th);
  EXPECT_EQ(p.stats.evaluated, seq.functions_for(1).size());
}

TEST_F(TemporalModes, UnrelatedStepPicksMode3) {
  const std::vector<Gaussian> other = {{1.0f, {0.2f, 0.2f, 0.8f}, {0.1f, 0.1f, 0.1f}},
                                       {-0.6f, {0.8f, 0.8f, 0.2f}, {0.2f, 0.1f, 0.1f}}};
  const Sequence seq = encode({step(base_, 0), step(other, 1)});
  EXPECT_GT(seq.frames[1].stats.e_rms_prev, options_.settings.alpha * options_.settings.e_th);
  EXPECT_EQ(seq.frames[1].mode, Mode::Independent);
  EXPECT_EQ(seq.frames[1].type, FrameType::I);
}

TEST_F(TemporalModes, GofForcesMode3EveryGofthStep) {
  options_.settings.modes = Modes::Paper;
  options_.settings.gof = 2;
  const Sequence seq = encode({step(base_, 0), step(base_, 1), step(base_, 2), step(base_, 3)});
  EXPECT_EQ(seq.frames[0].mode, Mode::Independent);
  EXPECT_EQ(seq.frames[1].mode, Mode::Reoptimise);
  EXPECT_EQ(seq.frames[2].mode, Mode::Independent);
  EXPECT_EQ(seq.frames[2].stats.e_max_prev, -1);  // forced: no previous measure taken
  EXPECT_EQ(seq.frames[3].mode, Mode::Reoptimise);
}

TEST_F(TemporalModes, IndependentEncodingIsAlwaysMode3) {
  options_.settings.temporal = Temporal::IE;
  const Sequence seq = encode({step(base_, 0), step(base_, 1)});
  EXPECT_EQ(seq.frames[1].mode, Mode::Independent);
}

// The moving Gaussians series: every step of the DE encoding decodes within e_th, and random
// access (Sequence::evaluate through T_I(t)) equals what the encoder measured sequentially.
TEST_F(TemporalModes, EveryDecodedStepOfADESeriesMeetsTheThreshold) {
  for (Modes modes : {Modes::Paper, Modes::Rate}) {
    SCOPED_TRACE(to_string(modes));
    options_.settings.modes = modes;
    check_series_meets_threshold();
  }
}

void TemporalModes::check_series_meets_threshold() {
  auto series = generated_series(Generator::Gaussians, 16, 12);
  options_.settings.gof = 6;
  TemporalEncoder encoder(domain_, options_);
  Sequence seq;
  seq.info.domain = domain_;
  seq.info.settings = options_.settings;
  std::vector<Samples> steps;
  for (std::size_t t = 0; t < series->step_count(); ++t) {
    steps.push_back(series->read_step(t));
    seq.frames.push_back(encoder.encode(steps.back()));
  }
  std::size_t pframes = 0;
  for (std::size_t t = 0; t < steps.size(); ++t) {
    const double e = decoded_error(seq, t, steps[t]);
    EXPECT_LT(e, options_.settings.e_th) << "step " << t;
    EXPECT_NEAR(e, seq.frames[t].stats.e_max_curr, 1e-9) << "step " << t;
    pframes += seq.frames[t].type == FrameType::P;
  }
  EXPECT_GT(pframes, 0u);
}

}  // namespace
}  // namespace funcvol
