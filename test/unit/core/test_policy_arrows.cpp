// policyArrows: one arrow per state with a next state, the goal located, unknown ids skipped and listed once.
#include <gtest/gtest.h>

#include "uav_mdp_nav/core/visualization/policy_arrows.h"
#include "roadmap_test_support.h"

namespace
{
using namespace uav_mdp_nav::core;
using uav_mdp_nav::test::threeStateRoadmap;

TEST(PolicyArrows, AnArrowPerStateTowardsItsNextState)
{
  const PolicyArrows a = policyArrows(threeStateRoadmap(), {4, 7, 9}, {7, 9, -1}, 9);
  ASSERT_TRUE(a.error.empty());
  ASSERT_EQ(a.arrows.size(), 2u);
  EXPECT_EQ(a.arrows[0].from, 4);
  EXPECT_EQ(a.arrows[0].to, 7);
  EXPECT_EQ(a.arrows[0].to_x, 2.0);
  EXPECT_EQ(a.arrows[1].from_x, 2.0);
  EXPECT_EQ(a.arrows[1].to_y, 2.0);
  EXPECT_TRUE(a.has_goal);
  EXPECT_EQ(a.goal_x, 2.0);
  EXPECT_EQ(a.goal_y, 2.0);
  EXPECT_TRUE(a.unknown_ids.empty());
}

TEST(PolicyArrows, UnknownIdsAreSkippedAndListedOnce)
{
  // 12 and 99 are not states; 99 appears as a state, a next state and the goal.
  const PolicyArrows a = policyArrows(threeStateRoadmap(), {4, 12, 99, 7, 9}, {99, 4, 7, 9, 9}, 99);
  ASSERT_EQ(a.arrows.size(), 1u);  // 7 -> 9 only; 9 -> 9 draws nothing
  EXPECT_EQ(a.arrows[0].from, 7);
  EXPECT_EQ(a.unknown_ids, (std::vector<int>{12, 99}));
  EXPECT_FALSE(a.has_goal);
}

TEST(PolicyArrows, MismatchedSizesAreAnError)
{
  const PolicyArrows a = policyArrows(threeStateRoadmap(), {4, 7, 9}, {7, 9}, 9);
  EXPECT_EQ(a.error, "policy has 3 states but 2 next_states");
  EXPECT_TRUE(a.arrows.empty());
}

TEST(PolicyArrows, NoGoalIsNotAnUnknownId)
{
  const PolicyArrows a = policyArrows(threeStateRoadmap(), {4}, {-1}, -1);
  EXPECT_TRUE(a.arrows.empty());
  EXPECT_TRUE(a.unknown_ids.empty());
  EXPECT_FALSE(a.has_goal);
}

TEST(PolicyArrows, DescribeIds)
{
  EXPECT_EQ(describeIds({}), "");
  EXPECT_EQ(describeIds({3}), "3");
  EXPECT_EQ(describeIds({3, 17}), "3 and 17");
  EXPECT_EQ(describeIds({3, 17, 99}), "3, 17 and 99");
  EXPECT_EQ(describeIds({1, 2, 3, 4, 5}, 3), "1, 2, 3, ... (5 ids)");
}

}  // namespace
