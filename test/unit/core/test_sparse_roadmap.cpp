// The sparse roadmap (visibility pruning of the PRM): fewer states, one component per free-space region wherever
// the dense PRM has one, every edge free for FCL, the same roadmap for the same seed; on shipped maps and on seeded
// random maps with 0.7-0.9 m doors and baffles (narrow_passage_maps.h).
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "narrow_passage_maps.h"
#include "roadmap_test_support.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"
#include "uav_mdp_nav/core/roadmap/region_coverage.h"
#include "uav_mdp_nav/core/roadmap/sparse_roadmap.h"

namespace
{
using uav_mdp_nav::core::DistanceFieldChecker;
using uav_mdp_nav::core::FclCollisionChecker;
using uav_mdp_nav::core::FreeSpaceRegions;
using uav_mdp_nav::core::OccupancyMap;
using uav_mdp_nav::core::PrmParams;
using uav_mdp_nav::core::Roadmap;
using uav_mdp_nav::core::SparseRoadmapParams;
using uav_mdp_nav::core::SparseRoadmapResult;

using SparseRoadmapTest = uav_mdp_nav::test::PrmTest;

/// The dense PRM and its sparse roadmap on one map.
struct Built
{
  Roadmap dense;
  SparseRoadmapResult sparse;
};

Built buildBoth(const OccupancyMap& map, std::uint32_t seed, std::size_t nodes, const SparseRoadmapParams& sparse = {})
{
  const DistanceFieldChecker field(map);
  const FclCollisionChecker fcl_checker(map);
  PrmParams params;
  params.node_count = nodes;
  params.seed = seed;
  Built built;
  built.dense = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params).roadmap;
  built.sparse = uav_mdp_nav::core::sparsifyRoadmap(built.dense, field, fcl_checker, sparse);
  return built;
}

/// Fewer states, a subset of the dense ones, no edge in collision for FCL, and as many components per free-space
/// region as the dense roadmap.
void expectSparseOf(const OccupancyMap& map, const Built& built, const std::string& name)
{
  const Roadmap& sparse = built.sparse.roadmap;
  EXPECT_LT(sparse.nodeCount(), built.dense.nodeCount()) << name;
  EXPECT_LT(sparse.edgeCount(), built.dense.edgeCount()) << name;
  EXPECT_EQ(sparse.nodeCount(), built.sparse.guards + built.sparse.connectors) << name;
  for (const auto& node : sparse.nodes())
  {
    ASSERT_TRUE(built.dense.hasNode(node.id)) << name;
    EXPECT_EQ(built.dense.node(node.id).x, node.x) << name;
  }
  const FclCollisionChecker fcl_checker(map);
  const auto problems = uav_mdp_nav::core::validateAgainstMap(sparse, fcl_checker);
  EXPECT_TRUE(problems.empty()) << name << ": " << (problems.empty() ? "" : problems.front().message);
  const FreeSpaceRegions regions{DistanceFieldChecker{map}};
  const auto dense_coverage = uav_mdp_nav::core::regionCoverage(built.dense, regions, 0.01);
  const auto sparse_coverage = uav_mdp_nav::core::regionCoverage(sparse, regions, 0.01);
  EXPECT_EQ(sparse_coverage.components_per_region, dense_coverage.components_per_region) << name;
  EXPECT_EQ(sparse.componentCount(), built.dense.componentCount()) << name;
}

OccupancyMap shippedMap(const std::string& name)
{
  return OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/" + name + ".yaml");
}

TEST_F(SparseRoadmapTest, ShippedMapsKeepOneComponentPerRegionWithAFractionOfTheStates)
{
  // The warehouse's 1,000 states are about 1.9 m apart on its 60 x 60 m: the 1.5 m radius prunes less there.
  const std::vector<std::pair<std::string, double>> maps = {
      {"paper_room", 1.0 / 3.0}, {"office", 1.0 / 3.0}, {"corridor", 1.0 / 3.0}, {"warehouse", 0.5}};
  for (const auto& [name, most] : maps)
  {
    const OccupancyMap map = shippedMap(name);
    const Built built = buildBoth(map, 1, 1000);
    ASSERT_EQ(
        uav_mdp_nav::core::regionCoverage(built.dense, FreeSpaceRegions{DistanceFieldChecker{map}}, 0.01).connected(),
        true)
        << name;
    expectSparseOf(map, built, name);
    EXPECT_LT(built.sparse.roadmap.nodeCount(), most * built.dense.nodeCount()) << name;
  }
}

TEST_F(SparseRoadmapTest, RandomNarrowPassageMapsStayConnected)
{
  for (std::uint32_t seed = 1; seed <= 5; ++seed)
  {
    const auto drawn = uav_mdp_nav::test::randomNarrowPassageMap(seed);
    const Built built = buildBoth(drawn.map, seed, 1000);
    expectSparseOf(drawn.map, built, "random map " + std::to_string(seed));
    EXPECT_TRUE(
        uav_mdp_nav::core::regionCoverage(built.sparse.roadmap, FreeSpaceRegions{DistanceFieldChecker{drawn.map}}, 0.01)
            .connected() ||
        !uav_mdp_nav::core::regionCoverage(built.dense, FreeSpaceRegions{DistanceFieldChecker{drawn.map}}, 0.01)
             .connected())
        << seed;
  }
}

TEST_F(SparseRoadmapTest, SameSeedSameSparseRoadmapOtherSeedDiffers)
{
  const OccupancyMap map = shippedMap("office");
  const Built first = buildBoth(map, 7, 500);
  const Built second = buildBoth(map, 7, 500);
  EXPECT_TRUE(uav_mdp_nav::test::sameRoadmap(first.sparse.roadmap, second.sparse.roadmap));
  const Built other = buildBoth(map, 8, 500);
  EXPECT_FALSE(uav_mdp_nav::test::sameRoadmap(first.sparse.roadmap, other.sparse.roadmap));
}

TEST_F(SparseRoadmapTest, AWiderVisibilityRadiusKeepsFewerStates)
{
  const OccupancyMap map = shippedMap("warehouse");
  SparseRoadmapParams narrow;
  narrow.visibility_radius_m = 0.75;
  SparseRoadmapParams wide;
  wide.visibility_radius_m = 3.0;
  const Built few = buildBoth(map, 1, 800, wide);
  const Built many = buildBoth(map, 1, 800, narrow);
  EXPECT_LT(few.sparse.roadmap.nodeCount(), many.sparse.roadmap.nodeCount());
  EXPECT_EQ(few.sparse.roadmap.componentCount(), few.dense.componentCount());
  EXPECT_EQ(many.sparse.roadmap.componentCount(), many.dense.componentCount());
}

TEST_F(SparseRoadmapTest, RejectsABadRadius)
{
  SparseRoadmapParams params;
  params.visibility_radius_m = 0.0;
  try
  {
    buildBoth(shippedMap("paper_room"), 1, 50, params);
    FAIL() << "a zero radius was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("visibility_radius_m"), std::string::npos) << e.what();
  }
}
}  // namespace
