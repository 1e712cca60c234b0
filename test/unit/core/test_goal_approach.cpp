// A pose goal's final approach (roadmap/goal_approach.h): flown only when the request is off its state by more than
// the xy tolerance and the footprint's segment there is free (FCL, paper_room's walls); and its estimate
// (estimateApproachHop): Algorithm 1 for the one directed hop, like a roadmap hop, kept in the per-hop store.
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <unordered_map>

#include <gtest/gtest.h>

#include "paper_room.h"
#include "temp_dir.h"
#include "uav_mdp_nav/core/estimation/hop_estimate_store.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"
#include "uav_mdp_nav/core/planning/approach_pricing.h"
#include "uav_mdp_nav/core/roadmap/goal_approach.h"

namespace
{
using namespace uav_mdp_nav::core;
using uav_mdp_nav::test::paperRoom;
using uav_mdp_nav::test::TempDir;

bool contains(const std::string& text, const std::string& fragment)
{
  return text.find(fragment) != std::string::npos;
}

// paper_room's state 6 at (1.2, 1.0): open space north and west of it; the block x 2.0..3.1, y 0.35..0.95 east.
constexpr double kStateX = 1.2, kStateY = 1.0;
}  // namespace

TEST(GoalApproach, FreeSegmentOffTheStateIsFlown)
{
  const FclCollisionChecker checker(paperRoom().map, 0.25);
  const GoalApproach approach = planGoalApproach(&checker, 6, kStateX, kStateY, 1.2, 1.4, 0.2);
  EXPECT_TRUE(approach.fly) << approach.why_not;
  EXPECT_TRUE(approach.why_not.empty());
  EXPECT_NEAR(approach.distance_m, 0.4, 1e-12);
  const Hop hop = approachHop(approach);
  EXPECT_EQ(hop.from, 6);
  EXPECT_EQ(hop.to, kApproachTarget);
  EXPECT_DOUBLE_EQ(hop.from_x, kStateX);
  EXPECT_DOUBLE_EQ(hop.to_y, 1.4);
}

TEST(GoalApproach, WithinTheToleranceThereIsNone)
{
  const FclCollisionChecker checker(paperRoom().map, 0.25);
  const GoalApproach near = planGoalApproach(&checker, 6, kStateX, kStateY, 1.3, 0.9, 0.2);  // 0.14 m
  EXPECT_FALSE(near.fly);
  EXPECT_TRUE(contains(near.why_not, "within xy_goal_tolerance")) << near.why_not;
  // Just beyond the tolerance it is flown.
  EXPECT_TRUE(planGoalApproach(&checker, 6, kStateX, kStateY, 1.2, 1.21, 0.2).fly);
}

TEST(GoalApproach, ASegmentThroughTheCentralWallIsBlocked)
{
  const FclCollisionChecker checker(paperRoom().map, 0.25);
  // From state 15 (1, 4) north of the wall (y 2.5..3.5, solid at x 0.5) to a free point south of it.
  ASSERT_TRUE(checker.isFree(0.5, 2.2));
  const GoalApproach blocked = planGoalApproach(&checker, 15, 1.0, 4.0, 0.5, 2.2, 0.2);
  EXPECT_FALSE(blocked.fly);
  EXPECT_TRUE(contains(blocked.why_not, "blocked")) << blocked.why_not;
  // Ending 0.2 m above the block east of state 6: the footprint collides on the way.
  EXPECT_FALSE(planGoalApproach(&checker, 6, kStateX, kStateY, 2.5, 1.15, 0.2).fly);
}

TEST(GoalApproach, WithoutAMapThereIsNone)
{
  const GoalApproach unchecked = planGoalApproach(nullptr, 6, kStateX, kStateY, 1.2, 1.4, 0.2);
  EXPECT_FALSE(unchecked.fly);
  EXPECT_TRUE(contains(unchecked.why_not, "no map")) << unchecked.why_not;
  EXPECT_FALSE(planGoalApproach(nullptr, 6, kStateX, kStateY, std::nan(""), 1.4, 0.2).fly);
}

