#include "funcvol/codec/group_plan.h"

#include <gtest/gtest.h>

#include "funcvol/core/error.h"

namespace funcvol {
namespace {

TEST(GroupPlan, GroupsStartAtEveryGofthStepAndCoverTheSeries) {
  EncoderSettings s;
  s.gof = 4;
  const GroupPlan plan(10, s, 3);
  ASSERT_EQ(plan.groups().size(), 3u);
  EXPECT_EQ(plan.groups()[0].begin, 0u);
  EXPECT_EQ(plan.groups()[1].begin, 4u);
  EXPECT_EQ(plan.groups()[2].begin, 8u);
  EXPECT_EQ(plan.groups()[2].end, 10u);  // the last group is short
  for (std::size_t t = 0; t < 10; ++t) EXPECT_EQ(plan.groups()[plan.group_of(t)].begin, t / 4 * 4);
}

TEST(GroupPlan, IndependentEncodingMakesEveryStepAGroup) {
  EncoderSettings s;
  s.temporal = Temporal::IE;
  const GroupPlan plan(5, s, 2);
  ASSERT_EQ(plan.groups().size(), 5u);
  EXPECT_EQ(plan.groups()[3].begin, 3u);
  EXPECT_EQ(plan.groups()[3].end, 4u);
}

TEST(GroupPlan, EveryGroupHasExactlyOneOwnerUnderBothAssignments) {
  EncoderSettings s;
  s.gof = 2;
  for (GroupAssignment a : {GroupAssignment::RoundRobin, GroupAssignment::Blocks}) {
    const GroupPlan plan(23, s, 3, a);  // 12 groups
    std::vector<int> seen(plan.groups().size(), 0);
    for (int w = 0; w < 3; ++w)
      for (std::size_t g : plan.groups_of(w)) {
        ++seen[g];
        EXPECT_EQ(plan.owner(g), w);
      }
    for (int n : seen) EXPECT_EQ(n, 1);
    EXPECT_EQ(plan.owner(0), 0);  // rank 0 reads step 0 for the metadata and encodes it
  }
  const GroupPlan blocks(23, s, 3, GroupAssignment::Blocks);
  EXPECT_EQ(blocks.groups_of(1), (std::vector<std::size_t>{4, 5, 6, 7}));
  const GroupPlan robin(23, s, 3, GroupAssignment::RoundRobin);
  EXPECT_EQ(robin.groups_of(1), (std::vector<std::size_t>{1, 4, 7, 10}));
}

TEST(GroupPlan, RejectsNoWorkers) { EXPECT_THROW(GroupPlan(4, EncoderSettings{}, 0), Error); }

}  // namespace
}  // namespace funcvol
