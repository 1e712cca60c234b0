#include "uav_mdp_nav/ros/mission_goal_resolution.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <ros/console.h>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/roadmap/goal_snap.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
std::unique_ptr<core::OccupancyMap> loadGoalCheckMap(const ros::NodeHandle& pnh, const std::string& map_file)
{
  if (map_file.empty())
  {
    return nullptr;
  }
  try
  {
    return std::make_unique<core::OccupancyMap>(core::OccupancyMap::loadFromYaml(map_file));
  }
  catch (const std::exception& e)
  {
    throw ParamError("parameter '" + pnh.resolveName("map_file") + "': " + e.what());
  }
}

ResolvedGoal resolveMissionGoal(const MissionRequest& request, const core::Roadmap& roadmap,
                                const core::FclCollisionChecker* checker, const std::string& map_frame,
                                double goal_snap_radius_m)
{
  ResolvedGoal goal;
  goal.goal_state = request.goal_state;
  goal.goal_heading_rad = request.goal_heading_rad;
  if (!request.pose_goal)
  {
    if (!roadmap.hasNode(goal.goal_state))
    {
      goal.error = "goal_state " + std::to_string(goal.goal_state) + " is not a roadmap state";
    }
    else if (std::isinf(goal.goal_heading_rad))
    {
      goal.error = "goal_heading_rad must be finite or NaN (keep the heading)";
    }
    return goal;
  }
  const geometry_msgs::Pose& pose = request.pose.pose;
  std::string problem = firstNonFiniteField(pose);
  if (!problem.empty())
  {
    goal.error = "goal pose has non-finite " + problem;
    return goal;
  }
  if (!request.pose.header.frame_id.empty() && request.pose.header.frame_id != map_frame)
  {
    goal.error = "goal pose is in frame '" + request.pose.header.frame_id + "', expected '" + map_frame + "'";
    return goal;
  }
  const auto& q = pose.orientation;
  if (q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 0.0)
  {
    goal.goal_heading_rad = std::numeric_limits<double>::quiet_NaN();  // keep the heading of the last hop
  }
  else if (!(problem = checkQuaternion(q)).empty())
  {
    goal.error = "goal pose: " + problem;
    return goal;
  }
  else
  {
    goal.goal_heading_rad = yawFromQuaternion(q);
  }
  const core::GoalSnap snap =
      core::snapGoalToState(roadmap, checker, pose.position.x, pose.position.y, goal_snap_radius_m);
  if (!snap.error.empty())
  {
    goal.error = snap.error + " (goal_snap_radius_m " + std::to_string(goal_snap_radius_m) + ")";
    return goal;
  }
  goal.goal_state = snap.state;
  goal.snap_distance_m = snap.distance_m;
  ROS_INFO("mission_executive: goal pose (%.2f, %.2f) taken to state %d (%.2f m away)", pose.position.x,
           pose.position.y, snap.state, snap.distance_m);
  return goal;
}

core::GoalApproach goalApproach(const MissionRequest& request, const ResolvedGoal& goal, const core::Roadmap& roadmap,
                                const core::FootprintChecker* checker, double xy_goal_tolerance_m)
{
  core::GoalApproach approach;
  if (!request.pose_goal || !goal.error.empty() || !roadmap.hasNode(goal.goal_state))
  {
    approach.why_not = "not a pose goal";
    return approach;
  }
  const core::RoadmapNode& state = roadmap.node(goal.goal_state);
  const geometry_msgs::Point& requested = request.pose.pose.position;
  approach =
      core::planGoalApproach(checker, goal.goal_state, state.x, state.y, requested.x, requested.y, xy_goal_tolerance_m);
  if (approach.fly)
  {
    ROS_INFO("mission_executive: final approach from state %d to (%.2f, %.2f), %.2f m", goal.goal_state, requested.x,
             requested.y, approach.distance_m);
  }
  else
  {
    ROS_INFO("mission_executive: no final approach: %s", approach.why_not.c_str());
  }
  return approach;
}

PoseGoalArrival poseGoalArrival(const MissionRequest& request, const ResolvedGoal& goal, const core::Pose2D& belief,
                                double xy_goal_tolerance_m, double yaw_goal_tolerance_rad, bool approach_flown,
                                const std::string& approach_why_not)
{
  const geometry_msgs::Point& requested = request.pose.pose.position;
  PoseGoalArrival arrival;
  arrival.snap_distance_m = goal.snap_distance_m;
  arrival.xy_error_m = std::hypot(belief.x - requested.x, belief.y - requested.y);
  // A pose goal's goal_heading_rad is its requested yaw (NaN for a zero quaternion).
  arrival.yaw_error_rad = std::isnan(goal.goal_heading_rad)
                              ? std::numeric_limits<double>::quiet_NaN()
                              : std::abs(core::wrapAngle(belief.theta - goal.goal_heading_rad));
  // The position is judged where the drone was flown to. After the approach that is the requested pose, and the
  // belief's distance to it is judged. Without one it is the state (within the tolerance, or no approach could be
  // flown): its arrival there is the controller's (within switch_radius_m by the belief), so a belief a few cm off
  // does not turn a goal within the tolerance into a failure.
  const bool xy_ok = (approach_flown ? arrival.xy_error_m : arrival.snap_distance_m) <= xy_goal_tolerance_m;
  const bool yaw_ok = std::isnan(arrival.yaw_error_rad) || arrival.yaw_error_rad <= yaw_goal_tolerance_rad;
  arrival.within_tolerance = xy_ok && yaw_ok;
  char yaw_text[48] = "no yaw requested";
  if (!std::isnan(arrival.yaw_error_rad))
  {
    std::snprintf(yaw_text, sizeof(yaw_text), "%.2f rad", arrival.yaw_error_rad);
  }
  char text[320];
  std::snprintf(text, sizeof(text),
                "%s state %d (%.2f m from the requested pose); the belief is %.2f m, %s from it "
                "(xy_goal_tolerance %.2f m, yaw_goal_tolerance %.2f rad)%s",
                approach_flown ? "flew the approach to the requested pose from" : "arrived at", goal.goal_state,
                arrival.snap_distance_m, arrival.xy_error_m, yaw_text, xy_goal_tolerance_m, yaw_goal_tolerance_rad,
                arrival.within_tolerance ? ""
                : xy_ok                  ? ": outside the yaw tolerance"
                                         : ": outside the xy tolerance");
  arrival.text = text;
  if (!approach_flown && !approach_why_not.empty() && !xy_ok)
  {
    arrival.text += " (no approach: " + approach_why_not + ")";
  }
  return arrival;
}

}  // namespace uav_mdp_nav
