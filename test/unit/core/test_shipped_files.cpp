// Every shipped map, marker map, roadmap and config file loads, and they agree with each other (cartographer_ros
// keeps a test like this for its configuration files).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/localization/ideal_observation_sampler.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/localization/pinhole_camera.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace
{
using namespace uav_mdp_nav::core;
namespace fs = std::filesystem;

const fs::path kMaps = fs::path(UAV_SOURCE_DIR) / "maps";

bool endsWith(const std::string& text, const std::string& suffix)
{
  return text.size() > suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool isBlockedAt(const OccupancyMap& map, double x, double y)
{
  const CellIndex cell = map.worldToCell(x, y);
  return !map.contains(cell) || map.isBlocked(cell);
}

/// Markers the detector could use from (x, y): the ideal-observation test of the missions (incidence, walls hiding
/// markers with the renderer's margin) within a range below the detector's 4 m, so the marker is not at its edge.
/// The field of view is all round here: the heading is chosen afterwards. Returns their bearings in the map frame.
std::vector<double> visibleMarkerBearings(const MarkerMap& markers, const LineOfSightFn& line_of_sight, double x,
                                          double y)
{
  IdealObservationParams params;
  params.max_range_m = 3.5;
  params.half_fov_rad = M_PI;
  RandomSource rng(1);
  std::vector<MarkerObservation> observations;
  sampleIdealObservations(Pose2D{x, y, 0.0}, markers, params, rng, line_of_sight, &observations);
  std::vector<double> bearings;
  for (const MarkerObservation& o : observations)
  {
    const MarkerPose* m = markers.find(o.id);
    bearings.push_back(std::atan2(m->y - y, m->x - x));  // exact, not the noisy observed bearing
  }
  return bearings;
}

/// True if some heading puts at least two of these bearings inside the camera's horizontal field of view: two of
/// them differ by at most its width.
bool twoFitInTheFieldOfView(std::vector<double> bearings, double fov_rad)
{
  std::sort(bearings.begin(), bearings.end());
  const std::size_t n = bearings.size();
  for (std::size_t i = 0; i < n && n >= 2; ++i)
  {
    const double next = i + 1 < n ? bearings[i + 1] : bearings[0] + 2.0 * M_PI;  // the wrap at +-pi
    if (next - bearings[i] <= fov_rad)
    {
      return true;
    }
  }
  return false;
}
}  // namespace

TEST(ShippedFiles, EveryMapHasAMarkerMapWithMarkersOnWallsFacingFreeSpace)
{
  int maps = 0;
  for (const auto& entry : fs::directory_iterator(kMaps))
  {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() != ".yaml" || endsWith(stem, "_roadmap") || endsWith(stem, "_markers"))
    {
      continue;  // NAME_roadmap.yaml and NAME_markers.yaml are checked with their map
    }
    ++maps;
    const OccupancyMap map = OccupancyMap::loadFromYaml(entry.path().string());
    const fs::path markers_path = kMaps / (stem + "_markers.yaml");
    ASSERT_TRUE(fs::exists(markers_path)) << stem << " has no marker map";
    const MarkerMap markers = MarkerMap::loadYaml(markers_path.string());
    EXPECT_GE(markers.markers().size(), 8u) << stem;
    for (const MarkerPose& m : markers.markers())
    {
      // On a wall face: free space 10 cm in front, wall 4 cm behind (the thinnest walls are 10 cm).
      EXPECT_FALSE(isBlockedAt(map, m.x + 0.1 * std::cos(m.yaw), m.y + 0.1 * std::sin(m.yaw)))
          << stem << " marker " << m.id << " does not face free space";
      EXPECT_TRUE(isBlockedAt(map, m.x - 0.04 * std::cos(m.yaw), m.y - 0.04 * std::sin(m.yaw)))
          << stem << " marker " << m.id << " is not on a wall";
    }
  }
  EXPECT_EQ(maps, 4);
}

