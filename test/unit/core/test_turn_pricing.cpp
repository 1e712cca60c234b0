// Turns in place priced into the MDPs' time: the turn-time table, the arrival-heading graph, R1's tie-break by
// time, and the Planner choosing routes with them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_support.h"

#include "uav_mdp_nav/core/planning/arrival_heading_mdp.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/planning/policy_iteration.h"
#include "uav_mdp_nav/core/planning/policy_path.h"
#include "uav_mdp_nav/core/planning/random_geometric_graph.h"
#include "uav_mdp_nav/core/motion/turn_time.h"

namespace
{
using namespace uav_mdp_nav::core;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

HopEstimate estimate(int from, int to, double p, double nominal_time_s)
{
  return uav_mdp_nav::test::hopEstimate(from, to, p, nominal_time_s, 1000);
}

/// Start 1 at (0, 0), goal 9 at (4, 0). Two routes of equal hop time 10 s and equal p: via 2 at (2, 2) (two 90-degree
/// corners... 45 degrees out, 90 at 2, 45 in) and straight via 5 at (2, 0). State 2 has the lower id, so without
/// turns priced R1's tie goes to it.
struct TwoRoutes
{
  Roadmap roadmap;
  std::vector<HopEstimate> estimates;

  explicit TwoRoutes(double zigzag_p = 1.0, double straight_p = 1.0, double straight_hop_time_s = 5.0)
  {
    roadmap.addNode(1, 0.0, 0.0);
    roadmap.addNode(2, 2.0, 2.0);
    roadmap.addNode(5, 2.0, 0.0);
    roadmap.addNode(9, 4.0, 0.0);
    for (const auto& [a, b, p, t] :
         std::vector<std::tuple<int, int, double, double>>{{1, 2, zigzag_p, 5.0},
                                                           {2, 9, zigzag_p, 5.0},
                                                           {1, 5, straight_p, straight_hop_time_s},
                                                           {5, 9, straight_p, straight_hop_time_s}})
    {
      roadmap.addEdge(a, b);
      estimates.push_back(estimate(a, b, p, t));
      estimates.push_back(estimate(b, a, p, t));
    }
  }
};
}  // namespace

TEST(TurnTimeTable, GrowsWithTheAngleAndIsSymmetricAndWraps)
{
  const ControllerParams controller;
  const TurnTimeTable turns(controller);
  EXPECT_LT(turns.seconds(0.0, 0.0), 0.1);
  double previous = -1.0;
  for (double angle = 0.0; angle <= M_PI; angle += 0.1)
  {
    const double t = turns.seconds(0.3, 0.3 + angle);
    EXPECT_GE(t, previous) << angle;
    EXPECT_NEAR(t, turns.seconds(0.3 + angle, 0.3), 1e-12) << "left and right turns take as long";
    previous = t;
  }
  // Half a turn at the heading law's 0.5 rad/s limit takes at least pi / 0.5, plus its tanh tail.
  EXPECT_GT(turns.seconds(0.0, M_PI), M_PI / controller.heading_gain_radps);
  EXPECT_LT(turns.seconds(0.0, M_PI), M_PI / controller.heading_gain_radps + 6.0);
  // The short way round: 3.1 -> -3.1 is a 0.08 rad turn.
  EXPECT_NEAR(turns.seconds(3.1, -3.1), turns.seconds(0.0, 2 * M_PI - 6.2), 1e-9);
  EXPECT_EQ(turns.seconds(kNaN, 1.0), 0.0);  // unknown heading: free
  ControllerParams slow = controller;
  slow.heading_gain_radps = 0.25;
  EXPECT_GT(TurnTimeTable(slow).seconds(0.0, 1.5), 1.5 * turns.seconds(0.0, 1.5));
  slow.heading_gain_radps = -1.0;
  EXPECT_THROW(TurnTimeTable{slow}, std::invalid_argument);
}

