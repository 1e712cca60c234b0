#pragma once

// A pose goal taken to a roadmap state (the mission executive's pose goals: rviz "2D Nav Goal", move_base).
#include <string>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace core
{
/// The state a goal point was taken to, or why it cannot be.
struct GoalSnap
{
  int state = -1;           ///< -1 when refused
  double distance_m = 0.0;  ///< from the point to that state (to the nearest state when refused for distance)
  std::string error;        ///< empty when accepted
};

/// The roadmap state nearest to (x, y) (ties: the smaller id), refused when the point is not finite, the footprint
/// collides there (`checker`, may be null: no check), the roadmap is empty or the nearest state is farther than
/// max_distance_m. The error names the point and the reason.
GoalSnap snapGoalToState(const Roadmap& roadmap, const FootprintChecker* checker, double x, double y,
                         double max_distance_m);

/// The roadmap state nearest to (x, y) among the states in the point's own free-space region (a state behind a
/// wall is never taken, however near), for the start and goal points of a mission (start_xy, goal_xy). Refused
/// when the point is not finite, the footprint fits nowhere near it (no region holds it) or its region holds no
/// state. The error begins with `what` ("start_xy (1, 2)") and says why.
GoalSnap snapPointToReachableState(const Roadmap& roadmap, const FreeSpaceRegions& free_space, double x, double y,
                                   const std::string& what);

}  // namespace core
}  // namespace uav_mdp_nav
