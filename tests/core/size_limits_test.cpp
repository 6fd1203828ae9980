// core/size_limits against hand-computed values: overflow at exactly 2⁶⁴, byte sizes as a user
// writes them, and budget messages.
#include "funcvol/core/size_limits.h"

#include <gtest/gtest.h>

#include "funcvol/core/error.h"

namespace funcvol {
namespace {

TEST(SizeLimits, CheckedArithmeticStopsAtTwoToThe64) {
  EXPECT_EQ(checked_mul(std::uint64_t(1) << 32, (std::uint64_t(1) << 32) - 1),
            (std::uint64_t(1) << 63) * 2 - (std::uint64_t(1) << 32));
  EXPECT_FALSE(checked_mul(std::uint64_t(1) << 32, std::uint64_t(1) << 32));
  EXPECT_EQ(checked_add(UINT64_MAX - 1, 1), UINT64_MAX);
  EXPECT_FALSE(checked_add(UINT64_MAX, 1));
  // 2²¹·2²¹·2²² wraps to 0 in plain arithmetic (the crafted META of the reliability issue).
  EXPECT_THROW(grid_node_count({2097152, 2097152, 4194304}, "g"), Error);
  EXPECT_EQ(grid_node_count({2097152, 2097152, 4194303}, "g"), 18446739675663040512ull);
  EXPECT_EQ(grid_node_count({32, 16, 0}, "g"), 0u);
  EXPECT_THROW(grid_node_count({32, -1, 1}, "g"), Error);
}

TEST(SizeLimits, ByteSizesParseAndPrint) {
  EXPECT_EQ(parse_byte_size("8G"), 8ull << 30);
  EXPECT_EQ(parse_byte_size("512M"), 512ull << 20);
  EXPECT_EQ(parse_byte_size("1.5GiB"), 3ull << 29);
  EXPECT_EQ(parse_byte_size("64kB"), 64ull << 10);
  EXPECT_EQ(parse_byte_size("1000"), 1000u);
  for (const char* bad : {"", "0", "-1G", "8X", "8GB2", "lots", "nan", "1e30"})
    EXPECT_FALSE(parse_byte_size(bad)) << bad;
  EXPECT_EQ(byte_size_text(17), "17 bytes");
  EXPECT_EQ(byte_size_text(3ull << 29), "1.50 GiB");
  EXPECT_EQ(byte_size_text(12'000'000), "11.4 MiB");
  EXPECT_EQ(byte_size_text(384ull << 30), "384 GiB");
}

TEST(SizeLimits, BudgetRefusesWithWhatItNeeds) {
  const MemoryBudget budget{1 << 20, "--max-memory"};
  EXPECT_NO_THROW(budget.require(1 << 20, "x"));
  try {
    budget.require((1 << 20) + 1, "a grid");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "a grid needs 1.00 MiB, more than the memory limit of 1.00 MiB "
                 "(--max-memory)");
  }
  EXPECT_THROW(budget.require(std::nullopt, "an overflow"), Error);
  EXPECT_GE(MemoryBudget{}.limit(), 256ull << 20);
}

}  // namespace
}  // namespace funcvol