TEST(ArrivalHeadingGraph, OneStatePerArrivalAndHopTimesGainTheTurn)
{
  const TwoRoutes routes;
  const RoadmapTransitionGraph built = buildTransitionGraph(routes.roadmap, routes.estimates);
  std::vector<PlanarPoint> positions;
  for (int s = 0; s < built.index.size(); ++s)
  {
    positions.push_back({routes.roadmap.node(built.index.idOf(s)).x, routes.roadmap.node(built.index.idOf(s)).y});
  }
  const TurnTimeTable turns{ControllerParams{}};
  const int start = built.index.indexOf(1), goal = built.index.indexOf(9), via = built.index.indexOf(2);
  const ArrivalHeadingGraph derived = buildArrivalHeadingGraph(built.graph, positions, start, 0.0, goal, turns);
  // 8 hops, 2 of them into the goal: 6 arrival states + the start + the goal.
  ASSERT_EQ(derived.graph.num_states, 8);
  EXPECT_TRUE(derived.graph.validate().empty()) << derived.graph.validate();
  EXPECT_EQ(derived.state[derived.start], start);
  EXPECT_EQ(derived.state[derived.goal], goal);
  EXPECT_TRUE(derived.graph.out_edges[derived.goal].empty());
  // At 2, arrived from 1 (facing 45 degrees): the hop to 9 (-45 degrees) costs a 90-degree turn on top of its 5 s.
  for (int d = 0; d < derived.graph.num_states; ++d)
  {
    if (derived.state[d] == via && derived.arrived_from[d] == start)
    {
      const TransitionEdge* hop = derived.graph.findEdge(d, derived.goal);
      ASSERT_NE(hop, nullptr);
      EXPECT_NEAR(hop->nominal_time_s, 5.0 + turns.seconds(M_PI / 4, -M_PI / 4), 1e-9);
      EXPECT_EQ(hop->success_probability, 1.0);
    }
  }
  // From the start facing east: to 5 (east) no turn, to 2 a 45-degree one.
  const auto start_hop = [&](int to_id)
  {
    for (const TransitionEdge& e : derived.graph.out_edges[derived.start])
    {
      if (derived.state[e.to] == built.index.indexOf(to_id))
      {
        return e.nominal_time_s;
      }
    }
    return -1.0;
  };
  EXPECT_NEAR(start_hop(5), 5.0 + turns.seconds(0.0, 0.0), 1e-9);
  EXPECT_NEAR(start_hop(2), 5.0 + turns.seconds(0.0, M_PI / 4), 1e-9);
  EXPECT_THROW(buildArrivalHeadingGraph(built.graph, positions, start, 0.0, start, turns), std::invalid_argument);
  positions.pop_back();
  EXPECT_THROW(buildArrivalHeadingGraph(built.graph, positions, start, 0.0, goal, turns), std::invalid_argument);
}

