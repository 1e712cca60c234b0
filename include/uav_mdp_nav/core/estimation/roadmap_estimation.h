#pragma once

// Algorithm 1 over a whole roadmap, through the transition cache: what the plan tool and the mdp_planner node
// both do before they can plan.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/estimation/hop_start_measurement.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/goal_approach.h"
#include "uav_mdp_nav/core/roadmap/phase_risk.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
namespace core
{
/// One of `count` parts of the hops (hopShard): a process of a cluster job estimates only its own.
struct HopShard
{
  int index = 0;
  int count = 1;  ///< 1: every hop
};

struct RoadmapEstimate
{
  /// One per directedHops(roadmap), same order (with a shard: the shard's hops only, in that order).
  std::vector<HopEstimate> estimates;
  PhaseRisks phase_risks;  ///< the turns in place and the final alignment (empty: not estimated)
  std::uint64_t cache_key = 0;
  bool from_cache = false;  ///< the whole estimate was read from the cache
  /// Hops whose estimate was read from the cache (every hop when from_cache; otherwise those an edit of the map or
  /// roadmap did not reach: hop_reach.h), of estimates.size().
  std::size_t reused_hops = 0;
  std::string cache_file;  ///< empty without a cache
  /// Non-fatal trouble with the cache: an unusable entry that was recomputed, or a store that failed.
  std::vector<std::string> warnings;
  double estimation_time_s = 0.0;  ///< wall time of the rollouts (0 when read from the cache)
  long rollouts = 0;               ///< rollouts flown (0 when read from the cache), the pilot's not included
  /// With belief model Ekf and ekf_rollout.hop_start = Measured: what the pilot measured (stored with the cache
  /// entry, so also set when read from the cache); the estimate used withHopStart(ekf_rollout, *hop_start).
  std::optional<HopStartMeasurement> hop_start;
};

/// Estimates every directed hop of the roadmap (Algorithm 1) on the distance field, or reads them from `cache`
/// (null: no cache): the whole estimate under transitionCacheKey(...), else each hop under its own key
/// (hopEstimateKeys, in the HopEstimateStore of the cache's directory), estimating only the hops not found; a fresh
/// estimate is stored both ways. With shard.count > 1 only the hops of shard.index (hopShard) are estimated (the
/// supervisor's states and the phases' headings are still the whole roadmap's), and phases not flown on are refused.
/// `progress(done, total)` as in estimateTransitions. With params.belief_model = Ekf, params.ekf_rollout.markers must
/// be set; the line of sight is the map's (walls_hide_markers) or none, whatever params.ekf_rollout.line_of_sight
/// holds. With ekf_rollout.hop_start = Measured, measureHopStart runs first (its time counts in estimation_time_s).
/// Throws std::invalid_argument for invalid params.
RoadmapEstimate estimateRoadmap(const DistanceFieldChecker& checker, const std::string& map_yaml_bytes,
                                const OccupancyMap& map, const Roadmap& roadmap,
                                const TransitionEstimatorParams& params, const TransitionCache* cache,
                                const std::function<void(std::size_t, std::size_t)>& progress = {},
                                const HopShard& shard = {});

/// A pose goal's final approach (roadmap/goal_approach.h: goal state -> requested position) estimated on demand as
/// the roadmap's hops are: the same params, belief model and supervisor attach rule over the roadmap's states, and
/// the hop start the roadmap's estimate measured (`hop_start`, with belief_model ekf). Kept in the per-hop store of
/// `cache`'s directory under its hop key (hopEstimateKeys; null: not kept), read from it when there. Its final
/// alignment is not flown on (the planner prices the goal state's). Throws std::invalid_argument for invalid
/// params; `warning` (may be null): trouble with the store.
HopEstimate estimateApproachHop(const DistanceFieldChecker& checker, const OccupancyMap& map, const Roadmap& roadmap,
                                const GoalApproach& approach, const TransitionEstimatorParams& params,
                                const std::optional<HopStartMeasurement>& hop_start, const TransitionCache* cache,
                                std::string* warning = nullptr);

}  // namespace core
}  // namespace uav_mdp_nav
