#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace core
{
/// How a roadmap's components sit in the free-space regions of the field it was built on.
struct RegionCoverage
{
  /// Regions of at least the minimum area, largest first: the free_space_components a roadmap should match.
  std::vector<FreeSpaceRegion> regions;
  /// Per region above, the number of roadmap components with a state in it (0: no state there).
  std::vector<std::size_t> components_per_region;
  /// Indices into `regions` whose component count is not 1.
  std::vector<std::size_t> disconnected;
  std::size_t ignored_small_regions = 0;  ///< regions below the minimum area, left out above

  /// True when every region holds exactly one roadmap component.
  bool connected() const { return disconnected.empty(); }
};

/// Counts the roadmap components per free-space region; regions smaller than min_region_area_m2 are left out.
/// States outside every region (only possible for a roadmap built on another field) are not counted.
RegionCoverage regionCoverage(const Roadmap& roadmap, const FreeSpaceRegions& free_space, double min_region_area_m2);
/// The same for states at `nodes` whose components are `component_of_node` (one label per node).
RegionCoverage regionCoverage(const std::vector<RoadmapNode>& nodes, const std::vector<std::size_t>& component_of_node,
                              const FreeSpaceRegions& free_space, double min_region_area_m2);

/// Why no plan can join two roadmap states, found without estimating anything: empty when both lie in one roadmap
/// component; otherwise a message naming the states and the free-space regions (different regions: no path for the
/// footprint exists at all; one region: the roadmap is not connected there). States outside every region give an
/// empty answer here (the roadmap's collision check reports them). @throws RoadmapError on an unknown id.
std::string reachabilityProblem(const Roadmap& roadmap, const FreeSpaceRegions& free_space, int start_id, int goal_id);

}  // namespace core
}  // namespace uav_mdp_nav
