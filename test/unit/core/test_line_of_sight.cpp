// Line of sight on the occupancy grid, eq. 5-6 observations hidden by walls, and SE(2) composition.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/localization/ideal_observations.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/common/random.h"

namespace
{
using namespace uav_mdp_nav::core;

/// A free 4 x 4 m map (0.1 m cells, origin (0, 0)) with a one-cell-thick wall at x in [2.0, 2.1), y in [1, 3).
OccupancyMap mapWithThinWall()
{
  OccupancyMap map(40, 40, 0.1, 0.0, 0.0);
  for (int iy = 10; iy < 30; ++iy)
  {
    map.setValue({20, iy}, kCellOccupied);
  }
  return map;
}

/// Oracle: dense sampling along the segment (it can miss a cell the segment only clips, never invent one).
bool sampledLineOfSight(const OccupancyMap& map, double x0, double y0, double x1, double y1)
{
  const int samples = 20000;
  for (int i = 0; i <= samples; ++i)
  {
    const double t = static_cast<double>(i) / samples;
    const CellIndex c = map.worldToCell(x0 + t * (x1 - x0), y0 + t * (y1 - y0));
    if (!map.contains(c) || map.isBlocked(c))
    {
      return false;
    }
  }
  return true;
}
}  // namespace

TEST(LineOfSight, ThinWallBlocksAndOpenSpaceDoesNot)
{
  const OccupancyMap map = mapWithThinWall();
  EXPECT_FALSE(lineOfSightFree(map, 1.0, 2.0, 3.0, 2.0));
  EXPECT_FALSE(lineOfSightFree(map, 3.0, 2.9, 1.0, 1.1)) << "either direction";
  EXPECT_TRUE(lineOfSightFree(map, 1.0, 0.5, 3.0, 0.5)) << "below the wall";
  EXPECT_TRUE(lineOfSightFree(map, 1.0, 3.5, 3.5, 3.5)) << "above the wall";
  EXPECT_TRUE(lineOfSightFree(map, 1.95, 1.0, 1.95, 3.0)) << "along the wall, beside it";
  EXPECT_TRUE(lineOfSightFree(map, 1.0, 1.0, 1.0, 1.0)) << "a point in a free cell";
  // A steep diagonal that crosses the wall's one-cell column over a short stretch.
  EXPECT_FALSE(lineOfSightFree(map, 1.99, 0.5, 2.11, 3.5));
}

