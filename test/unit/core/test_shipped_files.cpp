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
#include "uav_mdp_nav/core/localization/marker_coverage.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/localization/marker_map_check.h"
#include "uav_mdp_nav/core/localization/marker_placement.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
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
    for (const MarkerProblem& problem : validateMarkerMap(map, MarkerMap::readYaml(markers_path.string())))
    {
      ADD_FAILURE() << stem << ": " << problem.message;
    }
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
  const MarkerCoverageParams params;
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
      if (twoFitInTheFieldOfView(visibleMarkerBearings(markers.markers(), line_of_sight, node.x, node.y, params),
                                 params.camera_fov_rad))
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