TEST(GoalApproachEstimate, PricedLikeAHopAndKeptInTheHopStore)
{
  const auto& room = paperRoom();
  TransitionEstimatorParams params;
  params.samples = 200;
  params.threads = 1;
  const FclCollisionChecker fcl(room.map, room.field.footprintRadius());
  const GoalApproach open = planGoalApproach(&fcl, 6, kStateX, kStateY, 1.2, 1.4, 0.2);
  // Towards the block east of state 6, ending 0.3 m from it: free, but the footprint has 5 cm to spare.
  const GoalApproach tight = planGoalApproach(&fcl, 6, kStateX, kStateY, 1.7, 0.95, 0.2);
  ASSERT_TRUE(open.fly && tight.fly) << open.why_not << tight.why_not;

  const HopEstimate free_estimate = estimateApproachHop(room.field, room.map, room.roadmap, open, params, {}, nullptr);
  EXPECT_EQ(free_estimate.from, 6);
  EXPECT_EQ(free_estimate.to, kApproachTarget);
  EXPECT_EQ(free_estimate.samples, 200);
  EXPECT_GE(free_estimate.probability, 0.95);
  EXPECT_GT(free_estimate.nominal_time_s, 0.4 / 0.4);  // 0.4 m at most at the speed limit, 0.4 m/s
  EXPECT_LT(free_estimate.nominal_time_s, 10.0);
  const HopEstimate tight_estimate =
      estimateApproachHop(room.field, room.map, room.roadmap, tight, params, {}, nullptr);
  EXPECT_LT(tight_estimate.probability, free_estimate.probability);
  EXPECT_GT(tight_estimate.collisions, 0);

  // Seeded: the same estimate again; with a cache, stored under its hop key and read back.
  const HopEstimate again = estimateApproachHop(room.field, room.map, room.roadmap, open, params, {}, nullptr);
  EXPECT_EQ(again.successes, free_estimate.successes);
  const TempDir dir("goal_approach");
  const TransitionCache cache(dir.path().string());
  std::string warning;
  const HopEstimate stored =
      estimateApproachHop(room.field, room.map, room.roadmap, open, params, {}, &cache, &warning);
  EXPECT_TRUE(warning.empty()) << warning;
  EXPECT_EQ(stored.successes, free_estimate.successes);
  const HopEstimateStore store(cache.directory(), hopStoreKey(params, room.field.footprintRadius()));
  ASSERT_TRUE(std::filesystem::exists(store.path()));
  EXPECT_EQ(store.load(&warning).size(), 1u);
  // Read back from the store, not flown again: an entry changed under its key is what comes back.
  std::unordered_map<std::uint64_t, HopEstimate> entries = store.load(&warning);
  HopEstimate& changed = entries.begin()->second;
  changed.misses += changed.successes - 7;  // counts that still add up, or the store refuses the entry
  changed.successes = 7;
  changed.probability = 7.0 / changed.samples;
  std::filesystem::remove(store.path());  // add() keeps the entries the file holds
  store.add(entries);
  const HopEstimate read = estimateApproachHop(room.field, room.map, room.roadmap, open, params, {}, &cache);
  EXPECT_EQ(read.successes, 7);
}

TEST(GoalApproachEstimate, ThePlanSellsTheApproachToo)
{
  PlanResult plan;
  plan.predicted_success_probability = 0.9;
  plan.predicted_time_s = 40.0;
  plan.policy_success_probability = {0.9, 0.0, 1.0};
  plan.policy_time_to_goal_s = {40.0, std::numeric_limits<double>::infinity(), 0.0};
  HopEstimate approach;
  approach.probability = 0.8;
  approach.mean_time_s = 3.5;
  approach.nominal_time_s = 3.0;
  EXPECT_DOUBLE_EQ(addApproach(approach, &plan), 3.5);
  EXPECT_DOUBLE_EQ(plan.predicted_success_probability, 0.72);
  EXPECT_DOUBLE_EQ(plan.predicted_time_s, 43.5);
  EXPECT_DOUBLE_EQ(plan.policy_success_probability[0], 0.72);
  EXPECT_DOUBLE_EQ(plan.policy_success_probability[1], 0.0);
  EXPECT_DOUBLE_EQ(plan.policy_success_probability[2], 0.8);  // the goal state: the approach is still ahead
  EXPECT_TRUE(std::isinf(plan.policy_time_to_goal_s[1]));
  EXPECT_DOUBLE_EQ(plan.policy_time_to_goal_s[2], 3.5);
  // No rollout arrived: the noise-free time.
  approach.mean_time_s = std::nan("");
  approach.probability = 0.0;
  EXPECT_DOUBLE_EQ(addApproach(approach, &plan), 3.0);
  EXPECT_DOUBLE_EQ(plan.predicted_success_probability, 0.0);
}