TEST(LineOfSight, OutsideTheMapAndNonFiniteAreBlocked)
{
  const OccupancyMap map = mapWithThinWall();
  EXPECT_FALSE(lineOfSightFree(map, 1.0, 1.0, 5.0, 1.0));
  EXPECT_FALSE(lineOfSightFree(map, -0.5, 1.0, 1.0, 1.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(lineOfSightFree(map, nan, 1.0, 1.0, 1.0));
  EXPECT_FALSE(lineOfSightFree(map, 1.0, 1.0, 1.0, std::numeric_limits<double>::infinity()));
}

TEST(LineOfSight, AgreesWithDenseSamplingOnRandomSegments)
{
  OccupancyMap map(60, 50, 0.05, -1.0, -0.5);
  RandomSource rng(5);
  for (int i = 0; i < 300; ++i)
  {
    map.setValue({static_cast<int>(rng.uniform01() * 60), static_cast<int>(rng.uniform01() * 50)}, kCellOccupied);
  }
  int disagreements = 0;
  const int segments = 2000;
  for (int i = 0; i < segments; ++i)
  {
    const double x0 = -1.0 + 3.0 * rng.uniform01(), y0 = -0.5 + 2.5 * rng.uniform01();
    const double x1 = -1.0 + 3.0 * rng.uniform01(), y1 = -0.5 + 2.5 * rng.uniform01();
    const bool traversal = lineOfSightFree(map, x0, y0, x1, y1);
    const bool sampled = sampledLineOfSight(map, x0, y0, x1, y1);
    ASSERT_FALSE(traversal && !sampled) << "the traversal skipped a blocked cell on segment " << i;
    disagreements += traversal != sampled;  // sampling missed a clipped corner
  }
  EXPECT_LE(disagreements, segments / 100);
}

// The free radius is the brute-force one: every cell within Chebyshev distance k is in the grid and free, and one
// at distance k + 1 is not.
TEST(LineOfSightGrid, FreeRadiusIsTheLargestBlockOfFreeCells)
{
  OccupancyMap map(37, 29, 0.05, 0.0, 0.0);
  RandomSource rng(11);
  for (int i = 0; i < 25; ++i)
  {
    map.setValue({static_cast<int>(rng.uniform01() * 37), static_cast<int>(rng.uniform01() * 29)}, kCellOccupied);
  }
  const LineOfSightGrid grid(map);
  const auto block_free = [&map](int ix, int iy, int k)
  {
    for (int jy = iy - k; jy <= iy + k; ++jy)
    {
      for (int jx = ix - k; jx <= ix + k; ++jx)
      {
        if (!map.contains({jx, jy}) || map.isBlocked({jx, jy}))
        {
          return false;
        }
      }
    }
    return true;
  };
  int widest = 0;
  for (int iy = 0; iy < 29; ++iy)
  {
    for (int ix = 0; ix < 37; ++ix)
    {
      const int k = grid.freeRadius({ix, iy});
      if (map.isBlocked({ix, iy}))
      {
        EXPECT_EQ(k, 0);
        continue;
      }
      EXPECT_TRUE(block_free(ix, iy, k)) << ix << ", " << iy;
      EXPECT_FALSE(block_free(ix, iy, k + 1)) << ix << ", " << iy;
      widest = std::max(widest, k);
    }
  }
  EXPECT_GE(widest, 3);  // the strides are longer than a cell somewhere
}

// The strides through open space give lineOfSightFree's answer on every segment: random segments of a sparse map
// and of paper_room, and segments along cell boundaries and through cell corners.
TEST(LineOfSightGrid, AgreesWithTheTraversalOnEverySegment)
{
  OccupancyMap sparse(120, 90, 0.05, -1.0, -0.5);
  RandomSource rng(7);
  for (int i = 0; i < 40; ++i)
  {
    sparse.setValue({static_cast<int>(rng.uniform01() * 120), static_cast<int>(rng.uniform01() * 90)}, kCellOccupied);
  }
  const OccupancyMap paper_room = OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room.yaml");
  for (const OccupancyMap* map : {static_cast<const OccupancyMap*>(&sparse), &paper_room})
  {
    const LineOfSightGrid grid(*map);
    const double x_min = map->originX() - 0.2, y_min = map->originY() - 0.2;
    const double x_span = map->sizeX() + 0.4, y_span = map->sizeY() + 0.4;
    int free_segments = 0, blocked_segments = 0;
    for (int i = 0; i < 20000; ++i)
    {
      const double x0 = x_min + x_span * rng.uniform01(), y0 = y_min + y_span * rng.uniform01();
      double x1 = x_min + x_span * rng.uniform01(), y1 = y_min + y_span * rng.uniform01();
      if (i % 4 == 1)  // short, as to a marker in range
      {
        x1 = x0 + 2.0 * (rng.uniform01() - 0.5);
        y1 = y0 + 2.0 * (rng.uniform01() - 0.5);
      }
      else if (i % 4 == 2)  // on cell boundaries and diagonals through cell corners
      {
        const double r = map->resolution();
        const double cx = map->originX() + r * std::floor(rng.uniform01() * map->width());
        const double cy = map->originY() + r * std::floor(rng.uniform01() * map->height());
        const int n = static_cast<int>(rng.uniform01() * 40) - 20;
        x1 = cx + (i % 8 == 2 ? n * r : 0.0);
        y1 = cy + n * r;
        const double x_start = cx - (i % 8 == 2 ? n * r : 0.0);
        const bool traversal = lineOfSightFree(*map, x_start, cy - n * r, x1, y1);
        ASSERT_EQ(grid.free(x_start, cy - n * r, x1, y1), traversal) << i;
        continue;
      }
      const bool traversal = lineOfSightFree(*map, x0, y0, x1, y1);
      ASSERT_EQ(grid.free(x0, y0, x1, y1), traversal) << "segment " << i;
      free_segments += traversal;
      blocked_segments += !traversal;
    }
    EXPECT_GT(free_segments, 1000);  // both answers are compared often
    EXPECT_GT(blocked_segments, 1000);
  }
  const LineOfSightGrid grid(sparse);
  EXPECT_FALSE(grid.free(0.0, 0.0, std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_FALSE(grid.free(0.0, 0.0, 10.0, 0.0)) << "out of the grid";
}

TEST(LineOfSight, PaperRoomWallHidesMarkers)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room.yaml");
  const MarkerMap markers = MarkerMap::loadYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room_markers.yaml");
  const LineOfSightFn line_of_sight = [&map](double x0, double y0, double x1, double y1)
  { return lineOfSightFree(map, x0, y0, x1, y1); };
  ArucoDetectorParams detector;
  detector.max_range_m = 10.0;  // so only the wall decides
  const CameraRendererParams renderer;
  // South of the central wall (y in [2.5, 3.5] for x in [-0.1, 1.2]), looking north at the north wall's markers
  // 14 (0.84, 6.9) and 15 (-0.32, 6.9): the wall is in the way.
  const Pose2D south{0.5, 1.5, M_PI / 2};
  RandomSource rng(1);
  EXPECT_FALSE(sampleIdealObservations(south, markers, detector, renderer, rng).empty()) << "seen without walls";
  EXPECT_TRUE(sampleIdealObservations(south, markers, detector, renderer, rng, line_of_sight).empty());
  // North of the wall the same markers are in view.
  const Pose2D north{0.5, 5.0, M_PI / 2};
  const auto seen = sampleIdealObservations(north, markers, detector, renderer, rng, line_of_sight);
  ASSERT_FALSE(seen.empty());
  for (const MarkerObservation& o : seen)
  {
    const MarkerPose* m = markers.find(o.id);
    ASSERT_NE(m, nullptr);
    EXPECT_NEAR(o.range_m, std::hypot(m->x - north.x, m->y - north.y), 6.0 * std::sqrt(o.covariance(0, 0)));
  }
}

TEST(Pose2D, ComposeAndInverse)
{
  const Pose2D a{1.0, 2.0, 0.5}, b{-0.3, 0.7, 2.9};
  const Pose2D ab = compose(a, b);
  EXPECT_NEAR(ab.x, 1.0 + std::cos(0.5) * -0.3 - std::sin(0.5) * 0.7, 1e-12);
  EXPECT_NEAR(ab.y, 2.0 + std::sin(0.5) * -0.3 + std::cos(0.5) * 0.7, 1e-12);
  EXPECT_NEAR(ab.theta, wrapAngle(3.4), 1e-12);
  for (const Pose2D& identity : {compose(a, inverse(a)), compose(inverse(b), b)})
  {
    EXPECT_NEAR(identity.x, 0.0, 1e-12);
    EXPECT_NEAR(identity.y, 0.0, 1e-12);
    EXPECT_NEAR(identity.theta, 0.0, 1e-12);
  }
  // map->odom = belief o (odom->base_link)^-1 recovers the belief when composed back (REP-105).
  const Pose2D map_to_odom = compose(ab, inverse(b));
  const Pose2D back = compose(map_to_odom, b);
  EXPECT_NEAR(back.x, ab.x, 1e-12);
  EXPECT_NEAR(back.y, ab.y, 1e-12);
  EXPECT_NEAR(std::abs(wrapAngle(back.theta - ab.theta)), 0.0, 1e-12);
}
