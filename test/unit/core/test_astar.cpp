// A* (the paper's baseline): optimal nominal time against brute force, the heuristic's effect, bad input.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_support.h"
#include "uav_mdp_nav/core/planning/astar.h"
#include "uav_mdp_nav/core/planning/policy_path.h"
#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/core/planning/random_geometric_graph.h"

namespace
{
using namespace uav_mdp_nav::core;
namespace test = uav_mdp_nav::test;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The least sum of nominal times over all simple paths start -> goal (infinity if none).
double bruteForceShortestTime(const TransitionGraph& graph, int start, int goal)
{
  double best = kInfinity;
  test::forEachSimplePath(graph, start, goal,
                          [&](const std::vector<const TransitionEdge*>& hops)
                          {
                            double time_s = 0.0;
                            for (const TransitionEdge* hop : hops)
                            {
                              time_s += hop->nominal_time_s;
                            }
                            best = std::min(best, time_s);
                          });
  return best;
}

/// The exact remaining time of every state to `goal` (Dijkstra on reversed hops, O(N^2), for small graphs).
std::vector<double> exactTimeToGoal(const TransitionGraph& graph, int goal)
{
  std::vector<double> time_s(graph.num_states, kInfinity);
  std::vector<char> done(graph.num_states, 0);
  time_s[goal] = 0.0;
  for (int round = 0; round < graph.num_states; ++round)
  {
    int best = -1;
    for (int s = 0; s < graph.num_states; ++s)
    {
      if (!done[s] && (best < 0 || time_s[s] < time_s[best]))
      {
        best = s;
      }
    }
    done[best] = 1;
    for (int s = 0; s < graph.num_states; ++s)
    {
      for (const TransitionEdge& edge : graph.out_edges[s])
      {
        if (edge.to == best)
        {
          time_s[s] = std::min(time_s[s], edge.nominal_time_s + time_s[best]);
        }
      }
    }
  }
  return time_s;
}

TEST(Astar, ReturnsTheBruteForceShortestTimeOnRandomGraphs)
{
  RandomSource rng(99);
  int found = 0, not_found = 0;
  for (int trial = 0; trial < 300; ++trial)
  {
    const TransitionGraph graph = test::randomSmallGraph(rng);
    const int goal = graph.num_states - 1;
    const std::vector<double> exact = exactTimeToGoal(graph, goal);
    // Admissible but not consistent: a random fraction of the true remaining time per state.
    std::vector<double> fraction(graph.num_states);
    for (double& f : fraction)
    {
      f = rng.uniform01();
    }
    const TimeHeuristic inconsistent = [&](int s) { return std::isinf(exact[s]) ? 1e9 : fraction[s] * exact[s]; };
    const TimeHeuristic perfect = [&](int s) { return std::isinf(exact[s]) ? 1e9 : exact[s]; };
    for (int start = 0; start < graph.num_states; ++start)
    {
      SCOPED_TRACE("trial " + std::to_string(trial) + " start " + std::to_string(start));
      const double brute_force = bruteForceShortestTime(graph, start, goal);
      for (const TimeHeuristic& heuristic : {TimeHeuristic{}, inconsistent, perfect})
      {
        const AstarResult result = astarShortestTime(graph, start, goal, heuristic);
        ASSERT_EQ(result.found, !std::isinf(brute_force));
        if (!result.found)
        {
          EXPECT_TRUE(result.path.empty());
          continue;
        }
        EXPECT_NEAR(result.nominal_time_s, brute_force, 1e-9);
        ASSERT_EQ(result.path.front(), start);
        ASSERT_EQ(result.path.back(), goal);
        EXPECT_NEAR(pathNominalTime(graph, result.path), result.nominal_time_s, 1e-12);
        EXPECT_NEAR(pathSuccessProbability(graph, result.path), result.success_probability, 1e-15);
      }
      (std::isinf(brute_force) ? not_found : found) += 1;
    }
  }
  EXPECT_GT(found, 800);
  EXPECT_GT(not_found, 50);
}

TEST(Astar, AnAdmissibleHeuristicExpandsFewerStatesForTheSameTime)
{
  RandomGeometricGraphParams params;
  params.num_states = 2000;
  params.seed = 5;
  const GeometricGraph geometric = makeRandomGeometricGraph(params);
  RandomSource rng(6);
  long expanded_dijkstra = 0, expanded_astar = 0;
  int searches = 0;
  for (int query = 0; query < 40; ++query)
  {
    const int start = static_cast<int>(rng.uniform01() * params.num_states);
    const int goal = static_cast<int>(rng.uniform01() * params.num_states);
    const TimeHeuristic euclidean = [&](int s)
    { return (geometric.positions[s] - geometric.positions[goal]).norm() / params.speed_mps; };
    const AstarResult dijkstra = astarShortestTime(geometric.graph, start, goal);
    const AstarResult astar = astarShortestTime(geometric.graph, start, goal, euclidean);
    ASSERT_EQ(dijkstra.found, astar.found);
    if (!astar.found)
    {
      continue;
    }
    ++searches;
    EXPECT_NEAR(astar.nominal_time_s, dijkstra.nominal_time_s, 1e-9);
    EXPECT_LE(astar.expanded_states, dijkstra.expanded_states);
    expanded_dijkstra += dijkstra.expanded_states;
    expanded_astar += astar.expanded_states;
  }
  EXPECT_GT(searches, 30);
  EXPECT_LT(expanded_astar * 2, expanded_dijkstra);  // at least halves the work on a roadmap
}

TEST(Astar, FollowsTheHeuristicItIsGiven)
{
  // Two routes 0 -> 1 -> 3 (2 s) and 0 -> 2 -> 3 (3 s). An inadmissible estimate at 1 hides the fast route: A*
  // trusts the heuristic, so it returns the slow one (this is why the caller must pass an admissible one).
  TransitionGraph graph(4);
  graph.addEdge(0, 1, 0.5, 1.0);
  graph.addEdge(1, 3, 0.5, 1.0);
  graph.addEdge(0, 2, 1.0, 1.5);
  graph.addEdge(2, 3, 1.0, 1.5);
  const AstarResult honest = astarShortestTime(graph, 0, 3);
  EXPECT_EQ(honest.path, (std::vector<int>{0, 1, 3}));
  EXPECT_DOUBLE_EQ(honest.nominal_time_s, 2.0);
  EXPECT_DOUBLE_EQ(honest.success_probability, 0.25);
  const AstarResult misled = astarShortestTime(graph, 0, 3, [](int s) { return s == 1 ? 100.0 : 0.0; });
  EXPECT_EQ(misled.path, (std::vector<int>{0, 2, 3}));
  EXPECT_DOUBLE_EQ(misled.nominal_time_s, 3.0);
  EXPECT_DOUBLE_EQ(misled.success_probability, 1.0);
  // The perfect heuristic expands exactly the optimal path.
  const AstarResult perfect =
      astarShortestTime(graph, 0, 3, [](int s) { return s == 0 ? 2.0 : (s == 1 ? 1.0 : (s == 2 ? 1.5 : 0.0)); });
  EXPECT_EQ(perfect.path, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(perfect.expanded_states, 3);
}

TEST(Astar, TrivialAndUnreachableQueries)
{
  TransitionGraph graph(3);
  graph.addEdge(0, 1, 0.0, 2.0);  // A* ignores p, even p = 0
  const AstarResult same = astarShortestTime(graph, 1, 1);
  EXPECT_TRUE(same.found);
  EXPECT_EQ(same.path, (std::vector<int>{1}));
  EXPECT_EQ(same.nominal_time_s, 0.0);
  EXPECT_EQ(same.success_probability, 1.0);
  const AstarResult risky = astarShortestTime(graph, 0, 1);
  EXPECT_TRUE(risky.found);
  EXPECT_EQ(risky.success_probability, 0.0);
  const AstarResult none = astarShortestTime(graph, 0, 2);
  EXPECT_FALSE(none.found);
  EXPECT_TRUE(none.path.empty());
}

TEST(Astar, BadInputIsRejectedByName)
{
  TransitionGraph graph(3);
  graph.addEdge(0, 1, 0.5, 1.0);
  graph.addEdge(1, 2, 0.5, 1.0);
  test::expectInvalidArgument([&] { astarShortestTime(graph, 3, 2); }, "'start' state 3");
  test::expectInvalidArgument([&] { astarShortestTime(graph, 0, -1); }, "'goal' state -1");
  test::expectInvalidArgument([&] { astarShortestTime(graph, 0, 2, [](int) { return -1.0; }); },
                              "heuristic at state 0");
  test::expectInvalidArgument([&]
                              { astarShortestTime(graph, 0, 2, [](int s) { return s == 1 ? std::nan("") : 0.0; }); },
                              "heuristic at state 1");
  graph.out_edges[1][0].nominal_time_s = -2.0;
  test::expectInvalidArgument([&] { astarShortestTime(graph, 0, 2); }, "edge (1 -> 2): 'nominal_time_s'");
}

}  // namespace
