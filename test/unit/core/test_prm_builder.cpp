#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "roadmap_test_support.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"

namespace
{
using uav_mdp_nav::core::CellIndex;
using uav_mdp_nav::core::DistanceFieldChecker;
using uav_mdp_nav::core::FclCollisionChecker;
using uav_mdp_nav::core::OccupancyMap;
using uav_mdp_nav::core::PrmParams;
using uav_mdp_nav::core::Roadmap;

using PrmBuilderTest = uav_mdp_nav::test::PrmTest;

OccupancyMap loadMap(const std::string& name)
{
  return OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/" + name + ".yaml");
}

/// Every node and edge free for FCL (exact swept disc), ids 0..N-1, lengths Euclidean.
void expectCollisionFree(const Roadmap& roadmap, const FclCollisionChecker& fcl_checker)
{
  for (std::size_t i = 0; i < roadmap.nodeCount(); ++i)
  {
    ASSERT_EQ(roadmap.nodes()[i].id, static_cast<int>(i));
  }
  EXPECT_TRUE(uav_mdp_nav::core::validateAgainstMap(roadmap, fcl_checker).empty());
  for (const auto& e : roadmap.edges())
  {
    const auto& a = roadmap.node(e.from);
    const auto& b = roadmap.node(e.to);
    EXPECT_NEAR(e.length_m, std::hypot(b.x - a.x, b.y - a.y), 1e-12);
  }
}

TEST_F(PrmBuilderTest, PrmOnPaperRoomIsCollisionFreeAndConnected)
{
  const OccupancyMap map = loadMap("paper_room");
  const DistanceFieldChecker field(map);
  const FclCollisionChecker fcl_checker(map);
  PrmParams params;
  params.node_count = 400;
  params.k_nearest = 10;
  params.seed = 3;
  const auto result = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
  EXPECT_EQ(result.roadmap.nodeCount() + result.nodes_rejected_by_fcl, 400u);
  EXPECT_EQ(result.nodes_rejected_by_fcl, 0u);
  EXPECT_GT(result.roadmap.edgeCount(), 400u);
  EXPECT_LE(result.roadmap.edgeCount(), 400u * 10u);
  EXPECT_EQ(result.roadmap.componentCount(), 1u);
  expectCollisionFree(result.roadmap, fcl_checker);
}

TEST_F(PrmBuilderTest, SameSeedSameRoadmapOtherSeedDiffers)
{
  const OccupancyMap map = loadMap("office");
  const DistanceFieldChecker field(map);
  const FclCollisionChecker fcl_checker(map);
  PrmParams params;
  params.node_count = 300;
  params.seed = 17;
  const auto first = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
  const auto second = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
  EXPECT_TRUE(uav_mdp_nav::test::sameRoadmap(first.roadmap, second.roadmap));
  params.seed = 18;
  const auto other = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
  EXPECT_FALSE(uav_mdp_nav::test::sameRoadmap(first.roadmap, other.roadmap));
  params.planner = PrmParams::Planner::PrmStar;
  const auto star_a = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
  const auto star_b = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
  EXPECT_TRUE(uav_mdp_nav::test::sameRoadmap(star_a.roadmap, star_b.roadmap));
}

TEST_F(PrmBuilderTest, PrmStarAndRadiusStrategies)
{
  const OccupancyMap map = loadMap("corridor");
  const DistanceFieldChecker field(map);
  const FclCollisionChecker fcl_checker(map);
  PrmParams params;
  params.node_count = 300;
  params.seed = 5;
  params.planner = PrmParams::Planner::PrmStar;
  const auto star = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
  EXPECT_EQ(star.roadmap.nodeCount(), 300u);
  expectCollisionFree(star.roadmap, fcl_checker);

  params.planner = PrmParams::Planner::Prm;
  params.connection_radius_m = 1.5;
  const auto radius = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
  EXPECT_EQ(radius.roadmap.nodeCount(), 300u);
  expectCollisionFree(radius.roadmap, fcl_checker);
  double longest = 0.0;
  for (const auto& e : radius.roadmap.edges())
  {
    longest = std::max(longest, e.length_m);
  }
  EXPECT_LE(longest, 1.5);
  EXPECT_GT(longest, 1.0);
}

TEST_F(PrmBuilderTest, EdgesNeverCrossOneCellWallsEvenWithoutFclPass)
{
  // 4 x 4 m map split by a one-cell wall at x = 2.0 with a 1 m opening at the top.
  OccupancyMap map(80, 80, 0.05, 0.0, 0.0);
  for (int iy = 0; iy < 60; ++iy)
  {
    map.setValue(CellIndex{40, iy}, uav_mdp_nav::core::kCellOccupied);
  }
  const DistanceFieldChecker field(map);
  const FclCollisionChecker fcl_checker(map);
  PrmParams params;
  params.node_count = 500;
  params.k_nearest = 15;
  params.seed = 9;
  params.verify_with_fcl = false;  // the distance-field motion validator alone must be safe
  const auto result = uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params);
  expectCollisionFree(result.roadmap, fcl_checker);
  // Long edges exist, so the check is meaningful: some would cross the wall if not swept-checked.
  int crossing_candidates = 0;
  for (const auto& e : result.roadmap.edges())
  {
    const auto& a = result.roadmap.node(e.from);
    const auto& b = result.roadmap.node(e.to);
    if ((a.x - 2.025) * (b.x - 2.025) < 0.0)
    {
      ++crossing_candidates;
      // Only through the opening: where the centre crosses the wall's mid-plane the disc must clear its top
      // (y = 3.0) by the radius, less the 2.5 cm half thickness of the wall.
      const double t = (2.025 - a.x) / (b.x - a.x);
      EXPECT_GT(a.y + t * (b.y - a.y), 3.0 + std::sqrt(0.25 * 0.25 - 0.025 * 0.025) - 1e-9);
    }
  }
  EXPECT_GT(crossing_candidates, 0);
}

