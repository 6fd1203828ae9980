// The editor's histogram: counts land in the bin of their value, out-of-range values are counted
// apart, and the coarse lattice holds the step's values (checked against Sequence::evaluate).
#include "histogram.h"

#include <gtest/gtest.h>

namespace funcvol::viewer {
namespace {

TEST(Histogram, BinsValuesOverTheRangeAndCountsTheRestApart) {
  const std::vector<double> v = {0, 0.1, 0.26, 0.5, 0.99, 1.0, -1, 2, std::nan("")};
  const Histogram h = make_histogram(v, 0, 1, 4);
  EXPECT_EQ(h.counts, (std::vector<std::uint32_t>{2, 1, 1, 2}));  // 1.0 in the last bin
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.above, 1u);
  EXPECT_EQ(h.max_count(), 2u);
}

TEST(Histogram, CoarseGridKeepsTheBoxAspectAndItsValuesAreTheSequences) {
  Box3 box;
  box.expand({0, 0, 0});
  box.expand({2, 1, 0.5});
  const Grid g = proportional_grid(box, Domain{}, 9);
  EXPECT_EQ(g.dims, (std::array<int, 3>{9, 5, 3}));
  EXPECT_NEAR(g.position(8, 4, 2).x, 2, 1e-12);
  EXPECT_NEAR(g.position(8, 4, 2).z, 0.5, 1e-12);

  Sequence s;
  s.info.domain.scale = 2;
  s.info.world_bounds = box;
  Frame f;
  f.offset = 1;
  f.scale = 3;
  f.functions = {{0.8f, {0.5f, 0.25f, 0.1f}, {0.2f, 0.1f, 0.1f}}};
  s.frames = {f};
  const std::vector<double> values = coarse_values(s, 0, 9);
  ASSERT_EQ(values.size(), g.point_count());
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 9; ++i)
        EXPECT_NEAR(values[g.index(i, j, k)], s.evaluate(0, g.position(i, j, k)), 1e-9);
}

}  // namespace
}  // namespace funcvol::viewer
