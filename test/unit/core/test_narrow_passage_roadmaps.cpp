// Roadmaps through narrow passages: the free-space regions of the distance field, the refusal of a map with no
// free space, the seeded narrow-passage sampling, and the growth until each region holds one component, on seeded
// random maps with 0.7-0.9 m doors and baffles (narrow_passage_maps.h).
#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "narrow_passage_maps.h"
#include "roadmap_test_support.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/astar.h"
#include "uav_mdp_nav/core/planning/roadmap_graph.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"
#include "uav_mdp_nav/core/roadmap/region_coverage.h"

namespace
{
using uav_mdp_nav::core::CellIndex;
using uav_mdp_nav::core::DistanceFieldChecker;
using uav_mdp_nav::core::FclCollisionChecker;
using uav_mdp_nav::core::FreeSpaceRegions;
using uav_mdp_nav::core::OccupancyMap;
using uav_mdp_nav::core::PrmParams;
using uav_mdp_nav::core::Roadmap;

using NarrowPassageTest = uav_mdp_nav::test::PrmTest;

/// A 4 x 3 m map split at x = 2 m by a wall one cell thick with a gap of gap_cells cells (5 cm) from y = 1 m.
OccupancyMap wallWithGap(int gap_cells)
{
  OccupancyMap map(80, 60, 0.05, 0.0, 0.0);
  for (int iy = 0; iy < 60; ++iy)
  {
    if (iy < 20 || iy >= 20 + gap_cells)
    {
      map.setValue(CellIndex{40, iy}, uav_mdp_nav::core::kCellOccupied);
    }
  }
  return map;
}

TEST_F(NarrowPassageTest, FreeSpaceRegionsFollowTheGapWidth)
{
  // 0.7 m: 0.1 m to spare each side of the 0.5 m disc, one region. 0.45 m: the disc cannot pass, two regions.
  const OccupancyMap open_door = wallWithGap(14);
  const FreeSpaceRegions one(DistanceFieldChecker{open_door});
  ASSERT_EQ(one.count(), 1u);
  EXPECT_NEAR(one.regions()[0].min_x, 0.25, 0.05);
  EXPECT_NEAR(one.regions()[0].max_x, 3.75, 0.05);

  const OccupancyMap narrow_door = wallWithGap(9);
  const FreeSpaceRegions two(DistanceFieldChecker{narrow_door});
  ASSERT_EQ(two.count(), 2u);
  // Left room from x = 0.25, right room to 3.75; beside the wall (faces at x = 2.0 and 2.05) free centres stop
  // 0.25 m away, except in the mouth of the too-narrow gap, where they reach within sqrt(0.25^2 - 0.225^2) =
  // 0.11 m of the faces.
  const int left = two.regionAt(1.0, 1.5);
  const int right = two.regionAt(3.0, 1.5);
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  EXPECT_NE(left, right);
  EXPECT_GT(two.regions()[left].max_x, 1.75);
  EXPECT_LT(two.regions()[left].max_x, 2.0 - 0.109);
  EXPECT_LT(two.regions()[right].min_x, 2.30);
  EXPECT_GT(two.regions()[right].min_x, 2.05 + 0.109);
  EXPECT_NEAR(two.regions()[right].max_x, 3.75, 0.05);
  EXPECT_NEAR(two.regions()[left].min_y, 0.25, 0.05);
  EXPECT_NEAR(two.regions()[left].max_y, 2.75, 0.05);
  EXPECT_EQ(two.regionAt(2.02, 1.2), -1);  // on the wall
  EXPECT_EQ(two.regionAt(-1.0, 1.0), -1);  // off the map
  EXPECT_NE(two.regions()[left].boundingBoxText().find("[0.2"), std::string::npos);
}

TEST_F(NarrowPassageTest, MapWithoutFreeSpaceIsRefusedAtOnce)
{
  const auto refused_within_a_second = [](const OccupancyMap& map)
  {
    const DistanceFieldChecker field(map);
    EXPECT_EQ(FreeSpaceRegions(field).count(), 0u);
    PrmParams params;
    params.verify_with_fcl = false;
    const auto start = std::chrono::steady_clock::now();
    try
    {
      uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params);
      ADD_FAILURE() << "a map with no free space was accepted";
    }
    catch (const uav_mdp_nav::core::RoadmapError& e)
    {
      EXPECT_NE(std::string(e.what()).find("0.25 m footprint radius"), std::string::npos) << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  };
  refused_within_a_second(OccupancyMap(5, 1, 0.05, 0.0, 0.0));  // a 1 x 5-pixel image
  OccupancyMap all_unknown(100, 100, 0.05, 0.0, 0.0);           // free_thresh 0: nothing reads as free
  for (int iy = 0; iy < 100; ++iy)
  {
    for (int ix = 0; ix < 100; ++ix)
    {
      all_unknown.setValue(CellIndex{ix, iy}, uav_mdp_nav::core::kCellUnknown);
    }
  }
  refused_within_a_second(all_unknown);
}

TEST_F(NarrowPassageTest, TinyFreeSpaceEndsTheBuildInsteadOfSpinning)
{
  // One free pocket of 0.6 m x 0.6 m in a 20 x 20 m map: centres fit in a 0.1 m square, 1 / 40000 of the map.
  // Node count 1000 can't be reached in reasonable uniform sampling; the build must end on its own.
  OccupancyMap map(400, 400, 0.05, 0.0, 0.0);
  for (int iy = 0; iy < 400; ++iy)
  {
    for (int ix = 0; ix < 400; ++ix)
    {
      const bool pocket = ix >= 100 && ix < 112 && iy >= 100 && iy < 112;
      map.setValue(CellIndex{ix, iy}, pocket ? uav_mdp_nav::core::kCellFree : uav_mdp_nav::core::kCellOccupied);
    }
  }
  const DistanceFieldChecker field(map);
  ASSERT_EQ(FreeSpaceRegions(field).count(), 1u);
  PrmParams params;
  params.verify_with_fcl = false;
  params.connect_time_budget_s = 0.0;  // ends on the sampler's failure count, not on a clock
  const auto result = uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params);
  EXPECT_TRUE(result.sampling_exhausted);
  EXPECT_LT(result.roadmap.nodeCount(), 1000u);
}