TEST_F(PrmBuilderTest, WarehouseRoadmapIsCollisionFreeAndConnected)
{
  // The warehouse roadmap is generated here rather than shipped (it is large).
  const OccupancyMap map = loadMap("warehouse");
  const DistanceFieldChecker field(map);
  const FclCollisionChecker fcl_checker(map);
  PrmParams params;
  params.node_count = 5000;
  params.k_nearest = 8;
  params.seed = 21;
  params.verify_with_fcl = false;  // checked below, independently of the builder
  const auto result = uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params);
  EXPECT_EQ(result.roadmap.nodeCount(), 5000u);
  EXPECT_EQ(result.roadmap.componentCount(), 1u);
  expectCollisionFree(result.roadmap, fcl_checker);
}

TEST_F(PrmBuilderTest, TimeBudgetStopsTheBuild)
{
  const OccupancyMap map = loadMap("paper_room");
  const DistanceFieldChecker field(map);
  PrmParams params;
  params.node_count = 0;
  params.time_budget_s = 0.05;
  params.verify_with_fcl = false;
  const auto result = uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params);
  EXPECT_GT(result.roadmap.nodeCount(), 10u);
}

TEST_F(PrmBuilderTest, RejectsBadParameters)
{
  const OccupancyMap map = loadMap("paper_room");
  const DistanceFieldChecker field(map);
  PrmParams params;
  params.verify_with_fcl = false;
  params.edge_step_m = 0.06;
  EXPECT_THROW(uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params), std::invalid_argument);
  params.edge_step_m = 0.025;
  params.node_count = 0;
  EXPECT_THROW(uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params), std::invalid_argument);
  params.node_count = 10;
  params.k_nearest = 0;
  EXPECT_THROW(uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params), std::invalid_argument);
  params.k_nearest = 5;
  params.verify_with_fcl = true;
  EXPECT_THROW(uav_mdp_nav::core::buildPrmRoadmap(map, field, nullptr, params), std::invalid_argument);
  EXPECT_THROW(uav_mdp_nav::core::parsePlanner("rrt"), std::invalid_argument);
  EXPECT_EQ(uav_mdp_nav::core::parsePlanner("prmstar"), PrmParams::Planner::PrmStar);
  EXPECT_FALSE(uav_mdp_nav::core::seedOmplOnce(1));  // already seeded by the fixture
}

}  // namespace
