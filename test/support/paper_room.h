#pragma once

// The shipped paper_room (map, roadmap, markers) as the tests fly on it, loaded once per test process.
#include <memory>
#include <string>

#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace test
{
/// Path of a file in the package's maps/ folder ("paper_room.yaml").
inline std::string shippedMap(const std::string& file)
{
  return std::string(UAV_SOURCE_DIR) + "/maps/" + file;
}

struct PaperRoom
{
  PaperRoom() = default;
  PaperRoom(const PaperRoom&) = delete;  // field refers to map
  PaperRoom& operator=(const PaperRoom&) = delete;

  std::string map_path = shippedMap("paper_room.yaml");
  std::string yaml = core::readFileBytes(map_path);  ///< the map YAML's bytes, as the transition cache key hashes
  core::OccupancyMap map = core::OccupancyMap::loadFromYaml(map_path);
  core::DistanceFieldChecker field{map};  ///< the estimator's footprint checker on map
  core::Roadmap roadmap = core::Roadmap::load(shippedMap("paper_room_roadmap.yaml"));
  std::shared_ptr<const core::MarkerMap> markers =
      std::make_shared<const core::MarkerMap>(core::MarkerMap::loadYaml(shippedMap("paper_room_markers.yaml")));
};

/// paper_room, loaded on first use and shared (read-only) by the tests of the process.
inline const PaperRoom& paperRoom()
{
  static const PaperRoom room;
  return room;
}

}  // namespace test
}  // namespace uav_mdp_nav
