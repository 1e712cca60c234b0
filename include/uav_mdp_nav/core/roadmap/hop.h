#pragma once

// A directed hop of the roadmap (the MDP's action "go to neighbour s'") and its Monte Carlo estimate: the
// currency between the roadmap, the estimator, the planners and the executive.
#include <cstdint>
#include <vector>

#include "uav_mdp_nav/core/roadmap/phase_risk.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace core
{
/// A directed hop s -> s' of the roadmap, with the states' positions.
struct Hop
{
  int from = 0;
  int to = 0;
  double from_x = 0.0, from_y = 0.0;
  double to_x = 0.0, to_y = 0.0;
};

/// Missed rollouts of a hop that the supervisor re-attached to `state` (the nearest state to the belief).
struct ReattachCount
{
  int state = -1;
  int count = 0;
};

/// The estimate for one hop.
struct HopEstimate
{
  int from = 0;
  int to = 0;
  int samples = 0;
  int successes = 0;
  int collisions = 0;         ///< the footprint hit an obstacle
  int misses = 0;             ///< no collision, but ended >= margin from s'
  int lost_localization = 0;  ///< the supervisor's hold would have given up during the hop
  int timeouts = 0;           ///< not arrived within the supervisor's hop timeout
  /// Where the misses re-attached (counts sum to at most misses; the rest found no state to attach to).
  std::vector<ReattachCount> reattached;
  double probability = 0.0;
  double ci95_low = 0.0, ci95_high = 1.0;  ///< Wilson score interval
  double mean_time_s = 0.0;                ///< mean traverse time of the successful rollouts (NaN if none)
  double nominal_time_s = 0.0;             ///< noise-free traverse time
  /// The phases flown on at `to` from this hop's successful rollouts, by bin of |turn| (PhaseRiskTable's bins):
  /// the turn in place to face a hop out of `to`, and the final alignment there. Empty unless the estimator flew
  /// them (EKF rollouts under the supervisor, phases estimated: estimation/phase_continuation.h).
  std::vector<PhaseRiskCell> turn_after;
  std::vector<PhaseRiskCell> final_align_after;
};

/// A hop's success probability to plan with instead of its estimate's (live re-planning: the mission supervisor's
/// posterior after flown attempts, mission/hop_evidence.h).
struct HopOverride
{
  int from = 0;
  int to = 0;
  double probability = 0.0;
};

/// Both directions of every roadmap edge, in edge order: (from -> to), then (to -> from). A roadmap edge is
/// undirected, but a hop's success depends on its direction (the manoeuvre faces s', Algorithm 1), so each
/// direction is estimated on its own.
std::vector<Hop> directedHops(const Roadmap& roadmap);

/// One 64-bit key per directed hop (from, to): for maps keyed by hop.
inline std::uint64_t hopKey(int from, int to)
{
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
}

}  // namespace core
}  // namespace uav_mdp_nav
