#pragma once

// What one hop's estimate depends on, so that a map edit re-estimates only the hops it touches
// (docs/incremental_estimation.md): the region the hop's rollouts fly in, the map cells and roadmap states read
// from there, and the hop's key over them.
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "uav_mdp_nav/core/estimation/supervised_rollout.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/hop.h"

namespace uav_mdp_nav
{
namespace core
{
/// How far a rollout's true pose is taken to stray from the box of its hop's two ends (the start offset, the
/// lateral spread along the hop, the overshoot at s', the turn in place and the final alignment there): 1 m plus
/// 2 m per unit of the larger eta and of the larger sigma of eq. 4 (1.22 m at the default noise, 1.8 m at the very
/// high). A heuristic, not a bound: the noise is unbounded; test_incremental_estimation checks that every pose the
/// rollouts of paper_room's hops test stays within it (the farthest: 0.16 m at the default noise, 1.2 m at the very
/// high).
double hopSpreadBoundM(const TransitionEstimatorParams& params);

/// An axis-aligned box in world coordinates (metres).
struct ReachBox
{
  double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;

  bool contains(double x, double y) const { return x >= min_x && x <= max_x && y >= min_y && y <= max_y; }
  bool intersects(const ReachBox& other) const
  {
    return min_x <= other.max_x && other.min_x <= max_x && min_y <= other.max_y && other.min_y <= max_y;
  }
  ReachBox inflated(double by_m) const { return {min_x - by_m, min_y - by_m, max_x + by_m, max_y + by_m}; }
};

/// The box of the hop's two ends.
ReachBox hopEndsBox(const Hop& hop);
/// Where the hop's rollouts fly (the footprint's centre): hopEndsBox inflated by hopSpreadBoundM(params).
ReachBox hopFlightBox(const Hop& hop, const TransitionEstimatorParams& params);

/// The map region the hop's estimate reads: the flight box inflated by the footprint radius and two cells (the
/// collision test at a centre reads the cells within the footprint), and with belief_model ekf also by the camera's
/// max_range_m (the walls that can hide a marker from the flight box lie on the sight lines within that range).
ReachBox hopMapBox(const Hop& hop, const TransitionEstimatorParams& params, double footprint_radius_m,
                   double resolution_m);

/// The keys of `hops` (same order): each a stable hash of the estimate model's version, estimateKeyJson(params), the
/// footprint radius, the map's frame (size, resolution, origin), the hop's ends, the occupancy cells in
/// hopMapBox, the roadmap states the supervisor may re-attach to from the flight box (within attach_radius_m of it),
/// the headings of the hops out of s' (what the phases flown on turn to), and with belief_model ekf the hop start the
/// rollouts fly from s (run_params.ekf_rollout.atState(s): a measured hop start enters only as far as it sets
/// these). `params` as given to estimateRoadmap, `run_params` as the rollouts fly (the measured hop start applied).
std::vector<std::uint64_t> hopEstimateKeys(const OccupancyMap& map, const std::vector<Hop>& all_hops,
                                           const std::vector<Hop>& hops, const TransitionEstimatorParams& params,
                                           const TransitionEstimatorParams& run_params, double footprint_radius_m);

/// The shard (0 .. count - 1) of the hop from -> to: a stable hash of the pair, the same on every machine.
int hopShard(int from, int to, int count);

}  // namespace core
}  // namespace uav_mdp_nav
