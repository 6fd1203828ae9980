// The P-frame cache (paper §4.3, Fig. 3): f(t − 1) on the grid as Sequence evaluates it, kept
// and extended when stepping forward, rebuilt on a jump; P-frames drawn through it look like
// P-frames drawn from all their frames.
#include "funcvol/render/pframe_cache.h"

#include <gtest/gtest.h>

#include "funcvol/codec/function_coding.h"
#include "funcvol/codec/function_list.h"
#include "funcvol/core/error.h"
#include "funcvol/core/quantiser.h"
#include "funcvol/render/cpu/cpu_renderer.h"
#include "funcvol/render/step_field.h"
#include "render/render_test_support.h"

namespace funcvol {
namespace {

TEST(PFrameCache, GridHoldsTheDecodedPreviousStep) {
  const Sequence s = testing::synthetic_sequence(80, 3, 6, 3);
  PFrameCache cache;
  const CacheUpdate u = cache.prepare(s, 2);
  EXPECT_EQ(u.kind, CacheUpdate::Kind::Rebuilt);
  EXPECT_EQ(u.frames_added, 2u);
  EXPECT_EQ(cache.world_grid(), s.info.grids.front());  // the input's grid by default
  const std::vector<double> expected = s.evaluate_grid(1, cache.world_grid());
  const ValueGrid& g = *cache.grid();
  ASSERT_EQ(g.values.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    ASSERT_NEAR(g.values[i], expected[i], 1e-5 * (1 + std::abs(expected[i]))) << i;
}

TEST(PFrameCache, SteppingForwardExtendsAndEqualsARebuild) {
  const Sequence s = testing::synthetic_sequence(80, 4, 6, 4);
  PFrameCache walking, fresh;
  EXPECT_EQ(walking.prepare(s, 0).kind, CacheUpdate::Kind::NotNeeded);  // an I-frame
  EXPECT_EQ(walking.prepare(s, 1).kind, CacheUpdate::Kind::Rebuilt);
  const auto held = walking.grid();  // a renderer still drawing step 1
  const std::vector<float> step1 = held->values;
  const CacheUpdate ext = walking.prepare(s, 3);
  EXPECT_EQ(ext.kind, CacheUpdate::Kind::Extended);
  EXPECT_EQ(ext.frames_added, 2u);  // frames 1 and 2
  EXPECT_EQ(ext.functions_added, 12u);
  EXPECT_EQ(held->values, step1);  // the snapshot it holds did not change
  EXPECT_EQ(walking.prepare(s, 3).kind, CacheUpdate::Kind::Reused);
  fresh.prepare(s, 3);
  EXPECT_EQ(walking.grid()->values, fresh.grid()->values);  // same sums, same order: exact
  EXPECT_EQ(walking.prepare(s, 2).kind, CacheUpdate::Kind::Rebuilt);  // a jump back
  EXPECT_EQ(*walking.through(), 1u);
  EXPECT_THROW(walking.prepare(s, 5), Error);
}

// Update frames (format version 4, mode 4) change functions of f(t − 1) in place: the cache
// subtracts the old and adds the new, and holds what a fresh evaluation of the list gives.
TEST(PFrameCache, UpdateFramesLeaveTheGridAFreshEvaluationWouldMake) {
  Sequence s = testing::synthetic_sequence(40, 0, 0, 8);
  const float budget = 0.02f;
  const Quantiser q(budget, QuantRules{});
  Frame& i = s.frames[0];
  for (Gaussian& g : i.functions) g = q.snap(g);
  i.budget = budget;
  std::vector<Gaussian> list = i.functions;
  for (int p = 0; p < 3; ++p) {
    Frame f;
    f.type = FrameType::P;
    f.mode = Mode::Update;
    f.budget = budget;
    f.base = std::uint32_t(list.size());
    for (std::uint32_t j = std::uint32_t(p); j < list.size(); j += 5) {
      Gaussian moved = list[j];
      moved.center.x += 0.05f;
      moved.weight *= 1.2f;
      f.changes.push_back(replacement(j, list[j], q.snap(moved), q));
    }
    FunctionChange removal;
    removal.index = f.base - 1;  // above every replaced index
    removal.removed = true;
    if (f.changes.back().index == removal.index) f.changes.pop_back();
    f.changes.push_back(removal);
    f.functions = {q.snap(Gaussian{0.3f, {0.5f, 0.4f, 0.6f}, {0.1f, 0.1f, 0.1f}})};
    s.frames.push_back(f);
    list = next_list(list, f, QuantRules{}, "test");
  }
  PFrameCache walking;
  for (std::size_t t = 1; t < s.frames.size(); ++t) {
    const CacheUpdate u = walking.prepare(s, t);
    if (t >= 2) {  // extended by frame t − 1: its old functions out, the new in
      EXPECT_EQ(u.kind, CacheUpdate::Kind::Extended);
      EXPECT_EQ(
          u.functions_added,
          list_difference(s.functions_for(t - 2), s.frames[t - 1], QuantRules{}, "test").size());
    }
    const std::vector<double> expected = s.evaluate_grid(t - 1, walking.world_grid());
    const ValueGrid& g = *walking.grid();
    double worst = 0;
    for (std::size_t n = 0; n < expected.size(); ++n)
      worst = std::max(worst, std::abs(g.values[n] - expected[n]) / (1 + std::abs(expected[n])));
    EXPECT_LT(worst, 1e-5) << "step " << t;
  }
  // A field built through the cache uses the difference: every change twice, plus the new one.
  StepFieldBuilder builder{StepFieldOptions{}};
  const StepField field = builder.build(s, 2);
  EXPECT_EQ(field.functions, 2 * (s.frames[2].changes.size() - 1) + 1 + 1);
}

PFrameCacheOptions cache_options(int resolution, std::uint64_t memory_limit = 0) {
  PFrameCacheOptions o;
  o.resolution = resolution;
  o.memory.limit_bytes = memory_limit;
  return o;
}

TEST(PFrameCache, ResolutionOptionLaysOutItsOwnGrid) {
  const Sequence s = testing::synthetic_sequence(10, 1, 2, 5);
  PFrameCache cache(cache_options(20));
  cache.prepare(s, 1);
  EXPECT_EQ(cache.world_grid().dims, (std::array<int, 3>{20, 20, 20}));
  EXPECT_THROW(PFrameCache(cache_options(1)), Error);
}

// The grid is sized before it is allocated: 100³ nodes of 12 bytes do not fit 1 MiB.
TEST(PFrameCache, GridAboveTheMemoryBudgetIsRefusedBeforeAllocating) {
  const Sequence s = testing::synthetic_sequence(10, 1, 2, 5);
  PFrameCache cache(cache_options(100, 1 << 20));
  try {
    cache.prepare(s, 1);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "the P-frame cache's 100×100×100 grid needs 11.4 MiB, "
              "more than the memory limit of 1.00 MiB (max_memory)");
  }
  PFrameCache fits(cache_options(100, 12'000'000));
  EXPECT_NO_THROW(fits.prepare(s, 1));
}

// The paper's trade: a P-frame through the cache (its own functions + trilinear f(t − 1)) against
// the same P-frame from all its frames (Eq. 2). Stated bound: PSNR ≥ 52 dB at the input's grid
// (the trilinear grid's error; measured 60.3–60.4 dB), shown to reject step t − 1 drawn for
// step t (42.8–43.7 dB).
constexpr double kCacheBoundDb = 52;
TEST(PFrameCache, PFrameThroughTheCacheLooksLikeDirectEvaluation) {
  const Sequence s = testing::synthetic_sequence(120, 4, 8, 6);
  Scene scene;
  scene.camera = Camera::framing(s.info.world_bounds, 30, 20);
  const auto range = encoded_value_range(s, 4);
  scene.transfer_function = TransferFunction::preset("viridis", range[0], range[1] * 0.8);
  RenderOptions o;
  o.width = o.height = 96;
  o.samples = 192;
  StepFieldOptions cached, direct;
  direct.use_cache = false;
  StepFieldBuilder with_cache(cached), without(direct);
  for (std::size_t t : {2u, 4u}) {
    const StepField a = with_cache.build(s, t), b = without.build(s, t);
    EXPECT_EQ(a.functions, s.frames[t].functions.size());  // only its own (Table 3's DE)
    EXPECT_EQ(b.functions, s.functions_for(t).size());
    for (RenderMethod m : {RenderMethod::RayCast, RenderMethod::Slice}) {
      o.method = m;
      const Image ia = render_cpu(scene, a.field, o), ib = render_cpu(scene, b.field, o);
      const double db = psnr(ia, ib);
      // The previous step, exact: what a cache one frame behind would show.
      const Image previous = render_cpu(scene, without.build(s, t - 1).field, o);
      const double db_previous = psnr(previous, ib);
      std::printf("step %zu %s: cached %.1f dB, step t-1 %.1f dB\n", t, to_string(m), db,
                  db_previous);
      EXPECT_GE(db, kCacheBoundDb) << "step " << t << " " << to_string(m);
      EXPECT_LT(db_previous, kCacheBoundDb) << "step " << t << " " << to_string(m);
      EXPECT_GT(max_difference(ia, ib), 0.0);  // it really went through the grid
    }
  }
}

}  // namespace
}  // namespace funcvol
