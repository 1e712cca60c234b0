#include "uav_mdp_nav/core/roadmap/region_coverage.h"

#include <algorithm>
#include <utility>

namespace uav_mdp_nav
{
namespace core
{
RegionCoverage regionCoverage(const Roadmap& roadmap, const FreeSpaceRegions& free_space, double min_region_area_m2)
{
  return regionCoverage(roadmap.nodes(), roadmap.componentLabels(), free_space, min_region_area_m2);
}

RegionCoverage regionCoverage(const std::vector<RoadmapNode>& nodes, const std::vector<std::size_t>& component_of_node,
                              const FreeSpaceRegions& free_space, double min_region_area_m2)
{
  RegionCoverage coverage;
  std::vector<int> kept_index(free_space.count(), -1);
  for (std::size_t r = 0; r < free_space.count(); ++r)
  {
    if (free_space.regions()[r].area_m2 < min_region_area_m2)
    {
      ++coverage.ignored_small_regions;
      continue;
    }
    kept_index[r] = static_cast<int>(coverage.regions.size());
    coverage.regions.push_back(free_space.regions()[r]);
  }
  std::vector<std::pair<std::size_t, std::size_t>> region_component;  // (kept region, component) per state
  region_component.reserve(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i)
  {
    const int region = free_space.regionAt(nodes[i].x, nodes[i].y);
    if (region >= 0 && kept_index[region] >= 0)
    {
      region_component.emplace_back(static_cast<std::size_t>(kept_index[region]), component_of_node[i]);
    }
  }
  std::sort(region_component.begin(), region_component.end());
  region_component.erase(std::unique(region_component.begin(), region_component.end()), region_component.end());
  coverage.components_per_region.assign(coverage.regions.size(), 0);
  for (const auto& entry : region_component)
  {
    ++coverage.components_per_region[entry.first];
  }
  for (std::size_t r = 0; r < coverage.regions.size(); ++r)
  {
    if (coverage.components_per_region[r] != 1)
    {
      coverage.disconnected.push_back(r);
    }
  }
  return coverage;
}

}  // namespace core
}  // namespace uav_mdp_nav
