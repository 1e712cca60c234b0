#include "uav_mdp_nav/core/roadmap/goal_approach.h"

#include <cmath>
#include <sstream>

namespace uav_mdp_nav
{
namespace core
{
GoalApproach planGoalApproach(const FootprintChecker* checker, int from_state, double from_x, double from_y, double x,
                              double y, double xy_tolerance_m)
{
  GoalApproach approach;
  approach.from_state = from_state;
  approach.from_x = from_x;
  approach.from_y = from_y;
  approach.x = x;
  approach.y = y;
  approach.distance_m = std::hypot(x - from_x, y - from_y);
  std::ostringstream why;
  if (!std::isfinite(approach.distance_m))
  {
    why << "the requested position is not finite";
  }
  else if (approach.distance_m <= xy_tolerance_m)
  {
    why << "state " << from_state << " is within xy_goal_tolerance (" << approach.distance_m << " m)";
  }
  else if (checker == nullptr)
  {
    why << "no map to check an approach on (map_file)";
  }
  else if (!checker->isSegmentFree(from_x, from_y, x, y))
  {
    why << "the approach from state " << from_state << " (" << approach.distance_m
        << " m) is blocked: the footprint collides on its segment";
  }
  approach.why_not = why.str();
  approach.fly = approach.why_not.empty();
  return approach;
}

Hop approachHop(const GoalApproach& approach)
{
  Hop hop;
  hop.from = approach.from_state;
  hop.to = kApproachTarget;
  hop.from_x = approach.from_x;
  hop.from_y = approach.from_y;
  hop.to_x = approach.x;
  hop.to_y = approach.y;
  return hop;
}

}  // namespace core
}  // namespace uav_mdp_nav
