#include "uav_mdp_nav/core/planning/roadmap_graph.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace uav_mdp_nav
{
namespace core
{
StateIndex::StateIndex(const Roadmap& roadmap)
{
  ids_.reserve(roadmap.nodeCount());
  for (const RoadmapNode& node : roadmap.nodes())
  {
    index_of_id_.emplace(node.id, static_cast<int>(ids_.size()));
    ids_.push_back(node.id);
  }
}

int StateIndex::indexOf(int id) const
{
  const auto it = index_of_id_.find(id);
  return it == index_of_id_.end() ? -1 : it->second;
}

RoadmapTransitionGraph buildTransitionGraph(const Roadmap& roadmap, const std::vector<HopEstimate>& estimates)
{
  RoadmapTransitionGraph result;
  result.index = StateIndex(roadmap);
  result.graph = TransitionGraph(result.index.size());
  for (const HopEstimate& estimate : estimates)
  {
    const std::string hop = "hop (" + std::to_string(estimate.from) + " -> " + std::to_string(estimate.to) + ")";
    if (!roadmap.hasNode(estimate.from) || !roadmap.hasNode(estimate.to) ||
        !roadmap.hasEdge(estimate.from, estimate.to))
    {
      throw std::invalid_argument("transition estimate " + hop + " is not an edge of the roadmap");
    }
    const int from = result.index.indexOf(estimate.from);
    const int to = result.index.indexOf(estimate.to);
    if (result.graph.findEdge(from, to) != nullptr)
    {
      throw std::invalid_argument("transition estimate " + hop + " is given twice");
    }
    if (!std::isfinite(estimate.nominal_time_s))
    {
      result.unflyable_hops.push_back(estimate);
      continue;
    }
    std::vector<MissOutcome> misses;
    for (const ReattachCount& reattached : estimate.reattached)
    {
      const int state = result.index.indexOf(reattached.state);
      if (state < 0 || reattached.count < 0 || estimate.samples <= 0)
      {
        throw std::invalid_argument("transition estimate " + hop + ": re-attachment to state " +
                                    std::to_string(reattached.state) + " (count " + std::to_string(reattached.count) +
                                    ", samples " + std::to_string(estimate.samples) +
                                    ") needs a roadmap state, a count >= 0 and samples > 0");
      }
      if (reattached.count > 0)
      {
        misses.push_back({state, static_cast<double>(reattached.count) / estimate.samples});
      }
    }
    result.graph.addEdge(from, to, estimate.probability, estimate.nominal_time_s, std::move(misses));
  }
  result.graph.throwIfInvalid();
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
