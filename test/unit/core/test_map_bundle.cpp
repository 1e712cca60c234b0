// prepareMapBundle on a map drawn by the test, outside the package: the roadmap and markers not given are generated
// into the folder of the map's cells and reused from there, every file is checked against the map (a roadmap or a
// marker map of another map is an error naming it), and points snap to the nearest state of their own free-space
// region.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "map_files.h"
#include "temp_dir.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/localization/marker_map_check.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/map/map_fingerprint.h"
#include "uav_mdp_nav/core/roadmap/goal_snap.h"
#include "uav_mdp_nav/core/roadmap/map_bundle.h"
#include "uav_mdp_nav/core/roadmap/region_coverage.h"

namespace
{
using namespace uav_mdp_nav::core;
using uav_mdp_nav::test::TempDir;
using uav_mdp_nav::test::twoRoomMap;
using uav_mdp_nav::test::writeMapFiles;
const std::string kMaps = std::string(UAV_SOURCE_DIR) + "/maps/";

bool contains(const std::string& text, const std::string& fragment)
{
  return text.find(fragment) != std::string::npos;
}

/// The message of the MapBundleError prepareMapBundle throws ("" when it throws none).
std::string bundleError(const std::string& map, const std::string& roadmap, const std::string& markers,
                        const MapBundleOptions& options)
{
  try
  {
    prepareMapBundle(map, roadmap, markers, options);
  }
  catch (const MapBundleError& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MapBundle, GeneratesTheMissingFilesOnceAndReusesThem)
{
  const TempDir dir("map_bundle");
  const std::string map_file = writeMapFiles(twoRoomMap(true), dir.path().string(), "rooms");
  MapBundleOptions options;
  options.cache_dir = dir.file("generated");
  const MapBundle first = prepareMapBundle(map_file, "", "", options);
  EXPECT_TRUE(first.roadmap_generated);
  EXPECT_TRUE(first.markers_generated);
  const OccupancyMap map = OccupancyMap::loadFromYaml(map_file);
  char hash[17];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(mapCellsHash(map)));
  EXPECT_EQ(first.generated_dir, dir.file("generated") + "/" + hash);
  ASSERT_TRUE(std::filesystem::is_regular_file(first.roadmap_file));
  ASSERT_TRUE(std::filesystem::is_regular_file(first.marker_map_file));
  EXPECT_EQ(std::filesystem::path(first.roadmap_file).parent_path().string(), first.generated_dir);

  // The roadmap: 40 uniform states, free for the footprint, one component over the one free-space region.
  const Roadmap roadmap = Roadmap::load(first.roadmap_file);
  EXPECT_GE(roadmap.nodeCount(), 40u);
  EXPECT_EQ(first.roadmap_states, roadmap.nodeCount());
  EXPECT_TRUE(validateAgainstMap(roadmap, FclCollisionChecker(map, options.footprint_radius_m)).empty());
  EXPECT_EQ(roadmap.componentCount(), 1u);
  // The markers: on this map's walls.
  EXPECT_TRUE(validateMarkerMap(map, MarkerMap::readYaml(first.marker_map_file)).empty());
  EXPECT_GT(first.markers, 4u);

  const auto written = std::filesystem::last_write_time(first.roadmap_file);
  const MapBundle again = prepareMapBundle(map_file, "", "", options);
  EXPECT_FALSE(again.roadmap_generated);
  EXPECT_FALSE(again.markers_generated);
  EXPECT_EQ(again.roadmap_file, first.roadmap_file);
  EXPECT_EQ(again.marker_map_file, first.marker_map_file);
  EXPECT_EQ(std::filesystem::last_write_time(first.roadmap_file), written);

  // The same cells under another file name share the folder.
  const std::string copy = writeMapFiles(map, dir.path().string(), "copy");
  EXPECT_EQ(prepareMapBundle(copy, "", "", options).roadmap_file, first.roadmap_file);
}

TEST(MapBundle, GivenFilesAreCheckedAndKept)
{
  const TempDir dir("map_bundle");
  MapBundleOptions options;
  options.cache_dir = dir.file("generated");
  const std::string map = kMaps + "paper_room.yaml";
  const MapBundle bundle =
      prepareMapBundle(map, kMaps + "paper_room_roadmap.yaml", kMaps + "paper_room_markers.yaml", options);
  EXPECT_EQ(bundle.roadmap_file, kMaps + "paper_room_roadmap.yaml");
  EXPECT_EQ(bundle.marker_map_file, kMaps + "paper_room_markers.yaml");
  EXPECT_FALSE(bundle.roadmap_generated || bundle.markers_generated);
  EXPECT_EQ(bundle.generated_dir, "");
  EXPECT_FALSE(std::filesystem::exists(options.cache_dir));
  // Given a roadmap, only the markers are generated: for its states.
  const MapBundle markers_only = prepareMapBundle(map, kMaps + "paper_room_roadmap.yaml", "", options);
  EXPECT_TRUE(markers_only.markers_generated);
  EXPECT_FALSE(markers_only.roadmap_generated);
  EXPECT_EQ(markers_only.roadmap_file, kMaps + "paper_room_roadmap.yaml");
}

TEST(MapBundle, FilesOfAnotherMapAreErrorsNamingThem)
{
  const TempDir dir("map_bundle");
  const std::string map_file = writeMapFiles(twoRoomMap(true), dir.path().string(), "rooms");
  MapBundleOptions options;
  options.cache_dir = dir.file("generated");
  const std::string roadmap_error = bundleError(map_file, kMaps + "office_roadmap.yaml", "", options);
  EXPECT_TRUE(contains(roadmap_error,
                       "roadmap_file '" + kMaps + "office_roadmap.yaml' does not fit map_file '" + map_file + "'"))
      << roadmap_error;
  EXPECT_TRUE(contains(roadmap_error, "collide")) << roadmap_error;

  const std::string marker_error = bundleError(map_file, "", kMaps + "paper_room_markers.yaml", options);
  EXPECT_TRUE(contains(
      marker_error, "marker_map_file '" + kMaps + "paper_room_markers.yaml' does not fit map_file '" + map_file + "'"))
      << marker_error;
  EXPECT_TRUE(contains(marker_error, "not on its walls")) << marker_error;
  EXPECT_TRUE(contains(bundleError("", "", "", options), "map_file is empty"));
}

TEST(MapBundle, PointsSnapToTheNearestStateOfTheirOwnRegion)
{
  const OccupancyMap map = twoRoomMap(false);
  const DistanceFieldChecker field(map, 0.25);
  const FreeSpaceRegions regions(field);
  ASSERT_EQ(regions.count(), 2u);
  Roadmap roadmap;
  roadmap.addNode(0, 1.0, 2.0);  // west room
  roadmap.addNode(1, 3.5, 2.0);  // east room, 0.5 m from the wall
  roadmap.addNode(2, 5.0, 2.0);
  roadmap.addEdge(1, 2);
  // 0.35 m west of the wall: state 1 is nearer (0.95 m) but behind the wall; state 0 (1.55 m) is taken.
  const GoalSnap west = snapPointToReachableState(roadmap, regions, 2.55, 2.0, "goal_xy");
  EXPECT_EQ(west.state, 0);
  EXPECT_NEAR(west.distance_m, 1.55, 1e-9);
  EXPECT_TRUE(west.error.empty()) << west.error;
  EXPECT_EQ(snapPointToReachableState(roadmap, regions, 4.6, 2.3, "goal_xy").state, 2);
  const GoalSnap wall = snapPointToReachableState(roadmap, regions, 3.0, 2.0, "goal_xy");
  EXPECT_EQ(wall.state, -1);
  EXPECT_TRUE(contains(wall.error, "goal_xy (3, 2) is not in free space")) << wall.error;
  EXPECT_EQ(snapPointToReachableState(roadmap, regions, std::nan(""), 2.0, "start_xy").state, -1);
  Roadmap east_only;
  east_only.addNode(5, 4.0, 2.0);
  const GoalSnap none = snapPointToReachableState(east_only, regions, 1.0, 1.0, "start_xy");
  EXPECT_EQ(none.state, -1);
  EXPECT_TRUE(contains(none.error, "no roadmap state lies in its free-space region")) << none.error;
  // States 0 and 2 in separate regions: no plan can join them.
  EXPECT_TRUE(contains(reachabilityProblem(roadmap, regions, 0, 2), "region"))
      << reachabilityProblem(roadmap, regions, 0, 2);
}