TEST(ShippedFiles, ShippedRoadmapsAreCollisionFreeAndConnectedOnTheirMaps)
{
  int roadmaps = 0;
  for (const auto& entry : fs::directory_iterator(kMaps))
  {
    const std::string name = entry.path().filename().string();
    const std::string suffix = "_roadmap.yaml";
    if (!endsWith(name, suffix))
    {
      continue;
    }
    ++roadmaps;
    const std::string map_name = name.substr(0, name.size() - suffix.size());
    const OccupancyMap map = OccupancyMap::loadFromYaml((kMaps / (map_name + ".yaml")).string());
    const FclCollisionChecker checker(map, kDefaultFootprintRadiusM);
    const Roadmap roadmap = Roadmap::load(entry.path().string());
    EXPECT_TRUE(validateAgainstMap(roadmap, checker).empty()) << name;
    EXPECT_EQ(roadmap.componentCount(), 1u) << name;
  }
  EXPECT_GE(roadmaps, 3);
}

// The EKF needs markers along the roadmap: a state is covered when, for some heading, at least two markers are
// inside the front camera's field of view within 3.5 m and not hidden by walls. Floors: what the shipped marker
// maps achieve (scripts/generate_maps.py: every state of office and corridor; the warehouse's open north end has
// states farther than 3.5 m from any structure, 92.2 % are covered; paper_room's hand-made map leaves state 27,
// 27 of 28).
TEST(ShippedFiles, MarkerMapsCoverTheirRoadmaps)
{
  const std::map<std::string, double> floors = {
      {"office", 1.0}, {"corridor", 1.0}, {"warehouse", 0.92}, {"paper_room", 27.0 / 28.0}};
  const PinholeCamera camera;
  const double fov_rad = 2.0 * std::atan2(0.5 * camera.width_px, camera.fx_px);
  int roadmaps = 0;
  for (const auto& [name, floor] : floors)
  {
    const OccupancyMap map = OccupancyMap::loadFromYaml((kMaps / (name + ".yaml")).string());
    const MarkerMap markers = MarkerMap::loadYaml((kMaps / (name + "_markers.yaml")).string());
    const Roadmap roadmap = Roadmap::load((kMaps / (name + "_roadmap.yaml")).string());
    const LineOfSightFn line_of_sight = mapLineOfSight(map);
    std::size_t covered = 0;
    std::vector<int> blind;
    for (const RoadmapNode& node : roadmap.nodes())
    {
      if (twoFitInTheFieldOfView(visibleMarkerBearings(markers, line_of_sight, node.x, node.y), fov_rad))
      {
        ++covered;
      }
      else
      {
        blind.push_back(node.id);
      }
    }
    ++roadmaps;
    const double coverage = static_cast<double>(covered) / static_cast<double>(roadmap.nodeCount());
    std::string blind_text;
    for (std::size_t i = 0; i < blind.size() && i < 20; ++i)
    {
      blind_text += " " + std::to_string(blind[i]);
    }
    std::cout << name << ": " << covered << " of " << roadmap.nodeCount() << " states covered (" << 100.0 * coverage
              << " %), " << markers.markers().size() << " markers; blind:" << blind_text << "\n";
    EXPECT_GE(coverage, floor) << name << ": blind states" << blind_text;
  }
  EXPECT_EQ(roadmaps, 4);
}

TEST(ShippedFiles, EveryConfigFileIsAYamlMapping)
{
  int files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(UAV_SOURCE_DIR) / "config"))
  {
    if (entry.path().extension() != ".yaml")
    {
      continue;
    }
    ++files;
    YAML::Node node;
    ASSERT_NO_THROW(node = YAML::LoadFile(entry.path().string())) << entry.path();
    EXPECT_TRUE(node.IsMap()) << entry.path();
    EXPECT_GT(node.size(), 0u) << entry.path();
  }
  EXPECT_GE(files, 4);
}

TEST(ShippedFiles, TwoMarkersFitInTheFieldOfViewAcrossTheWrapAtPi)
{
  const double fov = 2.0 * std::atan2(320.0, 530.0);      // 1.086 rad
  EXPECT_TRUE(twoFitInTheFieldOfView({3.0, -3.0}, fov));  // 0.28 rad apart across +-pi
  EXPECT_TRUE(twoFitInTheFieldOfView({-2.0, 0.5, 1.5}, fov));
  EXPECT_FALSE(twoFitInTheFieldOfView({0.0, 1.2}, fov));
  EXPECT_FALSE(twoFitInTheFieldOfView({0.0, 2.0, -2.0}, fov));
  EXPECT_FALSE(twoFitInTheFieldOfView({0.4}, fov));
  EXPECT_FALSE(twoFitInTheFieldOfView({}, fov));
}
