#include "funcvol/io/natural_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace funcvol {
namespace {

TEST(NaturalOrder, NumbersCompareByValue) {
  EXPECT_TRUE(natural_less("out_2.vtu", "out_10.vtu"));
  EXPECT_FALSE(natural_less("out_10.vtu", "out_2.vtu"));
  EXPECT_TRUE(natural_less("a9b", "a10a"));
  EXPECT_TRUE(natural_less("run1/t_9", "run2/t_1"));
  EXPECT_TRUE(natural_less("x", "x1"));
  EXPECT_FALSE(natural_less("same", "same"));
}

TEST(NaturalOrder, LeadingZerosTieBreakSoTheOrderIsTotal) {
  EXPECT_NE(natural_less("t_01", "t_1"), natural_less("t_1", "t_01"));
  EXPECT_TRUE(natural_less("t_001", "t_2"));
  EXPECT_TRUE(
      natural_less("t_99999999999999999999998", "t_99999999999999999999999"));  // no overflow
}

TEST(NaturalOrder, SortingShuffledNamesGivesNumericOrder) {
  std::vector<std::filesystem::path> expected;
  for (int i = 0; i < 120; i += 7) expected.emplace_back("dir/step_" + std::to_string(i) + ".vti");
  std::vector<std::filesystem::path> shuffled = expected;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
  natural_sort(shuffled);
  EXPECT_EQ(shuffled, expected);
}

}  // namespace
}  // namespace funcvol
