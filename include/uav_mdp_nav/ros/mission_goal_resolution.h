#pragma once

// A mission goal as a roadmap state and a final heading: a state goal checked, a pose goal (move_base, rviz)
// checked for finite values, its frame and quaternion, then taken to the nearest state within the snap radius.
#include <memory>
#include <string>

#include <ros/node_handle.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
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

}  // namespace uav_mdp_nav
