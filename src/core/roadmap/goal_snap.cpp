#include "uav_mdp_nav/core/roadmap/goal_snap.h"

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// The id of the state nearest to (x, y) among those `eligible` accepts (ties: the smaller id), -1 when none;
/// its distance in *distance_m (infinity when none).
int nearestState(const Roadmap& roadmap, double x, double y, const std::function<bool(const RoadmapNode&)>& eligible,
                 double* distance_m)
{
  int nearest = -1;
  double best = std::numeric_limits<double>::infinity();
  for (const RoadmapNode& node : roadmap.nodes())
  {
    const double d = std::hypot(node.x - x, node.y - y);
    if ((d < best || (d == best && node.id < nearest)) && eligible(node))
    {
      best = d;
      nearest = node.id;
    }
  }
  *distance_m = best;
  return nearest;
}
}  // namespace

GoalSnap snapGoalToState(const Roadmap& roadmap, const FootprintChecker* checker, double x, double y,
                         double max_distance_m)
{
  GoalSnap snap;
  std::ostringstream where;
  where << "goal pose (" << x << ", " << y << ")";
  if (!std::isfinite(x) || !std::isfinite(y))
  {
    snap.error = where.str() + " is not finite";
    return snap;
  }
  if (checker != nullptr && !checker->isFree(x, y))
  {
    snap.error = where.str() + " is inside an obstacle (the drone's footprint collides there)";
    return snap;
  }
  double best = 0.0;
  const int nearest = nearestState(
      roadmap, x, y, [](const RoadmapNode&) { return true; }, &best);
  snap.distance_m = best;
  if (nearest < 0)
  {
    snap.error = where.str() + ": the roadmap has no states";
    return snap;
  }
  if (best > max_distance_m)
  {
    std::ostringstream why;
    why << where.str() << " is " << best << " m from the nearest roadmap state " << nearest << " (max "
        << max_distance_m << " m)";
    snap.error = why.str();
    return snap;
  }
  snap.state = nearest;
  return snap;
}

GoalSnap snapPointToReachableState(const Roadmap& roadmap, const FreeSpaceRegions& free_space, double x, double y,
                                   const std::string& what)
{
  GoalSnap snap;
  std::ostringstream where;
  where << what << " (" << x << ", " << y << ")";
  if (!std::isfinite(x) || !std::isfinite(y))
  {
    snap.error = where.str() + " is not finite";
    return snap;
  }
  const int region = free_space.regionAt(x, y);
  if (region < 0)
  {
    snap.error = where.str() + " is not in free space: the drone's footprint does not fit there";
    return snap;
  }
  double best = 0.0;
  const int nearest = nearestState(
      roadmap, x, y, [&](const RoadmapNode& node) { return free_space.regionAt(node.x, node.y) == region; }, &best);
  if (nearest < 0)
  {
    snap.error = where.str() + ": no roadmap state lies in its free-space region " +
                 free_space.regions()[static_cast<std::size_t>(region)].boundingBoxText();
    return snap;
  }
  snap.state = nearest;
  snap.distance_m = best;
  return snap;
}

}  // namespace core
}  // namespace uav_mdp_nav
