// End to end on the shipped paper_room map and roadmap: Algorithm 1 on the distance field, then the Planner.
// Without the estimation-error model every hop is certain (the modelling issue of docs/planning_notes.md); with a
// pessimistic belief error the three wall crossings are graded and Table I's ordering appears.
#include <algorithm>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/footprint_collision.h"
#include "uav_mdp_nav/core/occupancy_map.h"
#include "uav_mdp_nav/core/planner.h"
#include "uav_mdp_nav/core/roadmap_graph.h"

namespace
{
using namespace uav_mdp_nav::core;

struct PaperRoom
{
  OccupancyMap map = OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room.yaml");
  DistanceFieldChecker field{map};
  Roadmap roadmap = Roadmap::load(std::string(UAV_SOURCE_DIR) + "/maps/paper_room_roadmap.yaml");
};

const HopEstimate& find(const std::vector<HopEstimate>& estimates, int from, int to)
{
  for (const HopEstimate& e : estimates)
  {
    if (e.from == from && e.to == to)
    {
      return e;
    }
  }
  throw std::runtime_error("no hop " + std::to_string(from) + " -> " + std::to_string(to));
}
}  // namespace

TEST(PaperRoomPlanning, WithoutTheBeliefErrorEveryHopIsCertain)
{
  const PaperRoom room;
  TransitionEstimatorParams params;
  params.samples = 200;
  params.estimation_error = EstimationErrorParams{};
  const std::vector<HopEstimate> estimates = estimateTransitions(room.field, directedHops(room.roadmap), params);
  for (const HopEstimate& e : estimates)
  {
    EXPECT_EQ(e.probability, 1.0) << e.from << " -> " << e.to;  // even through the 0.8 m gap
  }
}

TEST(PaperRoomPlanning, PessimisticBeliefErrorGradesTheCrossingsAndGivesTableOne)
{
  const PaperRoom room;
  TransitionEstimatorParams params;
  params.samples = 1000;
  params.estimation_error.position_std_m = 0.08;
  params.estimation_error.correlation_time_s = 3.0;
  const std::vector<HopEstimate> estimates = estimateTransitions(room.field, directedHops(room.roadmap), params);
  // Into the west gap (12), the middle gap (27), the east passage (13): narrower is riskier, beyond the intervals.
  const HopEstimate& west = find(estimates, 8, 12);
  const HopEstimate& middle = find(estimates, 9, 27);
  const HopEstimate& east = find(estimates, 11, 13);
  EXPECT_LT(west.ci95_high, middle.ci95_low);
  EXPECT_LE(middle.probability, east.probability);

  const Planner planner(room.roadmap, estimates);  // time_weight 0.1
  const PlanResult astar = planner.plan(10, 14, PlanningAlgorithm::Astar);
  const PlanResult r1 = planner.plan(10, 14, PlanningAlgorithm::MdpR1);
  const PlanResult r2 = planner.plan(10, 14, PlanningAlgorithm::MdpR2);
  auto crosses = [](const PlanResult& result, int state)
  { return std::find(result.path.begin(), result.path.end(), state) != result.path.end(); };
  EXPECT_TRUE(crosses(astar, 12));  // A*: the short way, through the west gap
  EXPECT_TRUE(crosses(r1, 13));     // R1: the safest, the east passage
  EXPECT_TRUE(crosses(r2, 27));     // R2: between, the middle gap
  EXPECT_LT(astar.path_success_probability, r2.path_success_probability);
  EXPECT_LT(r2.path_success_probability, r1.path_success_probability);
  EXPECT_LT(astar.path_nominal_time_s, r2.path_nominal_time_s);
  EXPECT_LT(r2.path_nominal_time_s, r1.path_nominal_time_s);
}
