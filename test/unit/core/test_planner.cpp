// The roadmap -> hops -> TransitionGraph glue and the Planner facade (A*, MDP-R1, MDP-R2) in roadmap ids, and the
// A* heuristic's admissibility against the closed loop's nominal times on paper_room.
#include <cmath>
#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "graph_test_support.h"
#include "paper_room.h"

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/planning/roadmap_graph.h"

namespace
{
using namespace uav_mdp_nav::core;

HopEstimate estimate(int from, int to, double p, double nominal_time_s)
{
  return uav_mdp_nav::test::hopEstimate(from, to, p, nominal_time_s, 100);
}

/// Table I in miniature, ids deliberately sparse: start 10, goal 50; a short risky route via 20 (p 0.6 per hop),
/// a middle one via 40 (0.85) and a long safe one via 30 (0.99). 60 is isolated; 70 hangs off 10 by a hop that
/// never succeeds.
struct TableOne
{
  Roadmap roadmap;
  std::vector<HopEstimate> estimates;

  TableOne()
  {
    roadmap.addNode(10, 0.0, 0.0);
    roadmap.addNode(20, 2.0, 0.0);
    roadmap.addNode(30, 2.0, 3.0);
    roadmap.addNode(40, 2.0, 1.2);
    roadmap.addNode(50, 4.0, 0.0);
    roadmap.addNode(60, 9.0, 9.0);
    roadmap.addNode(70, -2.0, 0.0);
    const std::vector<std::pair<int, int>> edges = {{10, 20}, {20, 50}, {10, 30}, {30, 50},
                                                    {10, 40}, {40, 50}, {10, 70}};
    const std::map<int, double> risk = {{20, 0.6}, {30, 0.99}, {40, 0.85}, {70, 0.0}};
    for (const auto& [a, b] : edges)
    {
      roadmap.addEdge(a, b);
      const int via = a == 10 ? b : a;
      const RoadmapNode& na = roadmap.node(a);
      const RoadmapNode& nb = roadmap.node(b);
      const double time = std::hypot(nb.x - na.x, nb.y - na.y) / 0.4 + 2.0;  // at most V_max, plus turning
      estimates.push_back(estimate(a, b, risk.at(via), time));
      estimates.push_back(estimate(b, a, risk.at(via), time));
    }
  }
};

void expectErrorNaming(const std::function<void()>& call, const std::string& text)
{
  try
  {
    call();
    ADD_FAILURE() << "no exception; expected one naming '" << text << "'";
  }
  catch (const std::exception& e)
  {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(RoadmapGraph, BothDirectionsOfEveryEdge)
{
  const Roadmap& roadmap = uav_mdp_nav::test::paperRoom().roadmap;
  const std::vector<Hop> hops = directedHops(roadmap);
  ASSERT_EQ(hops.size(), 2 * roadmap.edgeCount());
  std::set<std::pair<int, int>> seen;
  for (const Hop& hop : hops)
  {
    EXPECT_TRUE(roadmap.hasEdge(hop.from, hop.to));
    EXPECT_EQ(hop.from_x, roadmap.node(hop.from).x);
    EXPECT_EQ(hop.to_y, roadmap.node(hop.to).y);
    EXPECT_TRUE(seen.insert({hop.from, hop.to}).second) << hop.from << " -> " << hop.to;
  }
  for (const RoadmapEdge& edge : roadmap.edges())
  {
    EXPECT_TRUE(seen.count({edge.from, edge.to}) && seen.count({edge.to, edge.from}));
  }
}

TEST(RoadmapGraph, SparseIdsMapToContiguousIndicesBothWays)
{
  const TableOne table;
  const RoadmapTransitionGraph built = buildTransitionGraph(table.roadmap, table.estimates);
  ASSERT_EQ(built.index.size(), 7);
  for (int i = 0; i < built.index.size(); ++i)
  {
    EXPECT_EQ(built.index.indexOf(built.index.idOf(i)), i);
  }
  EXPECT_EQ(built.index.indexOf(99), -1);
  EXPECT_EQ(built.graph.numEdges(), 14);
  const TransitionEdge* edge = built.graph.findEdge(built.index.indexOf(10), built.index.indexOf(40));
  ASSERT_NE(edge, nullptr);
  EXPECT_DOUBLE_EQ(edge->success_probability, 0.85);
}

TEST(RoadmapGraph, EstimatesThatAreNotRoadmapHopsAreRejected)
{
  TableOne table;
  std::vector<HopEstimate> wrong = table.estimates;
  wrong.push_back(estimate(20, 30, 0.5, 5.0));
  expectErrorNaming([&] { buildTransitionGraph(table.roadmap, wrong); }, "hop (20 -> 30) is not an edge");
  wrong = table.estimates;
  wrong.push_back(table.estimates.front());
  expectErrorNaming([&] { buildTransitionGraph(table.roadmap, wrong); }, "given twice");
  // A hop whose noise-free flight never arrives is no action, not an error.
  wrong = table.estimates;
  wrong[0].nominal_time_s = std::numeric_limits<double>::infinity();
  const RoadmapTransitionGraph built = buildTransitionGraph(table.roadmap, wrong);
  EXPECT_EQ(built.unflyable_hops.size(), 1u);
  EXPECT_EQ(built.graph.numEdges(), 13);
}

TEST(Planner, TableOneAstarShortRiskyR1SafestR2Between)
{
  const TableOne table;
  PlannerParams params;
  params.time_half_life_s = 5.0;  // 40 beats 30 (6.4 s faster, p 0.72 vs 0.98) below 14.5 s, 20 above 1.7 s
  params.price_turns = false;     // the paper's T: the hops' times (here with a turn allowance) alone
  const Planner planner(table.roadmap, table.estimates, params);
  const PlanResult astar = planner.plan(10, 50, PlanningAlgorithm::Astar);
  const PlanResult r1 = planner.plan(10, 50, PlanningAlgorithm::MdpR1);
  const PlanResult r2 = planner.plan(10, 50, PlanningAlgorithm::MdpR2);
  EXPECT_EQ(astar.path, (std::vector<int>{10, 20, 50}));
  EXPECT_EQ(r1.path, (std::vector<int>{10, 30, 50}));
  EXPECT_EQ(r2.path, (std::vector<int>{10, 40, 50}));
  EXPECT_NEAR(astar.path_success_probability, 0.36, 1e-12);
  EXPECT_NEAR(r1.path_success_probability, 0.99 * 0.99, 1e-12);
  EXPECT_NEAR(r1.value_at_start, r1.path_success_probability, 1e-12);  // R1: V = P(reach the goal)
  EXPECT_GT(r2.path_success_probability, astar.path_success_probability);
  EXPECT_LT(r2.path_success_probability, r1.path_success_probability);
  EXPECT_GT(r2.path_nominal_time_s, astar.path_nominal_time_s);
  EXPECT_LT(r2.path_nominal_time_s, r1.path_nominal_time_s);
  EXPECT_TRUE(r2.worth_flying);
  for (const PlanResult* result : {&astar, &r1, &r2})
  {
    ASSERT_EQ(result->hop_probabilities.size(), result->path.size() - 1);
    double product = 1.0;
    for (double p : result->hop_probabilities)
    {
      product *= p;
    }
    EXPECT_DOUBLE_EQ(product, result->path_success_probability);
    // The whole policy, in roadmap ids, agreeing with the path.
    ASSERT_EQ(result->policy_states.size(), 7u);
    ASSERT_EQ(result->policy_next.size(), 7u);
    for (std::size_t k = 0; k + 1 < result->path.size(); ++k)
    {
      const auto at = std::find(result->policy_states.begin(), result->policy_states.end(), result->path[k]);
      ASSERT_NE(at, result->policy_states.end());
      EXPECT_EQ(result->policy_next[at - result->policy_states.begin()], result->path[k + 1]);
    }
    for (std::size_t i = 0; i < result->policy_states.size(); ++i)
    {
      const int state = result->policy_states[i];
      if (state == 50 || state == 60 || (state == 70 && result->algorithm != PlanningAlgorithm::Astar))
      {
        EXPECT_EQ(result->policy_next[i], -1) << toString(result->algorithm) << " at " << state;
      }
      else
      {
        EXPECT_TRUE(table.roadmap.hasEdge(state, result->policy_next[i])) << state;
      }
    }
  }
  EXPECT_NEAR(astar.value_at_start, astar.path_nominal_time_s, 1e-12);
  // Predicted success and time left per state, following each policy: at the start they are the path's.
  for (const PlanResult* result : {&astar, &r1, &r2})
  {
    ASSERT_EQ(result->policy_success_probability.size(), 7u);
    ASSERT_EQ(result->policy_time_to_goal_s.size(), 7u);
    const auto at = [&](int id) {
      return std::find(result->policy_states.begin(), result->policy_states.end(), id) - result->policy_states.begin();
    };
    EXPECT_NEAR(result->policy_success_probability[at(10)], result->path_success_probability, 1e-12);
    EXPECT_NEAR(result->policy_time_to_goal_s[at(10)], result->path_nominal_time_s, 1e-9);
    EXPECT_EQ(result->policy_success_probability[at(50)], 1.0);
    EXPECT_EQ(result->policy_time_to_goal_s[at(50)], 0.0);
    EXPECT_EQ(result->policy_success_probability[at(60)], 0.0);  // isolated
    EXPECT_TRUE(std::isinf(result->policy_time_to_goal_s[at(60)]));
  }
  EXPECT_NEAR(r1.policy_success_probability[std::find(r1.policy_states.begin(), r1.policy_states.end(), 30) -
                                            r1.policy_states.begin()],
              0.99, 1e-12);
}

TEST(Planner, ShorteningTheHalfLifeTradesSuccessForTime)
{
  const TableOne table;
  PlannerParams params;
  params.price_turns = false;
  params.time_half_life_s = 1e9;  // time almost free: R2 is R1
  EXPECT_EQ(Planner(table.roadmap, table.estimates, params).plan(10, 50, PlanningAlgorithm::MdpR2).path,
            (std::vector<int>{10, 30, 50}));
  double previous_p = 2.0, previous_time = 1e9;
  int routes = 0;
  for (double half_life = 1e4; half_life >= 0.1; half_life /= 1.5)
  {
    params.time_half_life_s = half_life;
    const PlanResult r2 = Planner(table.roadmap, table.estimates, params).plan(10, 50, PlanningAlgorithm::MdpR2);
    ASSERT_TRUE(r2.worth_flying) << "half-life " << half_life;
    EXPECT_GT(r2.value_at_start, 0.0) << "half-life " << half_life;
    EXPECT_LE(r2.path_success_probability, previous_p) << "half-life " << half_life;
    EXPECT_LE(r2.path_nominal_time_s, previous_time) << "half-life " << half_life;
    routes += r2.path_success_probability < previous_p ? 1 : 0;
    previous_p = r2.path_success_probability;
    previous_time = r2.path_nominal_time_s;
  }
  EXPECT_EQ(routes, 3);  // the safe route, the middle one, then A*'s
  EXPECT_NEAR(previous_p, 0.36, 1e-12);
}

TEST(Planner, R2AnswersEvenWhenTimeIsDear)
{
  // The time cost of eq. 11 made every route worth < 0 here (time_weight 5) and R2 refused; the discount keeps
  // V = E[success * 2^(-T / h)] > 0 for any half-life, so R2 flies the fastest route instead.
  const TableOne table;
  PlannerParams params;
  params.time_half_life_s = 0.05;
  const Planner planner(table.roadmap, table.estimates, params);
  const PlanResult r2 = planner.plan(10, 50, PlanningAlgorithm::MdpR2);
  EXPECT_TRUE(r2.worth_flying);
  EXPECT_GT(r2.value_at_start, 0.0);
  EXPECT_EQ(r2.path, planner.plan(10, 50, PlanningAlgorithm::Astar).path);
  EXPECT_TRUE(r2.message.empty()) << r2.message;
}

TEST(Planner, UnknownOrUnreachableStatesAreNamed)
{
  const TableOne table;
  const Planner planner(table.roadmap, table.estimates);
  for (PlanningAlgorithm algorithm : {PlanningAlgorithm::Astar, PlanningAlgorithm::MdpR1, PlanningAlgorithm::MdpR2})
  {
    expectErrorNaming([&] { planner.plan(11, 50, algorithm); }, "start state 11 is not a state");
    expectErrorNaming([&] { planner.plan(10, 51, algorithm); }, "goal state 51 is not a state");
    expectErrorNaming([&] { planner.plan(10, 60, algorithm); }, "goal state 60 is unreachable from start state 10");
  }
  // 70 is joined by a hop that never succeeds: A* (which ignores p) goes there, the MDPs cannot.
  EXPECT_EQ(planner.plan(10, 70, PlanningAlgorithm::Astar).path, (std::vector<int>{10, 70}));
  expectErrorNaming([&] { planner.plan(10, 70, PlanningAlgorithm::MdpR1); }, "success probability > 0");
  const PlanResult here = planner.plan(50, 50, PlanningAlgorithm::MdpR2);
  EXPECT_EQ(here.path, (std::vector<int>{50}));
  EXPECT_EQ(here.path_success_probability, 1.0);
  PlanningAlgorithm parsed;
  EXPECT_TRUE(parsePlanningAlgorithm("mdp_r2", &parsed));
  EXPECT_EQ(parsed, PlanningAlgorithm::MdpR2);
  EXPECT_FALSE(parsePlanningAlgorithm("dijkstra", &parsed));
  PlannerParams bad;
  bad.time_half_life_s = 0.0;
  expectErrorNaming([&] { Planner(table.roadmap, table.estimates, bad); }, "time_half_life_s");
}

// A*'s heuristic, distance / V_max, must be a lower bound on the nominal time, which the closed loop measures
// (turn in place, DFL acceleration from rest, the heading stage). Checked on every directed hop of paper_room.
TEST(Planner, EuclideanOverMaxSpeedIsAdmissibleForTheClosedLoopsNominalTimes)
{
  const Roadmap& roadmap = uav_mdp_nav::test::paperRoom().roadmap;
  TransitionEstimatorParams params;
  double tightest = 1e9;
  for (const Hop& hop : directedHops(roadmap))
  {
    const double bound =
        std::hypot(hop.to_x - hop.from_x, hop.to_y - hop.from_y) / params.controller.max_linear_speed_mps;
    const double nominal = nominalTraverseTime(hop, params);
    ASSERT_TRUE(std::isfinite(nominal)) << hop.from << " -> " << hop.to;
    EXPECT_GE(nominal, bound) << hop.from << " -> " << hop.to;
    tightest = std::min(tightest, nominal / bound);
  }
  EXPECT_GT(tightest, 1.0);
  // And so A* on the real nominal times finds the least-time path (= the Dijkstra tree's time at the start).
  std::vector<HopEstimate> estimates;
  for (const Hop& hop : directedHops(roadmap))
  {
    estimates.push_back(estimate(hop.from, hop.to, 1.0, nominalTraverseTime(hop, params)));
  }
  PlannerParams hop_time_only;
  hop_time_only.price_turns = false;
  const Planner planner(roadmap, estimates, hop_time_only);
  // On the MDPs' clock (turns priced) A* minimises hop + turn time: never more than the hop-time route's.
  const Planner timed(roadmap, estimates);
  for (int start : {0, 3, 22})
  {
    const PlanResult astar = planner.plan(start, 15, PlanningAlgorithm::Astar);
    const int index = planner.index().indexOf(start);
    EXPECT_NEAR(astar.path_nominal_time_s, astar.policy_values[index], 1e-9);
    const PlanResult turned = timed.plan(start, 15, PlanningAlgorithm::Astar);
    EXPECT_NEAR(turned.value_at_start, turned.path_nominal_time_s + turned.path_turn_time_s, 1e-9);
    EXPECT_LE(turned.value_at_start, astar.path_nominal_time_s + astar.path_turn_time_s + 1e-9);
    EXPECT_GE(turned.path_nominal_time_s, astar.path_nominal_time_s - 1e-9);
  }
}
