#pragma once

// A sparse roadmap pruned from a dense PRM by visibility (Siméon, Laumond & Nissoux 2000, "Visibility-based
// probabilistic roadmaps"): fewer states, one component wherever the dense roadmap has one, every edge checked.
#include <cstddef>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace core
{
/// How the dense roadmap is pruned.
struct SparseRoadmapParams
{
  /// A guard stands for every dense state within this distance that it sees (straight segment free), m (> 0).
  double visibility_radius_m = 1.5;

  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// Outcome of a pruning.
struct SparseRoadmapResult
{
  Roadmap roadmap;              ///< a subset of the dense states (their ids kept), guards first
  std::size_t guards = 0;       ///< states standing for the dense states they see
  std::size_t connectors = 0;   ///< dense states kept to join guards no direct edge joins
  std::size_t guard_edges = 0;  ///< direct guard-to-guard edges
};

/// Prunes `dense` to guards and connectors, deterministically (the dense states in their order):
/// 1. each dense state goes to the nearest guard within visibility_radius_m whose segment to it both checkers pass;
///    a state no guard sees becomes a guard;
/// 2. for each dense edge (u, v) whose guards differ, the guards are joined directly when both checkers pass the
///    segment between them;
/// 3. a dense edge whose guards are still in different components adds u and v as connectors, with the edges
///    guard(u)-u, u-v, v-guard(v) (each already checked).
/// So every two dense states joined in `dense` have guards joined in the result: it has as many components per
/// free-space region as `dense` (or fewer). Every edge passes `field` and `verifier` (FCL, exact): the roadmap's own
/// edges were checked by its builder, and step 2's are checked here.
/// @throws std::invalid_argument on bad parameters.
SparseRoadmapResult sparsifyRoadmap(const Roadmap& dense, const FootprintChecker& field,
                                    const FootprintChecker& verifier, const SparseRoadmapParams& params);

}  // namespace core
}  // namespace uav_mdp_nav
