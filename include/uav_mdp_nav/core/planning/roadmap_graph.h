#pragma once

// From a roadmap (stable, possibly sparse ids) to the planners' TransitionGraph (contiguous indices 0..N-1):
// the directed hops Algorithm 1 estimates, and the map between roadmap ids and graph indices.
#include <string>
#include <unordered_map>
#include <vector>

#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/core/roadmap/hop.h"
#include "uav_mdp_nav/core/planning/transition_graph.h"

namespace uav_mdp_nav
{
namespace core
{
/// Roadmap ids <-> graph indices. Indices follow the roadmap's node order, so they are stable for a given file.
class StateIndex
{
public:
  StateIndex() = default;
  explicit StateIndex(const Roadmap& roadmap);

  int size() const { return static_cast<int>(ids_.size()); }
  bool contains(int id) const { return index_of_id_.count(id) != 0; }
  /// The graph index of a roadmap id, -1 if the roadmap has no such state.
  int indexOf(int id) const;
  /// The roadmap id of a graph index (0 <= index < size()).
  int idOf(int index) const { return ids_[index]; }
  const std::vector<int>& ids() const { return ids_; }

private:
  std::vector<int> ids_;
  std::unordered_map<int, int> index_of_id_;
};

/// The planners' view of an estimated roadmap.
struct RoadmapTransitionGraph
{
  StateIndex index;
  /// Over indices; p = HopEstimate::probability, T = HopEstimate::nominal_time_s, a miss per re-attachment state
  /// (HopEstimate::reattached, count / samples).
  TransitionGraph graph;
  /// Hops left out because their noise-free flight never arrives (nominal time +inf): they are no action.
  std::vector<HopEstimate> unflyable_hops;
};

/// Builds the graph from one estimate per directed hop of `roadmap`. Throws std::invalid_argument naming the hop
/// when an estimate's ids are not a roadmap edge, or a hop appears twice.
RoadmapTransitionGraph buildTransitionGraph(const Roadmap& roadmap, const std::vector<HopEstimate>& estimates);

}  // namespace core
}  // namespace uav_mdp_nav
