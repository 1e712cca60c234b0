// The MDP of docs/mdp.md and its solvers: R1 against brute force, the three solvers against each other, R2
// between A* and R1, no loops with our rewards (and loops with eq. 10 read literally), JSON export, bad input.
#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_support.h"
#include "uav_mdp_nav/core/planning/astar.h"
#include "uav_mdp_nav/core/planning/mdp_json.h"
#include "uav_mdp_nav/core/planning/mdp_model.h"
#include "uav_mdp_nav/core/planning/policy_iteration.h"
#include "uav_mdp_nav/core/planning/policy_path.h"
#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/core/planning/value_iteration.h"

namespace
{
using namespace uav_mdp_nav::core;
namespace test = uav_mdp_nav::test;

constexpr int kRandomGraphs = 300;

/// The largest product of p over all simple paths start -> goal (0 if none).
double bruteForceBestProbability(const TransitionGraph& graph, int start, int goal)
{
  double best = 0.0;
  test::forEachSimplePath(graph, start, goal,
                          [&](const std::vector<const TransitionEdge*>& hops)
                          {
                            double product = 1.0;
                            for (const TransitionEdge* hop : hops)
                            {
                              product *= hop->success_probability;
                            }
                            best = std::max(best, product);
                          });
  return best;
}

MdpParams r1Params(double discount = 1.0)
{
  MdpParams params;
  params.reward = RewardKind::R1GoalReached;
  params.discount = discount;
  return params;
}

MdpParams r2Params(double time_weight)
{
  MdpParams params;
  params.reward = RewardKind::R2TimePenalized;
  params.time_weight = time_weight;
  return params;
}

PolicyIterationOptions evaluation(PolicyEvaluationMethod method)
{
  PolicyIterationOptions options;
  options.evaluation = method;
  return options;
}

/// The margin by which the best action at `state` beats the second best (infinity with one action).
double optimalMargin(const MdpModel& model, const std::vector<double>& value, int state)
{
  double best = -std::numeric_limits<double>::infinity();
  double second = -std::numeric_limits<double>::infinity();
  for (const MdpModel::Action& action : model.actions(state))
  {
    const double q = model.actionValue(action, value);
    if (q > best)
    {
      second = best;
      best = q;
    }
    else if (q > second)
    {
      second = q;
    }
  }
  return best - second;
}

// ------------------------------------------------------------------------------------------------ R1 and solvers

TEST(MdpSolver, R1ValueIsTheBruteForceBestPathProbabilityOnRandomGraphs)
{
  RandomSource rng(20261213);
  int reachable_starts = 0, unreachable_starts = 0, unique_decisions = 0;
  for (int trial = 0; trial < kRandomGraphs; ++trial)
  {
    const TransitionGraph graph = test::randomSmallGraph(rng);
    const int goal = graph.num_states - 1;
    const MdpModel model(graph, goal, r1Params());
    const MdpSolution lu = solvePolicyIteration(model, evaluation(PolicyEvaluationMethod::SparseLu));
    const MdpSolution gauss_seidel = solvePolicyIteration(model, evaluation(PolicyEvaluationMethod::GaussSeidel));
    const MdpSolution value_iteration = solveValueIteration(model);
    ASSERT_TRUE(lu.converged && gauss_seidel.converged && value_iteration.converged) << "trial " << trial;
    const MostProbablePaths tree = mostProbablePaths(model);

    EXPECT_EQ(lu.value[goal], 0.0);  // terminal
    EXPECT_EQ(lu.policy[goal], -1);
    for (int start = 0; start < goal; ++start)
    {
      SCOPED_TRACE("trial " + std::to_string(trial) + " start " + std::to_string(start));
      const double brute_force = bruteForceBestProbability(graph, start, goal);
      EXPECT_NEAR(lu.value[start], brute_force, 1e-9);
      EXPECT_NEAR(tree.probability[start], brute_force, 1e-9);
      EXPECT_NEAR(gauss_seidel.value[start], lu.value[start], 1e-6);
      EXPECT_NEAR(value_iteration.value[start], lu.value[start], 1e-6);

      if (model.goalReachable(start) && optimalMargin(model, lu.value, start) > 1e-6)
      {
        ++unique_decisions;
        EXPECT_EQ(gauss_seidel.policy[start], lu.policy[start]);
        EXPECT_EQ(value_iteration.policy[start], lu.policy[start]);
      }

      if (brute_force > 0.0)
      {
        ++reachable_starts;
        EXPECT_TRUE(model.goalReachable(start));
        for (const MdpSolution* solution : {&lu, &gauss_seidel, &value_iteration})
        {
          const PolicyPath path = followPolicy(solution->policy, start, goal);
          ASSERT_EQ(path.end, PathEnd::ReachedGoal) << toString(path.end);
          EXPECT_NEAR(pathSuccessProbability(graph, path.states), brute_force, 1e-9);  // the path attains it
        }
      }
      else
      {
        ++unreachable_starts;
        EXPECT_FALSE(model.goalReachable(start));
        EXPECT_EQ(lu.policy[start], -1);
        EXPECT_EQ(value_iteration.policy[start], -1);
        EXPECT_EQ(lu.value[start], 0.0);
      }
    }
  }
  // The generator must exercise both cases and many decisions, or the test proves little.
  EXPECT_GT(reachable_starts, 500);
  EXPECT_GT(unreachable_starts, 50);
  EXPECT_GT(unique_decisions, 300);
  std::cout << kRandomGraphs << " graphs: " << reachable_starts << " start states reach the goal, "
            << unreachable_starts << " cannot; " << unique_decisions << " decisions with a unique optimum\n";
}

TEST(MdpSolver, R1WithDiscountMatchesBruteForceOverDiscountedPaths)
{
  // gamma < 1: V = max over simple paths of gamma^(hops - 1) * prod p (the reward is paid on the last hop).
  RandomSource rng(77);
  const double discount = 0.9;
  for (int trial = 0; trial < 100; ++trial)
  {
    const TransitionGraph graph = test::randomSmallGraph(rng);
    const int goal = 0;
    const MdpModel model(graph, goal, r1Params(discount));
    const MdpSolution lu = solvePolicyIteration(model, evaluation(PolicyEvaluationMethod::SparseLu));
    const MdpSolution value_iteration = solveValueIteration(model);
    for (int start = 1; start < graph.num_states; ++start)
    {
      double brute_force = 0.0;
      test::forEachSimplePath(graph, start, goal,
                              [&](const std::vector<const TransitionEdge*>& hops)
                              {
                                double value = 1.0;  // gamma^(hops - 1) * prod p: paid on the last hop
                                for (std::size_t k = 0; k < hops.size(); ++k)
                                {
                                  value *= hops[k]->success_probability * (k > 0 ? discount : 1.0);
                                }
                                brute_force = std::max(brute_force, value);
                              });
      EXPECT_NEAR(lu.value[start], brute_force, 1e-9) << "trial " << trial << " start " << start;
      EXPECT_NEAR(value_iteration.value[start], brute_force, 1e-6);
    }
  }
}

// ------------------------------------------------------------------------------------------------ R2

/// Table I in miniature, goal 3: 0 -> 1 -> 3 is short (6 s) and its last hop passes an obstacle (p 0.5); 0 -> 2 ->
/// 4 -> 3 is a slower, safe detour (13 s); 0 -> 1 -> 4 -> 3 avoids only the worst hop (9 s).
TransitionGraph tableOneGraph()
{
  TransitionGraph graph(5);
  graph.addEdge(0, 1, 0.9, 3.0);
  graph.addEdge(1, 3, 0.5, 3.0);
  graph.addEdge(1, 4, 0.99, 3.0);
  graph.addEdge(0, 2, 0.99, 5.0);
  graph.addEdge(2, 4, 0.99, 5.0);
  graph.addEdge(4, 3, 0.99, 3.0);
  return graph;
}

TEST(MdpSolver, R2LiesBetweenAstarAndR1OnTheTableOneGraph)
{
  const TransitionGraph graph = tableOneGraph();
  const int start = 0, goal = 3;
  const AstarResult astar = astarShortestTime(graph, start, goal);
  const MdpSolution r1 = solvePolicyIteration(MdpModel(graph, goal, r1Params()));
  const MdpSolution r2 = solvePolicyIteration(MdpModel(graph, goal, r2Params(0.5)));
  const PolicyPath r1_path = followPolicy(r1.policy, start, goal);
  const PolicyPath r2_path = followPolicy(r2.policy, start, goal);

  EXPECT_EQ(astar.path, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(r1_path.states, (std::vector<int>{0, 2, 4, 3}));
  EXPECT_EQ(r2_path.states, (std::vector<int>{0, 1, 4, 3}));  // strictly between here

  const double r1_success = pathSuccessProbability(graph, r1_path.states);
  const double r2_success = pathSuccessProbability(graph, r2_path.states);
  const double r1_time = pathNominalTime(graph, r1_path.states);
  const double r2_time = pathNominalTime(graph, r2_path.states);
  EXPECT_NEAR(astar.success_probability, 0.45, 1e-12);
  EXPECT_NEAR(astar.nominal_time_s, 6.0, 1e-12);
  EXPECT_NEAR(r1_success, 0.99 * 0.99 * 0.99, 1e-12);
  EXPECT_NEAR(r1.value[start], r1_success, 1e-12);  // R1's value is the probability of arriving
  EXPECT_GE(r2_success, astar.success_probability);
  EXPECT_LE(r2_success, r1_success);
  EXPECT_LE(r2_time, r1_time);
  EXPECT_GE(r2_time, astar.nominal_time_s);

  // The weight moves R2 from R1 (0) towards A* (large): success falls and time falls monotonically.
  double previous_success = 1.0, previous_time = std::numeric_limits<double>::infinity();
  for (double weight : {0.0, 0.1, 0.5, 2.0, 20.0})
  {
    const MdpSolution solution = solvePolicyIteration(MdpModel(graph, goal, r2Params(weight)));
    const PolicyPath path = followPolicy(solution.policy, start, goal);
    ASSERT_EQ(path.end, PathEnd::ReachedGoal) << "weight " << weight;
    const double success = pathSuccessProbability(graph, path.states);
    const double time_s = pathNominalTime(graph, path.states);
    EXPECT_LE(success, previous_success + 1e-12) << "weight " << weight;
    EXPECT_LE(time_s, previous_time + 1e-12) << "weight " << weight;
    previous_success = success;
    previous_time = time_s;
  }
  EXPECT_NEAR(previous_time, astar.nominal_time_s, 1e-12);  // a large weight gives A*'s route
  const MdpSolution zero_weight = solvePolicyIteration(MdpModel(graph, goal, r2Params(0.0)));
  EXPECT_EQ(zero_weight.policy, r1.policy);  // time_weight = 0 is R1
}

TEST(MdpSolver, R2TradesSuccessForExpectedTimeOnRandomGraphs)
{
  // Provable for every graph: R1 maximises success, so R2's success <= R1's; and R2's value of its own policy is
  // >= that of R1's, so R2's success-weighted time (what R2 penalises) <= R1's. The nominal path time is what a
  // user sees; it usually falls too, but not always (see R2CanPickALongerNominalPath), so it is only counted.
  RandomSource rng(4242);
  const double time_weight = 0.5;
  int starts = 0, differing = 0, nominal_time_not_longer = 0, positive_value = 0, crash_loops = 0;
  for (int trial = 0; trial < kRandomGraphs; ++trial)
  {
    const TransitionGraph graph = test::randomSmallGraph(rng);
    const int goal = graph.num_states - 1;
    const MdpModel r1_model(graph, goal, r1Params());
    const MdpModel r2_model(graph, goal, r2Params(time_weight));
    const MdpSolution r1 = solvePolicyIteration(r1_model);
    const MdpSolution r2 = solvePolicyIteration(r2_model);
    const MdpSolution r2_value_iteration = solveValueIteration(r2_model);
    const MdpSolution r2_lu = solvePolicyIteration(r2_model, evaluation(PolicyEvaluationMethod::SparseLu));
    for (int start = 0; start < goal; ++start)
    {
      SCOPED_TRACE("trial " + std::to_string(trial) + " start " + std::to_string(start));
      ++starts;
      EXPECT_NEAR(r2_value_iteration.value[start], r2.value[start], 1e-6);
      EXPECT_NEAR(r2_lu.value[start], r2.value[start], 1e-9);
      const PolicyPath r2_path = followPolicy(r2.policy, start, goal);
      if (r2.value[start] > 0.0)
      {
        // Only the goal hop pays, so a positive value means the path reaches the goal: no loop.
        EXPECT_EQ(r2_path.end, PathEnd::ReachedGoal);
        ++positive_value;
      }
      else if (r2_path.end == PathEnd::RepeatedState)
      {
        ++crash_loops;  // V <= 0: failing cheaply beats the flight (R2CrashesOnPurposeWhenTheGoalIsNotWorthIt)
      }
      if (r2_path.end != PathEnd::RepeatedState)
      {
        EXPECT_NEAR(pathExpectedValue(r2_model, r2_path.states), r2.value[start], 1e-9);
      }
      if (!r1_model.goalReachable(start))
      {
        continue;
      }
      const PolicyPath r1_path = followPolicy(r1.policy, start, goal);
      const double r1_success = pathSuccessProbability(graph, r1_path.states);
      const double r2_success =
          r2_path.end == PathEnd::ReachedGoal ? pathSuccessProbability(graph, r2_path.states) : 0.0;
      EXPECT_LE(r2_success, r1_success + 1e-12);
      if (r2_path.states != r1_path.states && r2_path.end == PathEnd::ReachedGoal)
      {
        ++differing;
        EXPECT_LE(pathExpectedSuccessfulTime(graph, r2_path.states),
                  pathExpectedSuccessfulTime(graph, r1_path.states) + 1e-9);
        nominal_time_not_longer +=
            pathNominalTime(graph, r2_path.states) <= pathNominalTime(graph, r1_path.states) + 1e-12 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(differing, 50);
  EXPECT_GT(positive_value, 500);
  // Recorded in docs/mdp.md: the nominal time is not longer in the large majority of differing cases.
  EXPECT_GT(nominal_time_not_longer, differing * 8 / 10);
  std::cout << starts << " start states. R2 differs from R1 on " << differing
            << " start states; nominal time not longer on " << nominal_time_not_longer << "; V2 > 0 on "
            << positive_value << "; V2 <= 0 and looping on " << crash_loops << "\n";
}

TEST(MdpSolver, DiscountedR2AnswersEveryReachableStartOnRandomGraphs)
{
  // R2 as the planner flies it: V = E[success * 2^(-T / h)]. Every hop only discounts, the goal pays 1, so V > 0
  // wherever the goal is reachable and the policy's path reaches it (the cost form above can be < 0 and loop).
  // Its value is the path's P * 2^(-T / h), its success between the fastest path's and R1's.
  RandomSource rng(4243);
  int starts = 0;
  for (int trial = 0; trial < kRandomGraphs; ++trial)
  {
    const TransitionGraph graph = test::randomSmallGraph(rng);
    const int goal = graph.num_states - 1;
    const MdpModel r1_model(graph, goal, r1Params());
    const MdpSolution r1 = solvePolicyIteration(r1_model);
    for (double half_life : {0.5, 5.0, 500.0})
    {
      MdpParams params;
      params.reward = RewardKind::R2TimeDiscounted;
      params.time_half_life_s = half_life;
      const MdpModel model(graph, goal, params);
      const MdpSolution r2 = solvePolicyIteration(model);
      const MdpSolution r2_value_iteration = solveValueIteration(model);
      for (int start = 0; start < goal; ++start)
      {
        if (!r1_model.goalReachable(start) || r1.value[start] <= 0.0)
        {
          continue;
        }
        SCOPED_TRACE("trial " + std::to_string(trial) + " start " + std::to_string(start));
        ++starts;
        EXPECT_GT(r2.value[start], 0.0);
        EXPECT_NEAR(r2_value_iteration.value[start], r2.value[start], 1e-6);
        const PolicyPath path = followPolicy(r2.policy, start, goal);
        ASSERT_EQ(path.end, PathEnd::ReachedGoal);
        const double success = pathSuccessProbability(graph, path.states);
        EXPECT_NEAR(r2.value[start], success * std::exp2(-pathNominalTime(graph, path.states) / half_life), 1e-12);
        EXPECT_LE(success, r1.value[start] + 1e-12);
      }
    }
  }
  EXPECT_GT(starts, 1500);
}

TEST(MdpSolver, AMissReattachesAndThePolicyGoesOnFromThere)
{
  // 0 -> 2 arrives with 0.5, misses into 1 with 0.4 (0.1 fails); 1 -> 2 arrives with 0.9. R1's V(0) counts the
  // miss: 0.5 + 0.4 * 0.9 = 0.86, above the direct hop's 0.5 and the route via 1 (0 -> 1 p 0.8: 0.72).
  TransitionGraph graph(3);
  graph.addEdge(0, 2, 0.5, 1.0, {{1, 0.4}});
  graph.addEdge(0, 1, 0.8, 1.0);
  graph.addEdge(1, 2, 0.9, 1.0);
  const MdpModel model(graph, 2, r1Params());
  for (const PolicyIterationOptions& options :
       {evaluation(PolicyEvaluationMethod::GaussSeidel), evaluation(PolicyEvaluationMethod::SparseLu)})
  {
    const MdpSolution r1 = solvePolicyIteration(model, options);
    EXPECT_EQ(r1.policy, (Policy{2, 2, -1}));
    EXPECT_NEAR(r1.value[0], 0.86, 1e-12);
  }
  const PolicyOutcomes outcomes = policyOutcomes(graph, Policy{2, 2, -1}, 2);
  EXPECT_NEAR(outcomes.success_probability[0], 0.86, 1e-12);
  // E[T | success]: 0.5 of 0.86 arrive in 1 s, 0.36 of it in 1 + 1 s.
  EXPECT_NEAR(outcomes.time_to_goal_s[0], (0.5 * 1.0 + 0.36 * 2.0) / 0.86, 1e-12);
  // A miss into a state that is not one, or probabilities above 1, are named.
  TransitionGraph bad(3);
  bad.addEdge(0, 2, 0.7, 1.0, {{1, 0.4}});
  EXPECT_NE(bad.validate().find("sum to"), std::string::npos) << bad.validate();
  TransitionGraph nowhere(3);
  nowhere.addEdge(0, 2, 0.5, 1.0, {{7, 0.1}});
  EXPECT_NE(nowhere.validate().find("miss 'state' 7"), std::string::npos) << nowhere.validate();
}

TEST(MdpSolver, R2CanPickALongerNominalPath)
{
  // A: 0 -> 1 (p 1, 10 s) -> 3 (p 0.5, 1 s): success 0.5, nominal 11 s, success-weighted 10.5 s.
  // C: 0 -> 2 (p 0.4, 1 s) -> 3 (p 1, 12 s): success 0.4, nominal 13 s, success-weighted 5.2 s.
  // R1 takes A; R2 (weight 0.6, MaxT 12 s) values A at 0.5 - 0.05*10.5 = -0.025 and C at 0.4 - 0.05*5.2 = 0.14.
  TransitionGraph graph(4);
  graph.addEdge(0, 1, 1.0, 10.0);
  graph.addEdge(1, 3, 0.5, 1.0);
  graph.addEdge(0, 2, 0.4, 1.0);
  graph.addEdge(2, 3, 1.0, 12.0);
  const MdpSolution r1 = solvePolicyIteration(MdpModel(graph, 3, r1Params()));
  const MdpSolution r2 = solvePolicyIteration(MdpModel(graph, 3, r2Params(0.6)));
  EXPECT_EQ(followPolicy(r1.policy, 0, 3).states, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(followPolicy(r2.policy, 0, 3).states, (std::vector<int>{0, 2, 3}));
  EXPECT_NEAR(r2.value[0], 0.14, 1e-12);
  EXPECT_GT(pathNominalTime(graph, {0, 2, 3}), pathNominalTime(graph, {0, 1, 3}));
}

TEST(MdpSolver, R2CrashesOnPurposeWhenTheGoalIsNotWorthIt)
{
  // FAIL is worth 0 and R2 charges time on success only. Where every way to the goal is worth < 0, the best
  // policy is the cheapest way to fail: here, shuttling along two hops that almost surely fail (docs/mdp.md).
  TransitionGraph graph(3);
  graph.addEdge(0, 2, 1.0, 10.0);  // the goal: 1 - 2 * 10 / 10 = -1
  graph.addEdge(0, 1, 0.1, 1.0);
  graph.addEdge(1, 0, 0.1, 1.0);
  const MdpModel model(graph, 2, r2Params(2.0));
  for (const MdpSolution& solution : {solvePolicyIteration(model), solveValueIteration(model)})
  {
    EXPECT_EQ(solution.policy, (Policy{1, 0, -1}));
    EXPECT_NEAR(solution.value[0], -0.022 / 0.99, 1e-9);  // V0 = 0.1 (-0.2 + 0.1 (-0.2 + V0))
    EXPECT_EQ(followPolicy(solution.policy, 0, 2).end, PathEnd::RepeatedState);
  }
  // With the goal worth flying to (weight 0.5: 1 - 0.5 = 0.5 > 0) the same graph goes straight there.
  const MdpSolution worth_it = solvePolicyIteration(MdpModel(graph, 2, r2Params(0.5)));
  EXPECT_EQ(followPolicy(worth_it.policy, 0, 2).states, (std::vector<int>{0, 2}));
  EXPECT_NEAR(worth_it.value[0], 0.5, 1e-12);
}

// ------------------------------------------------------------------------------------------------ loops

/// 0 <-> 1 certain, and 1 -> 2 (the goal) with p 0.9.
TransitionGraph twoNodeCircleGraph()
{
  TransitionGraph graph(3);
  graph.addEdge(0, 1, 1.0, 1.0);
  graph.addEdge(1, 0, 1.0, 1.0);
  graph.addEdge(1, 2, 0.9, 2.0);
  return graph;
}

TEST(MdpSolver, LiteralPerHopRewardMakesThePolicyLoop)
{
  const TransitionGraph graph = twoNodeCircleGraph();
  for (RewardKind literal : {RewardKind::Eq10LiteralPerHop, RewardKind::Eq11LiteralPerHop})
  {
    SCOPED_TRACE(toString(literal));
    MdpParams params;
    params.reward = literal;
    params.discount = 0.9;  // finite values; circling is worth sum 0.9^k R, going to the goal R' once
    const MdpModel model(graph, 2, params);
    for (const MdpSolution& solution : {solvePolicyIteration(model), solveValueIteration(model)})
    {
      ASSERT_TRUE(solution.converged);
      EXPECT_EQ(solution.policy[1], 0);  // 1 goes back to 0 rather than to the goal
      const PolicyPath path = followPolicy(solution.policy, 0, 2);
      EXPECT_EQ(path.end, PathEnd::RepeatedState);
      EXPECT_EQ(path.states, (std::vector<int>{0, 1}));
    }
  }
  // Eq. 10 with gamma = 1: circling is worth +infinity. Policy iteration sets that value without a singular solve;
  // value iteration diverges and its guard stops it.
  MdpParams params;
  params.reward = RewardKind::Eq10LiteralPerHop;
  const MdpModel model(graph, 2, params);
  for (PolicyEvaluationMethod method : {PolicyEvaluationMethod::SparseLu, PolicyEvaluationMethod::GaussSeidel})
  {
    const MdpSolution solution = solvePolicyIteration(model, evaluation(method));
    EXPECT_TRUE(solution.converged);
    EXPECT_TRUE(std::isinf(solution.value[0]) && solution.value[0] > 0.0);
    EXPECT_EQ(followPolicy(solution.policy, 0, 2).end, PathEnd::RepeatedState);
  }
  ValueIterationOptions guard;
  guard.max_sweeps = 500;
  const MdpSolution diverging = solveValueIteration(model, guard);
  EXPECT_FALSE(diverging.converged);
  EXPECT_EQ(diverging.iterations, 500);
  EXPECT_GT(diverging.value[0], 400.0);  // grows by about 1 per sweep
}

TEST(MdpSolver, OurRewardsNeverLoopOnTheCircleGraph)
{
  const TransitionGraph graph = twoNodeCircleGraph();
  for (const MdpParams& params : {r1Params(), r1Params(0.9), r2Params(0.5), r2Params(3.0)})
  {
    const MdpModel model(graph, 2, params);
    for (const MdpSolution& solution : {solvePolicyIteration(model), solveValueIteration(model)})
    {
      ASSERT_TRUE(solution.converged);
      const PolicyPath path = followPolicy(solution.policy, 0, 2);
      EXPECT_NE(path.end, PathEnd::RepeatedState) << toString(params.reward) << " w " << params.time_weight;
    }
  }
  const MdpSolution r1 = solvePolicyIteration(MdpModel(graph, 2, r1Params()));
  EXPECT_EQ(followPolicy(r1.policy, 0, 2).states, (std::vector<int>{0, 1, 2}));
  EXPECT_NEAR(r1.value[0], 0.9, 1e-12);
}

TEST(MdpSolver, ImproperPoliciesAreEvaluatedWithoutSingularSolves)
{
  // States 0 and 1 circle on certain hops; 2 leads into the circle; 3 is the goal, reached from 1 with p 0.5.
  TransitionGraph graph(4);
  graph.addEdge(0, 1, 1.0, 1.0);
  graph.addEdge(1, 0, 1.0, 1.0);
  graph.addEdge(1, 3, 0.5, 1.0);
  graph.addEdge(2, 0, 0.8, 1.0);
  const Policy circling{1, 0, 0, -1};
  for (PolicyEvaluationMethod method : {PolicyEvaluationMethod::SparseLu, PolicyEvaluationMethod::GaussSeidel})
  {
    // R1: the circle earns nothing, forever: 0.
    const std::vector<double> r1 = evaluatePolicy(MdpModel(graph, 3, r1Params()), circling, evaluation(method));
    EXPECT_EQ(r1, (std::vector<double>{0.0, 0.0, 0.0, 0.0}));
    // R2: every hop costs, forever: -infinity, inherited by state 2.
    const std::vector<double> r2 = evaluatePolicy(MdpModel(graph, 3, r2Params(0.5)), circling, evaluation(method));
    EXPECT_TRUE(std::isinf(r2[0]) && r2[0] < 0.0);
    EXPECT_TRUE(std::isinf(r2[2]) && r2[2] < 0.0);
    EXPECT_EQ(r2[3], 0.0);
    // And the solver leaves the circle: 1 goes to the goal.
    const MdpSolution solution = solvePolicyIteration(MdpModel(graph, 3, r2Params(0.5)), evaluation(method));
    EXPECT_EQ(solution.policy, (Policy{1, 3, 0, -1}));
    EXPECT_NEAR(solution.value[1], 0.5 * (1.0 - 0.5), 1e-12);
    EXPECT_NEAR(solution.value[0], -0.5 + solution.value[1], 1e-12);
  }
  EXPECT_THROW(evaluatePolicy(MdpModel(graph, 3, r1Params()), Policy{2, 0, 0, -1}, {}), std::invalid_argument);
}

TEST(MdpSolver, GaussSeidelFallsBackToTheDirectSolveOnSlowCycles)
{
  // A policy circling 0 <-> 1 on hops of p = 1 - 1e-7, leaving to the goal 2 from 1 never: Gauss-Seidel
  // contracts by 1 - 2e-7 per sweep, far too slowly for its guard, and must still return the exact value.
  TransitionGraph graph(3);
  graph.addEdge(0, 1, 1.0 - 1e-7, 1.0);
  graph.addEdge(1, 0, 1.0 - 1e-7, 1.0);
  graph.addEdge(1, 2, 0.5, 1.0);
  const MdpModel model(graph, 2, r2Params(0.5));
  const Policy circling{1, 0, -1};
  PolicyIterationOptions options = evaluation(PolicyEvaluationMethod::GaussSeidel);
  options.max_gauss_seidel_sweeps = 50;
  const std::vector<double> gauss_seidel = evaluatePolicy(model, circling, options);
  const std::vector<double> lu = evaluatePolicy(model, circling, evaluation(PolicyEvaluationMethod::SparseLu));
  const double p = 1.0 - 1e-7, r = -0.5;                   // every hop costs 0.5 * 1 / 1
  const double exact = p * r * (1.0 + p) / (1.0 - p * p);  // v0 = p (r + p (r + v0))
  EXPECT_NEAR(lu[0], exact, 1e-9 * std::abs(exact));
  EXPECT_NEAR(gauss_seidel[0], exact, 1e-9 * std::abs(exact));
  EXPECT_LT(exact, -1e6);  // about -2.5e6: many laps before a failure ends it
}

TEST(MdpSolver, ZeroProbabilityHopsAreWorthNothing)
{
  TransitionGraph graph(3);
  graph.addEdge(0, 2, 0.0, 1.0);  // the direct hop always fails
  graph.addEdge(0, 1, 0.7, 1.0);
  graph.addEdge(1, 2, 0.5, 1.0);
  const MdpModel model(graph, 2, r1Params());
  const MdpSolution solution = solvePolicyIteration(model);
  EXPECT_EQ(solution.policy, (Policy{1, 2, -1}));
  EXPECT_NEAR(solution.value[0], 0.35, 1e-12);
  EXPECT_EQ(evaluatePolicy(model, Policy{2, 2, -1}, {})[0], 0.0);
}

// ------------------------------------------------------------------------------------------------ JSON export

TEST(MdpJson, ExportsTheCompleteModel)
{
  const TransitionGraph graph = tableOneGraph();
  const MdpModel model(graph, 3, r2Params(0.5));
  std::ostringstream text;
  writeMdpJson(model, text);
  const nlohmann::json mdp = nlohmann::json::parse(text.str());

  EXPECT_EQ(mdp["schema"], "uav_mdp_nav/mdp");
  EXPECT_EQ(mdp["num_states"], 6);
  EXPECT_EQ(mdp["fail_state"], 5);
  EXPECT_EQ(mdp["goal"], 3);
  EXPECT_EQ(mdp["terminal_states"], (std::vector<int>{3, 5}));
  EXPECT_EQ(mdp["discount"], 1.0);
  EXPECT_EQ(mdp["reward"]["name"], "R2_time_penalized");
  EXPECT_EQ(mdp["reward"]["time_weight"], 0.5);
  EXPECT_EQ(mdp["reward"]["max_nominal_time_s"], 5.0);
  ASSERT_EQ(mdp["states"].size(), 6u);
  EXPECT_EQ(mdp["states"][5]["name"], "FAIL");
  EXPECT_TRUE(mdp["states"][5]["terminal"]);
  EXPECT_TRUE(mdp["states"][3]["actions"].empty());  // the goal is terminal

  int actions = 0;
  for (const auto& state : mdp["states"])
  {
    for (const auto& action : state["actions"])
    {
      ++actions;
      const int from = state["id"];
      const int to = action["target"];
      const TransitionEdge* edge = graph.findEdge(from, to);
      ASSERT_NE(edge, nullptr);
      ASSERT_EQ(action["outcomes"].size(), 2u);
      const auto& success = action["outcomes"][0];
      const auto& failure = action["outcomes"][1];
      EXPECT_EQ(success["state"], to);
      EXPECT_DOUBLE_EQ(success["probability"].get<double>(), edge->success_probability);
      EXPECT_DOUBLE_EQ(success["probability"].get<double>() + failure["probability"].get<double>(), 1.0);
      EXPECT_EQ(failure["state"], 5);
      EXPECT_EQ(failure["reward"], 0.0);
      const double expected_reward = (to == 3 ? 1.0 : 0.0) - 0.5 * edge->nominal_time_s / 5.0;  // eq. 11, our form
      EXPECT_DOUBLE_EQ(success["reward"].get<double>(), expected_reward);
    }
  }
  EXPECT_EQ(actions, graph.numEdges());
}

// ------------------------------------------------------------------------------------------------ bad input

TEST(MdpBadInput, TheExceptionNamesTheEdgeAndField)
{
  struct Case
  {
    int to;
    double p;
    double time_s;
    std::vector<std::string> fragments;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Case> cases = {
      {2, -0.1, 1.0, {"edge (1 -> 2)", "success_probability", "-0.1"}},
      {2, 1.5, 1.0, {"edge (1 -> 2)", "success_probability", "1.5"}},
      {2, nan, 1.0, {"edge (1 -> 2)", "success_probability", "nan"}},
      {2, 0.5, 0.0, {"edge (1 -> 2)", "nominal_time_s"}},
      {2, 0.5, -3.0, {"edge (1 -> 2)", "nominal_time_s", "-3"}},
      {2, 0.5, nan, {"edge (1 -> 2)", "nominal_time_s", "nan"}},
      {2, 0.5, std::numeric_limits<double>::infinity(), {"edge (1 -> 2)", "nominal_time_s", "inf"}},
      {7, 0.5, 1.0, {"edge (1 -> 7)", "'to' state 7"}},
      {-1, 0.5, 1.0, {"edge (1 -> -1)", "'to' state -1"}},
      {1, 0.5, 1.0, {"edge (1 -> 1)", "self-loop"}},
  };
  for (const Case& c : cases)
  {
    TransitionGraph graph(3);
    graph.addEdge(0, 1, 0.9, 1.0);
    graph.addEdge(1, c.to, c.p, c.time_s);
    for (const std::string& fragment : c.fragments)
    {
      EXPECT_NE(graph.validate().find(fragment), std::string::npos) << graph.validate();
      test::expectInvalidArgument([&] { MdpModel(graph, 0, r1Params()); }, fragment);
      test::expectInvalidArgument([&] { astarShortestTime(graph, 0, 2); }, fragment);
    }
  }
  TransitionGraph duplicate(3);
  duplicate.addEdge(0, 1, 0.9, 1.0);
  duplicate.addEdge(0, 1, 0.8, 1.0);
  test::expectInvalidArgument([&] { duplicate.throwIfInvalid(); }, "edge (0 -> 1): duplicate");

  TransitionGraph graph(3);
  test::expectInvalidArgument([&] { graph.addEdge(3, 0, 0.5, 1.0); }, "edge (3 -> 0): 'from' state 3");
  test::expectInvalidArgument([&] { graph.addEdge(-2, 0, 0.5, 1.0); }, "'from' state -2");
  graph.addEdge(0, 1, 0.9, 1.0);
  EXPECT_EQ(graph.validate(), "");
  test::expectInvalidArgument([&] { MdpModel(graph, 3, r1Params()); }, "'goal' state 3");
  test::expectInvalidArgument([&] { MdpModel(graph, -1, r1Params()); }, "'goal' state -1");

  TransitionGraph mismatched(3);
  mismatched.out_edges.pop_back();
  EXPECT_NE(mismatched.validate().find("num_states"), std::string::npos);
}

TEST(MdpBadInput, ParametersAreValidated)
{
  const TransitionGraph graph = tableOneGraph();
  for (double discount : {0.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN()})
  {
    test::expectInvalidArgument([&] { MdpModel(graph, 3, r1Params(discount)); }, "discount");
  }
  for (double weight : {-0.1, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()})
  {
    test::expectInvalidArgument([&] { MdpModel(graph, 3, r2Params(weight)); }, "time_weight");
  }
  const MdpModel model(graph, 3, r1Params());
  PolicyIterationOptions policy_options;
  policy_options.gauss_seidel_tolerance = 0.0;
  test::expectInvalidArgument([&] { solvePolicyIteration(model, policy_options); }, "gauss_seidel_tolerance");
  ValueIterationOptions value_options;
  value_options.max_sweeps = 0;
  test::expectInvalidArgument([&] { solveValueIteration(model, value_options); }, "max_sweeps");
  test::expectInvalidArgument([&] { followPolicy(Policy(5, -1), 5, 3); }, "'start' state 5");
  test::expectInvalidArgument([&] { pathSuccessProbability(graph, {0, 3}); }, "(0 -> 3)");
}

}  // namespace
