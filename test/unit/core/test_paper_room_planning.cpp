// End to end on the shipped paper_room map and roadmap: Algorithm 1 on the distance field, then the Planner.
// Without the estimation-error model every hop is certain (the modelling issue of docs/planning_notes.md); with a
// pessimistic belief error the wall crossings are graded and the MDPs avoid the risky one.
#include <algorithm>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/planning/roadmap_graph.h"
#include "estimator_test_support.h"
#include "paper_room.h"

namespace
{
using namespace uav_mdp_nav::core;
using uav_mdp_nav::test::PaperRoom;
using uav_mdp_nav::test::paperRoom;
}  // namespace

TEST(PaperRoomPlanning, WithoutTheBeliefErrorEveryHopIsCertain)
{
  const PaperRoom& room = paperRoom();
  TransitionEstimatorParams params;
  params.samples = 200;
  params.estimation_error = EstimationErrorParams{};
  const std::vector<HopEstimate> estimates = estimateTransitions(room.field, directedHops(room.roadmap), params);
  for (const HopEstimate& e : estimates)
  {
    EXPECT_EQ(e.probability, 1.0) << e.from << " -> " << e.to;  // even through the 0.8 m gap
  }
}

// With the pessimistic belief error of Table I the west gap is clearly riskier than the middle one, A* takes it
// and R1 does not. Which route R2 takes is close to its decision boundary on some pairs (docs/planning_notes.md),
// so only what holds whatever it picks is asserted: R1 >= R2 >= A* in success, A* <= R2 <= R1 in time.
TEST(PaperRoomPlanning, PessimisticBeliefErrorGradesTheCrossingsAndTheMdpsAvoidTheWestGap)
{
  const PaperRoom& room = paperRoom();
  TransitionEstimatorParams params;
  params.samples = 1000;
  params.estimation_error.position_std_m = 0.08;
  params.estimation_error.correlation_time_s = 3.0;
  const std::vector<HopEstimate> estimates = estimateTransitions(room.field, directedHops(room.roadmap), params);
  // Into the west gap (12), the middle gap (27), the east passage (13): narrower is riskier, beyond the intervals.
  const HopEstimate& west = estimateOf(estimates, 8, 12);
  const HopEstimate& middle = estimateOf(estimates, 9, 27);
  const HopEstimate& east = estimateOf(estimates, 11, 13);
  EXPECT_LT(west.ci95_high, middle.ci95_low);
  // The middle gap and the east passage are as safe within the Monte Carlo error (4,000 rollouts, seeds 1-4: 0.9905
  // to 0.9930 against 0.9902 to 0.9950, scalar path and lanes alike): the middle is not safer beyond the interval.
  EXPECT_LE(middle.probability, east.ci95_high);

  const Planner planner(room.roadmap, estimates);  // R2 with the default half-life
  auto crosses = [](const PlanResult& result, int state)
  { return std::find(result.path.begin(), result.path.end(), state) != result.path.end(); };
  for (const auto& [start, goal] : {std::pair<int, int>{10, 14}, {8, 19}})
  {
    const PlanResult astar = planner.plan(start, goal, PlanningAlgorithm::Astar);
    const PlanResult r1 = planner.plan(start, goal, PlanningAlgorithm::MdpR1);
    const PlanResult r2 = planner.plan(start, goal, PlanningAlgorithm::MdpR2);
    const std::string pair = std::to_string(start) + " -> " + std::to_string(goal);
    EXPECT_TRUE(crosses(astar, 12)) << pair;  // A*: the short way, through the west gap
    EXPECT_FALSE(crosses(r1, 12)) << pair;    // R1: the middle gap or the east passage (within the MC error)
    EXPECT_GT(r1.path_success_probability, astar.path_success_probability + 0.05) << pair;
    EXPECT_GE(r2.path_success_probability, astar.path_success_probability) << pair;
    EXPECT_LE(r2.path_success_probability, r1.path_success_probability + 1e-12) << pair;
    EXPECT_LE(astar.path_nominal_time_s, r2.path_nominal_time_s + 1e-9) << pair;
    EXPECT_LE(r2.path_nominal_time_s, r1.path_nominal_time_s + 1e-9) << pair;
  }
}
