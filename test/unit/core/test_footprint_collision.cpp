#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace
{
using uav_mdp_nav::core::CellIndex;
using uav_mdp_nav::core::DistanceFieldChecker;
using uav_mdp_nav::core::FclCollisionChecker;
using uav_mdp_nav::core::OccupancyMap;

std::string mapPath(const std::string& name)
{
  return std::string(UAV_SOURCE_DIR) + "/maps/" + name + ".yaml";
}

/// Independent reference: exact distance from (x, y) to the nearest blocked square or to the outside of the map.
double bruteForceClearance(const OccupancyMap& map, double x, double y, double search_radius_m)
{
  const double res = map.resolution();
  const double x0 = map.originX();
  const double y0 = map.originY();
  const double x1 = x0 + map.sizeX();
  const double y1 = y0 + map.sizeY();
  if (x <= x0 || y <= y0 || x >= x1 || y >= y1)
  {
    return 0.0;
  }
  double best = std::min({x - x0, x1 - x, y - y0, y1 - y});
  const CellIndex centre = map.worldToCell(x, y);
  const int reach = static_cast<int>(std::ceil(search_radius_m / res)) + 1;
  for (int iy = centre.iy - reach; iy <= centre.iy + reach; ++iy)
  {
    for (int ix = centre.ix - reach; ix <= centre.ix + reach; ++ix)
    {
      const CellIndex c{ix, iy};
      if (!map.contains(c) || !map.isBlocked(c))
      {
        continue;
      }
      const double cx0 = x0 + ix * res;
      const double cy0 = y0 + iy * res;
      const double dx = std::max({cx0 - x, 0.0, x - (cx0 + res)});
      const double dy = std::max({cy0 - y, 0.0, y - (cy0 + res)});
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

/// Compares FCL, the distance field and the brute-force reference on uniform random points.
void checkAgreement(const std::string& map_name, int queries, unsigned seed, int supersampling)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(mapPath(map_name));
  const double radius = 0.25;
  const FclCollisionChecker fcl_checker(map, radius);
  const DistanceFieldChecker field(map, radius, 0.025, supersampling);
  const double band = field.disagreementBand();
  EXPECT_NEAR(band, 1.6213 * map.resolution() / supersampling, 1e-4 * map.resolution());

  std::mt19937 rng(seed);
  // Slightly beyond the map so that the outside-is-blocked rule is exercised.
  std::uniform_real_distribution<double> ux(map.originX() - 0.3, map.originX() + map.sizeX() + 0.3);
  std::uniform_real_distribution<double> uy(map.originY() - 0.3, map.originY() + map.sizeY() + 0.3);
  int fcl_vs_reference = 0;
  int field_free_fcl_blocked = 0;
  int disagreements = 0;
  int outside_band = 0;
  int fcl_free_count = 0;
  double widest_disagreement = 0.0;  // largest clearance - radius seen among disagreements
  for (int i = 0; i < queries; ++i)
  {
    const double x = ux(rng);
    const double y = uy(rng);
    const double clearance = bruteForceClearance(map, x, y, radius + 2.0 * map.resolution());
    const bool fcl_free = fcl_checker.isFree(x, y);
    const bool field_free = field.isFree(x, y);
    fcl_free_count += fcl_free ? 1 : 0;
    if (std::abs(clearance - radius) > 1e-9 && fcl_free != (clearance > radius))
    {
      ++fcl_vs_reference;
    }
    if (fcl_free != field_free)
    {
      ++disagreements;
      widest_disagreement = std::max(widest_disagreement, clearance - radius);
      field_free_fcl_blocked += field_free ? 1 : 0;
      // Documented band: a disagreement needs the true clearance in (radius, radius + band].
      outside_band += (clearance < radius - 1e-9 || clearance > radius + band) ? 1 : 0;
    }
  }
  EXPECT_EQ(fcl_vs_reference, 0) << map_name;
  EXPECT_EQ(field_free_fcl_blocked, 0) << map_name << ": the field must be conservative";
  EXPECT_EQ(outside_band, 0) << map_name;
  // Sanity: both outcomes occur, and the band is thin (well under 5% of queries).
  EXPECT_GT(fcl_free_count, queries / 5) << map_name;
  EXPECT_LT(fcl_free_count, queries) << map_name;
  EXPECT_LT(disagreements, queries / 20) << map_name;
  std::printf(
      "[ info ] %s, supersampling %d: %d queries, %d free (FCL), %d disagreements, %d outside the band of "
      "%.4f m (widest seen %.4f m)\n",
      map_name.c_str(), supersampling, queries, fcl_free_count, disagreements, outside_band, band, widest_disagreement);
}

TEST(FootprintCollision, FclAndDistanceFieldAgreeOnPaperRoom)
{
  checkAgreement("paper_room", 120000, 11, 2);
}

TEST(FootprintCollision, FclAndDistanceFieldAgreeOnOffice)
{
  checkAgreement("office", 120000, 12, 2);
}

TEST(FootprintCollision, FclAndDistanceFieldAgreeOnWarehouseAtOtherSupersampling)
{
  checkAgreement("warehouse", 100000, 13, 1);
  checkAgreement("warehouse", 100000, 14, 4);
}

TEST(FootprintCollision, DefaultBandIsWithinOneCell)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(mapPath("paper_room"));
  EXPECT_LT(DistanceFieldChecker(map).disagreementBand(), map.resolution());
}

/// 3 x 3 m free map, 5 cm cells, with a one-cell-thick wall at x in [1.50, 1.55] from y = 0.5 to 2.5.
OccupancyMap thinWallMap()
{
  OccupancyMap map(60, 60, 0.05, 0.0, 0.0);
  for (int iy = 10; iy < 50; ++iy)
  {
    map.setValue(CellIndex{30, iy}, uav_mdp_nav::core::kCellOccupied);
  }
  return map;
}

TEST(FootprintCollision, OneCellWallBlocksEdges)
{
  const OccupancyMap map = thinWallMap();
  const FclCollisionChecker fcl_checker(map, 0.25);
  const DistanceFieldChecker field(map, 0.25);
  // Both endpoints free, the straight edge crosses the wall.
  ASSERT_TRUE(fcl_checker.isFree(0.8, 1.5));
  ASSERT_TRUE(fcl_checker.isFree(2.2, 1.5));
  ASSERT_TRUE(field.isFree(0.8, 1.5));
  ASSERT_TRUE(field.isFree(2.2, 1.5));
  EXPECT_FALSE(fcl_checker.isSegmentFree(0.8, 1.5, 2.2, 1.5));
  EXPECT_FALSE(field.isSegmentFree(0.8, 1.5, 2.2, 1.5));
  EXPECT_FALSE(fcl_checker.isSegmentFree(0.8, 1.0, 2.2, 2.0));  // diagonal
  EXPECT_FALSE(field.isSegmentFree(0.8, 1.0, 2.2, 2.0));
  // Parallel to the wall at 0.3 m from its face: free for both.
  EXPECT_TRUE(fcl_checker.isSegmentFree(1.2, 0.6, 1.2, 2.4));
  EXPECT_TRUE(field.isSegmentFree(1.2, 0.6, 1.2, 2.4));
  // Parallel at 0.2 m: the disc grazes the wall.
  EXPECT_FALSE(fcl_checker.isSegmentFree(1.3, 0.6, 1.3, 2.4));
  EXPECT_FALSE(field.isSegmentFree(1.3, 0.6, 1.3, 2.4));
}

TEST(FootprintCollision, GapWidthDecidesPassage)
{
  // Wall across the map at y in [1.5, 1.55] with a gap of `gap` cells around x = 1.5.
  for (const int gap_cells : {9, 11, 12})
  {
    OccupancyMap map(60, 60, 0.05, 0.0, 0.0);
    const int first_free = 30 - gap_cells / 2;
    for (int ix = 0; ix < 60; ++ix)
    {
      if (ix < first_free || ix >= first_free + gap_cells)
      {
        map.setValue(CellIndex{ix, 30}, uav_mdp_nav::core::kCellOccupied);
      }
    }
    const double centre_x = 0.05 * (first_free + 0.5 * gap_cells);
    const FclCollisionChecker fcl_checker(map, 0.25);
    const DistanceFieldChecker field(map, 0.25);
    const bool fcl_passes = fcl_checker.isSegmentFree(centre_x, 0.8, centre_x, 2.2);
    const bool field_passes = field.isSegmentFree(centre_x, 0.8, centre_x, 2.2);
    // A 0.45 m gap blocks the 0.5 m disc. 0.55 m passes with 2.5 cm per side: exact for FCL, inside the field's
    // band (0.81 cells = 4 cm) so the field may refuse. 0.60 m (5 cm per side) passes for both.
    EXPECT_EQ(fcl_passes, gap_cells != 9) << gap_cells;
    if (gap_cells != 11)
    {
      EXPECT_EQ(field_passes, gap_cells == 12) << gap_cells;
    }
    EXPECT_FALSE(field_passes && !fcl_passes) << gap_cells;
  }
}

TEST(FootprintCollision, SweptChecksAgreeOnRandomSegments)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(mapPath("paper_room"));
  const FclCollisionChecker fcl_checker(map, 0.25);
  const DistanceFieldChecker field(map, 0.25);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(map.originX(), map.originX() + map.sizeX());
  std::uniform_real_distribution<double> uy(map.originY(), map.originY() + map.sizeY());
  std::uniform_real_distribution<double> offset(-1.0, 1.0);
  int field_free_fcl_blocked = 0;
  int both_free = 0;
  int fcl_free_field_blocked = 0;
  for (int i = 0; i < 20000; ++i)
  {
    const double x0 = ux(rng);
    const double y0 = uy(rng);
    const double x1 = x0 + offset(rng);
    const double y1 = y0 + offset(rng);
    const bool fcl_free = fcl_checker.isSegmentFree(x0, y0, x1, y1);
    const bool field_free = field.isSegmentFree(x0, y0, x1, y1);
    field_free_fcl_blocked += (field_free && !fcl_free) ? 1 : 0;
    fcl_free_field_blocked += (fcl_free && !field_free) ? 1 : 0;
    both_free += (fcl_free && field_free) ? 1 : 0;
    // The swept check must contain both endpoint checks.
    if (fcl_free)
    {
      ASSERT_TRUE(fcl_checker.isFree(x0, y0) && fcl_checker.isFree(x1, y1));
    }
  }
  EXPECT_EQ(field_free_fcl_blocked, 0);
  EXPECT_GT(both_free, 2000);
  EXPECT_LT(fcl_free_field_blocked, both_free / 10);  // only segments grazing the band differ
}

TEST(FootprintCollision, OutsideMapAndUnknownAreBlocked)
{
  OccupancyMap map(40, 40, 0.05, -1.0, -1.0);
  map.setValue(CellIndex{20, 20}, uav_mdp_nav::core::kCellUnknown);
  const FclCollisionChecker fcl_checker(map, 0.25);
  const DistanceFieldChecker field(map, 0.25);
  double cx = 0.0;
  double cy = 0.0;
  map.cellCentre(CellIndex{20, 20}, cx, cy);
  EXPECT_FALSE(fcl_checker.isFree(cx, cy));
  EXPECT_FALSE(field.isFree(cx, cy));
  EXPECT_FALSE(fcl_checker.isFree(cx + 0.27, cy));  // 0.245 m from the cell's face
  EXPECT_TRUE(fcl_checker.isFree(cx + 0.33, cy));
  EXPECT_TRUE(field.isFree(cx + 0.4, cy));
  EXPECT_FALSE(fcl_checker.isFree(-0.8, 0.3));  // 0.2 m from the map edge
  EXPECT_FALSE(field.isFree(-0.8, 0.3));
  EXPECT_FALSE(fcl_checker.isFree(-1.5, 0.0));
  EXPECT_FALSE(field.isFree(-1.5, 0.0));
  EXPECT_FALSE(field.isFree(std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_FALSE(fcl_checker.isFree(std::numeric_limits<double>::quiet_NaN(), 0.0));
}

TEST(FootprintCollision, FclMergesCellsIntoFewBoxes)
{
  const OccupancyMap map = thinWallMap();
  const FclCollisionChecker fcl_checker(map, 0.25);
  EXPECT_EQ(fcl_checker.obstacleBoxCount(), 1u + 4u);  // the wall plus the four border walls
}

TEST(FootprintCollision, RejectsBadParameters)
{
  const OccupancyMap map = thinWallMap();
  EXPECT_THROW(DistanceFieldChecker(map, 0.25, 0.06), std::invalid_argument);
  EXPECT_THROW(DistanceFieldChecker(map, 0.0), std::invalid_argument);
  EXPECT_THROW(FclCollisionChecker(map, -1.0), std::invalid_argument);
}

}  // namespace
