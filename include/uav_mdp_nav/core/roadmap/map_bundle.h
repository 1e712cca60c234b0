#pragma once

// A mission's map with its roadmap and marker map: the files given are checked against the map, the ones not given
// are generated (the PRM builder, the marker placement) into a folder keyed on the map's cells and reused from
// there. What mission.launch, scripts/run_mission.sh and the plan and evaluate tools fly on (map_bundle tool).
#include <cstdint>
#include <stdexcept>
#include <string>

#include "uav_mdp_nav/core/localization/marker_placement.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"

namespace uav_mdp_nav
{
namespace core
{
/// A map, roadmap or marker map that cannot be used together; the message names the files and the problem.
class MapBundleError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// How the files not given are generated.
struct MapBundleOptions
{
  std::string cache_dir;  ///< where generated files go; empty: defaultMapBundleDir()
  double footprint_radius_m = kDefaultFootprintRadiusM;
  PrmParams prm = defaultBundlePrm();  ///< a generated roadmap (grown until each free-space region is connected)
  MarkerPlacementOptions markers;      ///< generated markers
  std::uint64_t marker_seed = 1;       ///< placeMarkers' tie-breaking stream

  /// 40 uniform states, each joined to its 6 nearest: a small roadmap, so the first estimate stays short.
  static PrmParams defaultBundlePrm();
};

/// The three files a mission uses, each checked against the map.
struct MapBundle
{
  std::string map_file;
  std::string roadmap_file;
  std::string marker_map_file;
  bool roadmap_generated = false;  ///< written now (false when given or reused from the folder)
  bool markers_generated = false;
  std::string generated_dir;  ///< the folder of this map's generated files ("" when none was needed)
  std::size_t roadmap_states = 0;
  std::size_t markers = 0;
};

/// The map_file's bundle: roadmap_file and marker_map_file when given (non-empty), otherwise
/// <cache_dir>/<map cells hash>/roadmap_prm<N>_seed<S>.yaml (buildPrmRoadmap) and markers_<states hash>.yaml
/// (placeMarkers for the roadmap's states), generated when absent and reused when present. Every file, given or
/// reused, is checked: each roadmap state and edge free for the footprint (validateAgainstMap, FCL), each marker on
/// a wall face of this map (validateMarkerMap). @throws MapBundleError naming the file and its first problems,
/// MapLoadError / RoadmapError for unreadable files.
MapBundle prepareMapBundle(const std::string& map_file, const std::string& roadmap_file,
                           const std::string& marker_map_file, const MapBundleOptions& options);

/// Every marker of the file on a wall face of `map` (validateMarkerMap, the rule of marker_tool --validate).
/// @throws MapBundleError "marker_map_file 'F' does not fit <map_description>: N markers are not on its walls (a
/// marker map of another map?)" with the first problems; std::runtime_error naming the file when it is unreadable.
void checkMarkerMapFits(const OccupancyMap& map, const std::string& marker_map_file,
                        const std::string& map_description);

/// $ROS_HOME/uav_mdp_nav/generated, or ~/.ros/uav_mdp_nav/generated when ROS_HOME is not set.
std::string defaultMapBundleDir();

}  // namespace core
}  // namespace uav_mdp_nav