TEST(SafestThenFastest, KeepsR1sValueAndNeverFliesLongerOnRandomGraphs)
{
  int ties_broken = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed)
  {
    RandomGeometricGraphParams params;
    params.num_states = 60;
    params.mean_out_degree = 6.0;
    params.seed = seed;
    params.max_risk_per_m = seed % 2 == 0 ? 0.0 : 0.3;  // even seeds: every hop certain, all routes tie in R1
    const GeometricGraph random = makeRandomGeometricGraph(params);
    const int goal = static_cast<int>(seed % params.num_states);
    MdpParams r1;
    r1.reward = RewardKind::R1GoalReached;
    const MdpSolution plain = solvePolicyIteration(MdpModel(random.graph, goal, r1));
    const MdpSolution tie_broken = solveSafestThenFastest(random.graph, goal);
    const PolicyOutcomes plain_outcomes = policyOutcomes(random.graph, plain.policy, goal);
    const PolicyOutcomes outcomes = policyOutcomes(random.graph, tie_broken.policy, goal);
    for (int s = 0; s < random.graph.num_states; ++s)
    {
      EXPECT_NEAR(tie_broken.value[s], plain.value[s], 1e-12) << "seed " << seed << " state " << s;
      if (s != goal)  // V is 0 at the terminal goal, P(reach) 1
      {
        EXPECT_NEAR(outcomes.success_probability[s], plain.value[s], 1e-9) << "seed " << seed << " state " << s;
      }
      if (seed % 2 == 0 && plain.value[s] > 0.0)
      {
        // All hops certain: the tie-broken policy flies the least-time route, never a slower one.
        EXPECT_LE(outcomes.time_to_goal_s[s], plain_outcomes.time_to_goal_s[s] + 1e-9) << "seed " << seed;
        ties_broken += outcomes.time_to_goal_s[s] < plain_outcomes.time_to_goal_s[s] - 1e-9 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(ties_broken, 0) << "the graphs should have ties that the id order breaks badly";
}

TEST(PlannerTurns, R1BreaksItsTieByTheTurnsAndR2TradesThem)
{
  PlannerParams priced;
  PlannerParams hop_times_only;
  hop_times_only.price_turns = false;
  {
    const TwoRoutes tie;  // equal p = 1 and equal hop times: only the turns differ
    const PlanResult r1_plain =
        Planner(tie.roadmap, tie.estimates, hop_times_only).plan(1, 9, PlanningAlgorithm::MdpR1);
    const PlanResult r1 = Planner(tie.roadmap, tie.estimates, priced).plan(1, 9, PlanningAlgorithm::MdpR1, 0.0);
    EXPECT_EQ(r1.path, (std::vector<int>{1, 5, 9}));  // straight: no turn at all
    EXPECT_NEAR(r1.path_turn_time_s, 2 * TurnTimeTable(ControllerParams{}).seconds(0.0, 0.0), 1e-9);
    EXPECT_NEAR(r1.value_at_start, 1.0, 1e-12);
    EXPECT_EQ(r1_plain.path.size(), 3u);  // either: a tie by hop times, broken by the hops' own time (equal)
  }
  {
    // The straight route's hops are 1 s slower each, the zigzag's two 45-degree and one 90-degree turns cost more.
    const TwoRoutes slower_straight(1.0, 1.0, 6.0);
    const PlanResult r2_plain = Planner(slower_straight.roadmap, slower_straight.estimates, hop_times_only)
                                    .plan(1, 9, PlanningAlgorithm::MdpR2);
    const PlanResult r2 =
        Planner(slower_straight.roadmap, slower_straight.estimates, priced).plan(1, 9, PlanningAlgorithm::MdpR2, 0.0);
    EXPECT_EQ(r2_plain.path, (std::vector<int>{1, 2, 9}));  // 10 s of hops beat 12 s
    EXPECT_EQ(r2.path, (std::vector<int>{1, 5, 9}));        // 12 s straight beat 10 s + ~6 s of turns
    EXPECT_GT(r2.value_at_start, 0.0);
    // Time left at the start: hops and the turns between them (the first turn is the drone's own heading's).
    const auto at = std::find(r2.policy_states.begin(), r2.policy_states.end(), 1) - r2.policy_states.begin();
    EXPECT_NEAR(r2.policy_time_to_goal_s[at], 12.0 + TurnTimeTable(ControllerParams{}).seconds(0.0, 0.0), 1e-9);
    // Facing the zigzag's first hop, the straight route's first turn (45 degrees) costs more than the zigzag's
    // 90 degrees at 2 saves over 2 s of hops: the start heading decides.
    const TurnTimeTable turns{ControllerParams{}};
    ASSERT_GT(2.0 + turns.seconds(0.0, M_PI / 4), turns.seconds(0.0, M_PI / 2));
    EXPECT_EQ(Planner(slower_straight.roadmap, slower_straight.estimates, priced)
                  .plan(1, 9, PlanningAlgorithm::MdpR2, M_PI / 4)
                  .path,
              (std::vector<int>{1, 2, 9}));
  }
  {
    // Safety first: a straight route that is less safe is not taken by R1 however many turns the safe one has.
    const TwoRoutes risky_straight(1.0, 0.9);
    const PlanResult r1 =
        Planner(risky_straight.roadmap, risky_straight.estimates, priced).plan(1, 9, PlanningAlgorithm::MdpR1, 0.0);
    EXPECT_EQ(r1.path, (std::vector<int>{1, 2, 9}));
    EXPECT_GT(r1.path_turn_time_s, 0.5 * M_PI / 0.5);
  }
  EXPECT_THROW(Planner(TwoRoutes().roadmap, TwoRoutes().estimates, priced)
                   .plan(1, 9, PlanningAlgorithm::MdpR1, std::numeric_limits<double>::infinity()),
               PlanningError);
}

TEST(PlannerTurnPricing, EachPolicyHopCarriesItsNominalTimeAndTheTurnBeforeIt)
{
  const TwoRoutes world;  // straight via 5 wins: 1 -> 5 -> 9
  const Planner planner(world.roadmap, world.estimates);
  const PlanResult plan = planner.plan(1, 9, PlanningAlgorithm::MdpR1);
  ASSERT_EQ(plan.path, (std::vector<int>{1, 5, 9}));
  ASSERT_EQ(plan.policy_hop_time_s.size(), plan.policy_states.size());
  ASSERT_EQ(plan.policy_turn_time_s.size(), plan.policy_states.size());
  const TurnTimeTable turns(PlannerParams{}.controller, PlannerParams{}.control_dt_s);
  for (std::size_t i = 0; i < plan.policy_states.size(); ++i)
  {
    const int state = plan.policy_states[i];
    if (plan.policy_next[i] < 0)
    {
      EXPECT_TRUE(std::isnan(plan.policy_hop_time_s[i])) << state;  // the goal has no hop
      continue;
    }
    EXPECT_EQ(plan.policy_hop_time_s[i], 5.0) << state;  // every hop of TwoRoutes' straight route and the zigzag's
  }
  const auto at = [&](int state)
  {
    const auto it = std::find(plan.policy_states.begin(), plan.policy_states.end(), state);
    return static_cast<std::size_t>(it - plan.policy_states.begin());
  };
  // Into 5 from 1 and on to 9: straight on, no turn. Nothing leads into the start: the half turn.
  EXPECT_NEAR(plan.policy_turn_time_s[at(5)], turns.seconds(0.0, 0.0), 1e-9);
  EXPECT_NEAR(plan.policy_turn_time_s[at(1)], turns.seconds(0.0, M_PI), 1e-9);
  EXPECT_GT(plan.policy_turn_time_s[at(1)], plan.policy_turn_time_s[at(5)] + 1.0);
}

TEST(PlannerPhaseRisks, ATurnRiskSteersR1AndTheFinalAlignmentAndMissesArePredicted)
{
  const TwoRoutes risky_straight(1.0, 0.9);  // zigzag 1.0 * 1.0, straight 0.9 * 0.9 = 0.81
  PhaseRisks risks;
  risks.turn = PhaseRiskTable(6);
  PhaseRiskCell sharp;  // |turn| >= 60 degrees at 2 fails one in five
  sharp.samples = 100;
  sharp.successes = 80;
  sharp.collisions = 20;
  for (int bin = 2; bin < 6; ++bin)
  {
    risks.turn.set(2, bin, sharp);
  }
  const PlanResult r1 = Planner(risky_straight.roadmap, risky_straight.estimates, PlannerParams{}, risks)
                            .plan(1, 9, PlanningAlgorithm::MdpR1, 0.0);
  EXPECT_EQ(r1.path, (std::vector<int>{1, 5, 9}));  // the zigzag's 90-degree turn at 2 sells 0.8 < 0.81
  EXPECT_NEAR(r1.predicted_success_probability, 0.81, 1e-12);
  EXPECT_NEAR(r1.value_at_start, 0.81, 1e-12);

  // The final alignment at 9: 0.95 straight on, 0.5 for any turn of 30 degrees or more to a requested heading.
  risks.final_align = PhaseRiskTable(6);
  PhaseRiskCell settle;
  settle.samples = 100;
  settle.successes = 95;
  settle.timeouts = 5;
  risks.final_align.set(9, 0, settle);
  settle.successes = 50;
  settle.timeouts = 50;
  for (int bin = 1; bin < 6; ++bin)  // the zigzag's arrival needs 135 degrees: no cheaper
  {
    risks.final_align.set(9, bin, settle);
  }
  const Planner aligned(risky_straight.roadmap, risky_straight.estimates, PlannerParams{}, risks);
  const PlanResult last_heading = aligned.plan(1, 9, PlanningAlgorithm::MdpR1, 0.0);
  EXPECT_NEAR(last_heading.predicted_success_probability, 0.81 * 0.95, 1e-12);
  const PlanResult quarter_turn = aligned.plan(1, 9, PlanningAlgorithm::MdpR1, 0.0, M_PI / 2);
  EXPECT_EQ(quarter_turn.path, (std::vector<int>{1, 5, 9}));
  EXPECT_NEAR(quarter_turn.predicted_success_probability, 0.81 * 0.5, 1e-12);
  const TurnTimeTable turns(PlannerParams{}.controller, PlannerParams{}.control_dt_s);
  EXPECT_NEAR(quarter_turn.predicted_time_s - last_heading.predicted_time_s, turns.seconds(0.0, M_PI / 2), 1e-9);

  // A miss of 1 -> 5 re-attached at 1 is not a failure: the policy flies 1 -> 5 again from there.
  TwoRoutes missing(1.0, 0.9);
  for (HopEstimate& e : missing.estimates)
  {
    if (e.from == 1 && e.to == 5)
    {
      e.successes = 800;
      e.misses = 100;
      e.probability = 0.8;
      e.reattached = {{1, 100}};
    }
  }
  const PlanResult with_miss =
      Planner(missing.roadmap, missing.estimates, PlannerParams{}, risks).plan(1, 9, PlanningAlgorithm::MdpR1, 0.0);
  ASSERT_EQ(with_miss.path, (std::vector<int>{1, 5, 9}));
  // From (1, heading unknown) the worst turn bin at 1 is 1: P = 0.8 / (1 - 0.1) of the rest, not 0.8 of it.
  EXPECT_NEAR(with_miss.predicted_success_probability, (0.8 + 0.1 * 0.8 / 0.9) * 0.9 * 0.95, 1e-9);
  EXPECT_GT(with_miss.predicted_success_probability, with_miss.path_success_probability * 0.95);
}
