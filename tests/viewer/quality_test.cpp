// QualityControl: reduced drawings while interacting sized from the measured cost to fit the
// target frame time, one full drawing once the view rests, nothing while nothing changes.
#include "quality.h"

#include <gtest/gtest.h>

namespace funcvol::viewer {
namespace {

TEST(QualityControl, InteractionDrawsReducedThenTheRestingViewIsRefinedOnce) {
  QualityControl q;
  // Before any timing: half of each side and half the samples (the suggestion).
  auto d = q.plan(0.0, true, true, 600, 400, 256);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->full);
  EXPECT_EQ(d->width, 300);
  EXPECT_EQ(d->height, 200);
  EXPECT_EQ(d->samples, 128);
  EXPECT_TRUE(q.refine_pending());
  EXPECT_FALSE(q.plan(0.05, false, false, 600, 400, 256));  // not rested yet
  d = q.plan(0.5, false, false, 600, 400, 256);
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->full);
  EXPECT_EQ(d->width, 600);
  EXPECT_EQ(d->samples, 256);
  EXPECT_FALSE(q.refine_pending());
  EXPECT_FALSE(q.plan(1.0, false, false, 600, 400, 256));  // idle: no drawing at all
  // A one-off change with nobody interacting is also shown reduced at once (a full drawing is
  // measured slow now), and refined after the rest period.
  q.record(*d, 2.0);
  d = q.plan(5.0, true, false, 600, 400, 256);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->full);
  EXPECT_FALSE(q.plan(5.1, false, false, 600, 400, 256));
  d = q.plan(5.3, false, false, 600, 400, 256);
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->full);
}

TEST(QualityControl, CostsAreKeptPerKindOfDrawing) {
  QualityControl q;
  q.record({100, 100, 100, 1, true}, 1.0, /*key=*/1);    // an I-frame: slow
  q.record({100, 100, 100, 1, true}, 0.001, /*key=*/2);  // a P-frame over the cache: fast
  EXPECT_NEAR(q.predict(100, 100, 100, 1), 1.0, 1e-12);
  EXPECT_NEAR(q.predict(100, 100, 100, 2), 0.001, 1e-12);
  EXPECT_LT(q.predict(100, 100, 100, 3), 0);
  EXPECT_FALSE(q.interactive_size(100, 100, 100, 1).full);
  EXPECT_TRUE(q.interactive_size(100, 100, 100, 2).full);
}

TEST(QualityControl, ReductionFollowsTheMeasuredCostToMeetTheTargetFrameRate) {
  QualityControl q;  // target 20 fps: 0.05 s a frame
  // Measured: a full 600² × 256 drawing takes 1 s (llvmpipe-like).
  q.record({600, 600, 256, 1, true}, 1.0);
  const DrawSize d = q.interactive_size(600, 600, 256);
  EXPECT_FALSE(d.full);
  const double predicted = 1.0 * d.width * d.height * d.samples / (600.0 * 600 * 256);
  EXPECT_LE(predicted, 0.05);
  // …and not much smaller than what fits: each step down the ladder at most quarters the work.
  EXPECT_GT(predicted, 0.05 / 4);
  // The rest of a frame (panels, presenting) comes off the budget: 30 ms of it leave 20 ms.
  for (int i = 0; i < 50; ++i) q.record_frame(0.04, 0.01);
  EXPECT_NEAR(q.budget(), 0.02, 1e-3);
  const DrawSize smaller = q.interactive_size(600, 600, 256);
  EXPECT_LT(smaller.width * smaller.height * smaller.samples, d.width * d.height * d.samples);
  // A fast machine keeps the full picture while interacting.
  QualityControl fast;
  fast.record({600, 600, 256, 1, true}, 0.004);
  EXPECT_TRUE(fast.interactive_size(600, 600, 256).full);
  // Off: everything at full size.
  QualityControl off(QualityOptions{.adaptive = false});
  const auto full = off.plan(0, true, true, 600, 600, 256);
  ASSERT_TRUE(full);
  EXPECT_TRUE(full->full);
}

TEST(QualityControl, WheelNotchesAreRefinedOnlyAfterTheRestPeriod) {
  QualityControl q;
  q.record({100, 100, 64, 1, true}, 1.0);
  ASSERT_TRUE(q.plan(0.0, true, true, 100, 100, 64));
  // The next notch a frame later has no button held: still reduced, and no refinement between
  // the notches.
  const auto d = q.plan(0.05, true, false, 100, 100, 64);
  ASSERT_TRUE(d);
  EXPECT_FALSE(d->full);
  EXPECT_FALSE(q.plan(0.1, false, false, 100, 100, 64));
  EXPECT_TRUE(q.plan(0.3, false, false, 100, 100, 64));
}

}  // namespace
}  // namespace funcvol::viewer