TEST_F(NarrowPassageTest, ConnectingGrowthIsSeededAndJoinsTheRooms)
{
  // Few uniform states leave the rooms apart; the narrow-passage growth joins them, the same way for one seed.
  const auto drawn = uav_mdp_nav::test::randomNarrowPassageMap(3);
  const DistanceFieldChecker field(drawn.map);
  const FclCollisionChecker fcl_checker(drawn.map);
  PrmParams params;
  params.node_count = 60;
  params.seed = 11;
  params.connect_regions = false;
  const auto uniform_only = uav_mdp_nav::core::buildPrmRoadmap(drawn.map, field, &fcl_checker, params);
  EXPECT_FALSE(uniform_only.coverage.connected());
  EXPECT_EQ(uniform_only.connecting_nodes, 0u);

  params.connect_regions = true;
  params.connect_time_budget_s = 0.0;  // the node budget only: the roadmap must not depend on the clock
  const auto first = uav_mdp_nav::core::buildPrmRoadmap(drawn.map, field, &fcl_checker, params);
  const auto second = uav_mdp_nav::core::buildPrmRoadmap(drawn.map, field, &fcl_checker, params);
  EXPECT_TRUE(first.coverage.connected());
  EXPECT_GT(first.connecting_nodes, 0u);
  EXPECT_EQ(first.roadmap.componentCount(), 1u);
  EXPECT_TRUE(uav_mdp_nav::test::sameRoadmap(first.roadmap, second.roadmap));
  // The uniform states come first and are those of the uniform-only build.
  for (std::size_t i = 0; i < uniform_only.roadmap.nodeCount(); ++i)
  {
    EXPECT_EQ(first.roadmap.nodes()[i].x, uniform_only.roadmap.nodes()[i].x);
  }
  params.seed = 12;
  const auto other = uav_mdp_nav::core::buildPrmRoadmap(drawn.map, field, &fcl_checker, params);
  EXPECT_FALSE(uav_mdp_nav::test::sameRoadmap(first.roadmap, other.roadmap));
}

TEST_F(NarrowPassageTest, SealedRoomsAreSeparateRegionsEachWithOneComponent)
{
  OccupancyMap map = wallWithGap(0);  // a full wall: two rooms, no way between
  const DistanceFieldChecker field(map);
  PrmParams params;
  params.node_count = 200;
  params.verify_with_fcl = false;
  params.connect_time_budget_s = 0.0;
  const auto result = uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params);
  ASSERT_EQ(result.coverage.regions.size(), 2u);
  EXPECT_TRUE(result.coverage.connected());
  EXPECT_EQ(result.roadmap.componentCount(), 2u);
  // Growth stops as soon as each region holds one component: no state beyond the uniform ones is needed.
  EXPECT_EQ(result.connecting_nodes, 0u);
}

