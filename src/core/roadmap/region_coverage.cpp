#include "uav_mdp_nav/core/roadmap/region_coverage.h"

#include <set>

namespace uav_mdp_nav
{
namespace core
{
RegionCoverage regionCoverage(const Roadmap& roadmap, const FreeSpaceRegions& free_space, double min_region_area_m2)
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
  std::vector<std::set<std::size_t>> components(coverage.regions.size());
  const std::vector<std::size_t> label = roadmap.componentLabels();
  for (std::size_t i = 0; i < roadmap.nodeCount(); ++i)
  {
    const int region = free_space.regionAt(roadmap.nodes()[i].x, roadmap.nodes()[i].y);
    if (region >= 0 && kept_index[region] >= 0)
    {
      components[kept_index[region]].insert(label[i]);
    }
  }
  for (std::size_t r = 0; r < components.size(); ++r)
  {
    coverage.components_per_region.push_back(components[r].size());
    if (components[r].size() != 1)
    {
      coverage.disconnected.push_back(r);
    }
  }
  return coverage;
}

}  // namespace core
}  // namespace uav_mdp_nav
