// StepView: one step forward extends the P-frame cache (§4.3), a jump back rebuilds it, and new
// hierarchy or cache options rebuild the step on screen at once.
#include "step_view.h"

#include <gtest/gtest.h>

namespace funcvol::viewer {
namespace {

// An I-frame and three P-frames on the unit box with a 9³ input grid (the cache's).
Sequence sequence() {
  Sequence s;
  s.info.world_bounds.expand({0, 0, 0});
  s.info.world_bounds.expand({1, 1, 1});
  Grid g;
  g.dims = {9, 9, 9};
  g.spacing = {0.125, 0.125, 0.125};
  s.info.grids = {g};
  Frame i;
  i.functions = {{0.5f, {0.5f, 0.5f, 0.5f}, {0.2f, 0.2f, 0.2f}}};
  s.frames.push_back(i);
  for (int p = 1; p <= 3; ++p) {
    Frame f;
    f.type = FrameType::P;
    f.mode = Mode::Residual;
    f.functions = {{0.1f, {0.2f * p, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f}}};
    s.frames.push_back(f);
  }
  return s;
}

TEST(StepView, SteppingForwardExtendsTheCacheAndAJumpRebuildsIt) {
  const Sequence s = sequence();
  StepView view(s, {}, 0);
  EXPECT_EQ(view.field().type, FrameType::I);
  const auto g0 = view.generation();
  view.show(1);
  EXPECT_EQ(view.field().cache.kind, CacheUpdate::Kind::Rebuilt);  // the first P-frame
  view.show(2);
  EXPECT_EQ(view.field().cache.kind, CacheUpdate::Kind::Extended);
  EXPECT_EQ(view.field().cache.frames_added, 1u);
  view.show(2);  // already on screen: nothing built
  EXPECT_EQ(view.generation(), g0 + 2);
  view.show(1);  // backwards
  EXPECT_EQ(view.field().cache.kind, CacheUpdate::Kind::Rebuilt);
  view.show(3);  // forward within the group: the frames in between are added, nothing rebuilt
  EXPECT_EQ(view.field().cache.kind, CacheUpdate::Kind::Extended);
  EXPECT_EQ(view.field().cache.frames_added, 2u);
  EXPECT_EQ(view.step(), 3u);
  EXPECT_EQ(view.frame().functions.size(), 1u);
}

TEST(StepView, NewOptionsRebuildTheStepOnScreen) {
  const Sequence s = sequence();
  StepView view(s, {}, 2);
  const auto before = view.generation();
  StepFieldOptions same = view.options();
  view.set_options(same);
  EXPECT_EQ(view.generation(), before);
  StepFieldOptions global = same;
  global.hierarchy.reset();
  view.set_options(global);
  EXPECT_EQ(view.generation(), before + 1);
  EXPECT_FALSE(view.options().hierarchy);
  EXPECT_FALSE(view.field().field.is_hierarchical());
  StepFieldOptions coarse = global;
  coarse.cache.resolution = 5;
  view.set_options(coarse);
  EXPECT_EQ(view.options().cache.resolution, 5);
  EXPECT_EQ(view.step(), 2u);
  StepFieldOptions bad = coarse;
  bad.cache.resolution = 1;
  EXPECT_ANY_THROW(view.set_options(bad));
}

}  // namespace
}  // namespace funcvol::viewer
