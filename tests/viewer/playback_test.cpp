// Playback: one step per period, never more than one per frame (so the P-frame cache is always
// extended, never skipped over), wrap or stop at the end.
#include "playback.h"

#include <gtest/gtest.h>

namespace funcvol::viewer {
namespace {

TEST(Playback, AdvancesOneStepPerPeriodAndKeepsTheRemainder) {
  Playback p(10);
  p.speed = 4;                      // a step every 0.25 s
  EXPECT_FALSE(p.advance(1.0, 0));  // not playing
  EXPECT_FALSE(p.play(0));
  std::size_t t = 0;
  int steps = 0;
  // 0.1 s frames: 4 steps per second on average although 0.25 is not a multiple of 0.1.
  for (int frame = 0; frame < 100; ++frame)
    if (const auto next = p.advance(0.1, t)) {
      EXPECT_EQ(*next, (t + 1) % 10);
      t = *next;
      ++steps;
    }
  EXPECT_EQ(steps, 40);
}

TEST(Playback, SlowFramesSlowPlaybackDownInsteadOfSkippingSteps) {
  Playback p(10);
  p.speed = 30;
  p.play(0);
  // One frame took 2 s: exactly one step, then the next frame again at most one.
  EXPECT_EQ(p.advance(2.0, 3), std::optional<std::size_t>(4));
  EXPECT_EQ(p.advance(0.0, 4), std::optional<std::size_t>(5));  // one banked period
  EXPECT_FALSE(p.advance(0.0, 5));
}

TEST(Playback, WrapsWhenLoopingAndStopsAtTheEndOtherwise) {
  Playback p(3);
  p.speed = 1;
  p.play(1);
  EXPECT_EQ(p.advance(1.0, 2), std::optional<std::size_t>(0));
  p.loop = false;
  EXPECT_FALSE(p.advance(1.0, 2));
  EXPECT_FALSE(p.playing());
  // Play at the end without looping starts over.
  EXPECT_EQ(p.play(2), std::optional<std::size_t>(0));
  EXPECT_TRUE(p.playing());
  Playback single(1);
  EXPECT_FALSE(single.play(0));
  EXPECT_FALSE(single.playing());
}

}  // namespace
}  // namespace funcvol::viewer
