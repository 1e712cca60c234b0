// Every shipped map, marker map, roadmap and config file loads, and they agree with each other (cartographer_ros
// keeps a test like this for its configuration files).
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "uav_mdp_nav/core/footprint_collision.h"
#include "uav_mdp_nav/core/marker_map.h"
#include "uav_mdp_nav/core/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap.h"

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
