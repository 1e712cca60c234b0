#pragma once

// The final approach of a pose goal: a hop from the goal state (where the goal was snapped) to the requested pose,
// flown when the request is off the state by more than the xy tolerance and the footprint's straight segment there
// is free (the roadmap's edge check).
#include <string>

#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/roadmap/hop.h"

namespace uav_mdp_nav
{
namespace core
{
/// The approach hop's `to` (not a roadmap state): its estimate and nominal time are keyed hopKey(state, this).
constexpr int kApproachTarget = -2;

/// Whether a pose goal ends with an approach, and why not.
struct GoalApproach
{
  bool fly = false;     ///< the approach hop is flown
  int from_state = -1;  ///< the goal state it starts at
  double from_x = 0.0, from_y = 0.0;
  double x = 0.0, y = 0.0;  ///< the requested position
  double distance_m = 0.0;  ///< from the state to the requested position
  std::string why_not;      ///< empty when flown
};

/// The approach from state `from_state` at (from_x, from_y) to the requested (x, y): flown when distance >
/// xy_tolerance_m and checker (non-null) finds the footprint's segment free. Without a checker there is no approach
/// (it could not be checked).
GoalApproach planGoalApproach(const FootprintChecker* checker, int from_state, double from_x, double from_y, double x,
                              double y, double xy_tolerance_m);

/// The approach as a directed hop (to = kApproachTarget), for the estimator.
Hop approachHop(const GoalApproach& approach);

}  // namespace core
}  // namespace uav_mdp_nav
