#pragma once

// A mission goal as a roadmap state and a final heading: a state goal checked, a pose goal (move_base, rviz)
// checked for finite values, its frame and quaternion, then taken to the nearest state within the snap radius.
#include <memory>
#include <string>

#include <ros/node_handle.h>

#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/goal_approach.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/ros/mission_goal_inbox.h"

namespace uav_mdp_nav
{
struct ResolvedGoal
{
  int goal_state = -1;
  double goal_heading_rad = 0.0;  ///< NaN: keep the heading of the last hop
  double snap_distance_m = 0.0;   ///< a pose goal's distance to its state
  std::string error;              ///< non-empty: INVALID_GOAL, and why
};

/// The map a pose goal is checked on (map_file; empty: none, null). Throws ParamError naming the parameter.
std::unique_ptr<core::OccupancyMap> loadGoalCheckMap(const ros::NodeHandle& pnh, const std::string& map_file);

/// checker: with a map, a pose goal where the footprint collides is rejected (null: no check). Logs where a pose
/// goal was taken.
ResolvedGoal resolveMissionGoal(const MissionRequest& request, const core::Roadmap& roadmap,
                                const core::FclCollisionChecker* checker, const std::string& map_frame,
                                double goal_snap_radius_m);

/// A pose goal's final approach from its state to the requested position (core::planGoalApproach; a state goal:
/// none). Logs whether it is flown and why not.
core::GoalApproach goalApproach(const MissionRequest& request, const ResolvedGoal& goal, const core::Roadmap& roadmap,
                                const core::FootprintChecker* checker, double xy_goal_tolerance_m);

/// Where a pose goal's mission ended against the requested pose: its state's distance, the belief's distance and
/// heading error.
struct PoseGoalArrival
{
  double snap_distance_m = 0.0;  ///< the goal state's distance to the requested position
  double xy_error_m = 0.0;       ///< the belief's
  double yaw_error_rad = 0.0;    ///< |wrapped| belief heading minus the requested yaw; NaN: no yaw requested
  /// the judged position (after an approach the belief's xy_error_m, else the state's snap_distance_m) <= xy
  /// tolerance and (no yaw or yaw_error_rad <= yaw tolerance)
  bool within_tolerance = true;
  std::string text;  ///< "arrived at state 6, 0.14 m from the requested pose; ..."
};

/// A pose goal arrived at `goal.goal_state`: how far the state and the belief are from `request.pose`, against the
/// tolerances (m, rad): the belief's heading against the yaw one; the position against the xy one is the belief's
/// after an approach flown to the request (approach_flown), otherwise the state's (the drone was flown to it;
/// `approach_why_not`, when given, says why no approach was flown).
PoseGoalArrival poseGoalArrival(const MissionRequest& request, const ResolvedGoal& goal, const core::Pose2D& belief,
                                double xy_goal_tolerance_m, double yaw_goal_tolerance_rad, bool approach_flown = false,
                                const std::string& approach_why_not = "");

}  // namespace uav_mdp_nav