TEST_F(NarrowPassageTest, GoalInAnotherRegionOrComponentIsNamedBeforeAnyEstimate)
{
  const OccupancyMap sealed = wallWithGap(0);
  const FreeSpaceRegions regions(DistanceFieldChecker{sealed});
  Roadmap roadmap;
  roadmap.addNode(0, 1.0, 1.0);
  roadmap.addNode(1, 1.0, 2.0);
  roadmap.addNode(2, 3.0, 1.0);
  roadmap.addNode(3, 1.5, 1.5);
  roadmap.addEdge(0, 1);
  EXPECT_EQ(uav_mdp_nav::core::reachabilityProblem(roadmap, regions, 0, 1), "");
  const std::string across = uav_mdp_nav::core::reachabilityProblem(roadmap, regions, 0, 2);
  EXPECT_NE(across.find("goal state 2 is unreachable from start state 0"), std::string::npos) << across;
  EXPECT_NE(across.find("the goal lies in the free-space region [2.3"), std::string::npos) << across;
  EXPECT_NE(across.find("the start in [0.2"), std::string::npos) << across;
  const std::string apart = uav_mdp_nav::core::reachabilityProblem(roadmap, regions, 0, 3);
  EXPECT_NE(apart.find("different components of the roadmap"), std::string::npos) << apart;
  EXPECT_THROW(uav_mdp_nav::core::reachabilityProblem(roadmap, regions, 0, 9), uav_mdp_nav::core::RoadmapError);
}

/// A* (least nominal time, time = length) over the roadmap's edges from `from` to `to`.
bool planExists(const Roadmap& roadmap, int from, int to)
{
  std::vector<uav_mdp_nav::core::HopEstimate> estimates;
  for (const auto& hop : uav_mdp_nav::core::directedHops(roadmap))
  {
    uav_mdp_nav::core::HopEstimate e;
    e.from = hop.from;
    e.to = hop.to;
    e.samples = e.successes = 1;
    e.probability = 1.0;
    e.nominal_time_s = std::hypot(hop.to_x - hop.from_x, hop.to_y - hop.from_y);
    estimates.push_back(e);
  }
  const auto graph = uav_mdp_nav::core::buildTransitionGraph(roadmap, estimates);
  const auto& goal = roadmap.node(to);
  const auto heuristic = [&](int index)
  {
    const auto& n = roadmap.node(graph.index.idOf(index));
    return std::hypot(goal.x - n.x, goal.y - n.y);
  };
  return uav_mdp_nav::core::astarShortestTime(graph.graph, graph.index.indexOf(from), graph.index.indexOf(to),
                                              heuristic)
      .found;
}

TEST_F(NarrowPassageTest, DefaultSettingsConnectRandomNarrowPassageMaps)
{
  constexpr int kMaps = 100;
  int connected = 0;
  int uniform_would_connect = 0;
  std::size_t most_connecting_nodes = 0;
  for (int m = 0; m < kMaps; ++m)
  {
    const auto drawn = uav_mdp_nav::test::randomNarrowPassageMap(1000 + m, 0.1);
    const DistanceFieldChecker field(drawn.map);
    const FclCollisionChecker fcl_checker(drawn.map);
    PrmParams params;                    // the defaults, but for the clock
    params.connect_time_budget_s = 0.0;  // the node budget only: the outcome must not depend on machine load
    const auto result = uav_mdp_nav::core::buildPrmRoadmap(drawn.map, field, &fcl_checker, params);
    ASSERT_EQ(result.coverage.regions.size(), 1u + drawn.sealed_walls) << "map " << m;
    connected += result.coverage.connected() ? 1 : 0;
    uniform_would_connect += result.connecting_nodes == 0 && result.coverage.connected() ? 1 : 0;
    most_connecting_nodes = std::max(most_connecting_nodes, result.connecting_nodes);
    EXPECT_EQ(result.edges_rejected_by_fcl, 0u) << "map " << m;
    EXPECT_TRUE(uav_mdp_nav::core::validateAgainstMap(result.roadmap, fcl_checker).empty()) << "map " << m;

    // The two farthest states of the largest region are joined by a plan.
    const FreeSpaceRegions free_space(field);
    int best_a = -1, best_b = -1;
    double best = -1.0;
    const auto& nodes = result.roadmap.nodes();
    for (std::size_t i = 0; i < nodes.size(); ++i)
    {
      if (free_space.regionAt(nodes[i].x, nodes[i].y) != 0)
      {
        continue;
      }
      for (std::size_t j = i + 1; j < nodes.size(); ++j)
      {
        const double d = std::hypot(nodes[i].x - nodes[j].x, nodes[i].y - nodes[j].y);
        if (d > best && free_space.regionAt(nodes[j].x, nodes[j].y) == 0)
        {
          best = d;
          best_a = nodes[i].id;
          best_b = nodes[j].id;
        }
      }
    }
    ASSERT_GE(best_a, 0) << "map " << m;
    if (result.coverage.connected())
    {
      EXPECT_TRUE(planExists(result.roadmap, best_a, best_b)) << "map " << m;
    }
  }
  RecordProperty("connected_maps", connected);
  RecordProperty("connected_without_narrow_passage_growth", uniform_would_connect);
  std::cout << "connected " << connected << " / " << kMaps << " (uniform alone " << uniform_would_connect
            << "), at most " << most_connecting_nodes << " connecting states" << std::endl;
  EXPECT_GE(connected, 98);
}

}  // namespace
