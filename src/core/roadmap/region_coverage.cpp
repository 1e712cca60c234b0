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

std::string reachabilityProblem(const Roadmap& roadmap, const FreeSpaceRegions& free_space, int start_id, int goal_id)
{
  const RoadmapNode& start = roadmap.node(start_id);
  const RoadmapNode& goal = roadmap.node(goal_id);
  std::size_t start_index = 0, goal_index = 0;
  for (std::size_t i = 0; i < roadmap.nodeCount(); ++i)
  {
    start_index = roadmap.nodes()[i].id == start_id ? i : start_index;
    goal_index = roadmap.nodes()[i].id == goal_id ? i : goal_index;
  }
  const std::vector<std::size_t> label = roadmap.componentLabels();
  const int start_region = free_space.regionAt(start.x, start.y);
  const int goal_region = free_space.regionAt(goal.x, goal.y);
  // The roadmap's edges are checked on their own: a component joining two regions (through a gap the field's
  // grid closes) is a path.
  if (label[start_index] == label[goal_index] || start_region < 0 || goal_region < 0)
  {
    return "";
  }
  const std::string states =
      "goal state " + std::to_string(goal_id) + " is unreachable from start state " + std::to_string(start_id) + ": ";
  if (start_region != goal_region)
  {
    return states + "the goal lies in the free-space region " + free_space.regions()[goal_region].boundingBoxText() +
           ", the start in " + free_space.regions()[start_region].boundingBoxText() +
           ", and no path for the footprint joins them (walls, or gaps narrower than the footprint)";
  }
  return states + "both lie in the free-space region " + free_space.regions()[start_region].boundingBoxText() +
         " but in different components of the roadmap; rebuild it connected there (roadmap_tool --require-connected)";
}

}  // namespace core
}  // namespace uav_mdp_nav
