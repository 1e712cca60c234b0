// policyOutcomes: per state, the probability of reaching the goal and the nominal time to it following a policy
// (the executive's predicted success and time left): hand-made cases, loops and dead ends, R1's value on random
// graphs, and the planner filling them for every algorithm.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "graph_test_support.h"
#include "uav_mdp_nav/core/planning/mdp_model.h"
#include "uav_mdp_nav/core/planning/policy_iteration.h"
#include "uav_mdp_nav/core/planning/policy_path.h"

namespace
{
using namespace uav_mdp_nav::core;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// 0 -> 1 -> 2 (goal) with p 0.9, 0.5 and times 3, 4 s; 3 -> 4 -> 3 loops; 5 has no action.
TransitionGraph chainLoopAndDeadEnd()
{
  TransitionGraph graph(6);
  graph.addEdge(0, 1, 0.9, 3.0);
  graph.addEdge(1, 2, 0.5, 4.0);
  graph.addEdge(3, 4, 1.0, 1.0);
  graph.addEdge(4, 3, 1.0, 1.0);
  graph.addEdge(5, 2, 0.7, 2.0);
  return graph;
}
}  // namespace

TEST(PolicyOutcomes, ProductOfProbabilitiesAndSumOfTimesAlongThePolicy)
{
  const TransitionGraph graph = chainLoopAndDeadEnd();
  const PolicyOutcomes out = policyOutcomes(graph, {1, 2, -1, 4, 3, -1}, 2);
  ASSERT_EQ(out.success_probability.size(), 6u);
  EXPECT_DOUBLE_EQ(out.success_probability[0], 0.45);
  EXPECT_DOUBLE_EQ(out.time_to_goal_s[0], 7.0);
  EXPECT_DOUBLE_EQ(out.success_probability[1], 0.5);
  EXPECT_DOUBLE_EQ(out.time_to_goal_s[1], 4.0);
  EXPECT_EQ(out.success_probability[2], 1.0);
  EXPECT_EQ(out.time_to_goal_s[2], 0.0);
  for (int s : {3, 4, 5})  // a loop and a dead end never arrive
  {
    EXPECT_EQ(out.success_probability[s], 0.0) << s;
    EXPECT_EQ(out.time_to_goal_s[s], kInf) << s;
  }
}

TEST(PolicyOutcomes, AZeroProbabilityHopMeansNeverAndTheOrderOfStatesDoesNotMatter)
{
  TransitionGraph graph(4);
  graph.addEdge(3, 2, 1.0, 1.0);
  graph.addEdge(2, 1, 0.0, 1.0);
  graph.addEdge(1, 0, 1.0, 1.0);
  const PolicyOutcomes out = policyOutcomes(graph, {-1, 0, 1, 2}, 0);
  EXPECT_EQ(out.success_probability, (std::vector<double>{1.0, 1.0, 0.0, 0.0}));
  EXPECT_EQ(out.time_to_goal_s, (std::vector<double>{0.0, 1.0, kInf, kInf}));
}

TEST(PolicyOutcomes, BadInputIsNamed)
{
  const TransitionGraph graph = chainLoopAndDeadEnd();
  uav_mdp_nav::test::expectInvalidArgument(
      [&] {
        policyOutcomes(graph, {1, 2, -1}, 2);
      },
      "the policy has 3 states, the graph 6");
  uav_mdp_nav::test::expectInvalidArgument([&] { policyOutcomes(graph, {1, 2, -1, 4, 3, -1}, 9); }, "'goal' state 9");
  uav_mdp_nav::test::expectInvalidArgument(
      [&] {
        policyOutcomes(graph, {2, 2, -1, 4, 3, -1}, 2);
      },
      "(0 -> 2) is not an edge");
}

TEST(PolicyOutcomes, EqualsTheR1ValueOfTheOptimalPolicyOnRandomGraphs)
{
  // R1 with gamma = 1: V(s) is exactly P(reach the goal) under the policy, which is what policyOutcomes computes.
  uav_mdp_nav::core::RandomSource rng(7);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial)
  {
    const TransitionGraph graph = uav_mdp_nav::test::randomSmallGraph(rng);
    const int goal = graph.num_states - 1;
    MdpParams params;
    params.reward = RewardKind::R1GoalReached;
    const MdpModel model(graph, goal, params);
    const MdpSolution solution = solvePolicyIteration(model, {});
    const PolicyOutcomes out = policyOutcomes(graph, solution.policy, goal);
    for (int s = 0; s < graph.num_states; ++s)
    {
      if (s == goal)
      {
        continue;
      }
      EXPECT_NEAR(out.success_probability[s], std::max(solution.value[s], 0.0), 1e-9) << trial << " " << s;
      if (out.success_probability[s] > 0.0)
      {
        const PolicyPath path = followPolicy(solution.policy, s, goal);
        ASSERT_EQ(path.end, PathEnd::ReachedGoal);
        EXPECT_NEAR(out.time_to_goal_s[s], pathNominalTime(graph, path.states), 1e-9);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100);
}
