#pragma once

// mission_executive's parameters (config/mission_executive.yaml documents each key with its unit and default).
#include <string>

#include <ros/node_handle.h>

#include "uav_mdp_nav/core/mission/mission_supervisor.h"

namespace uav_mdp_nav
{
/// The executive's settings (config/mission_executive.yaml documents each): its ROS I/O here, the supervision
/// rules in `supervisor` (core MissionSupervisorParams, its declared fields loaded from the same flat keys).
struct ExecutiveParams
{
  std::string default_algorithm = "mdp_r1";
  double update_rate_hz = 10.0;
  double status_rate_hz = 5.0;
  double startup_timeout_s = 120.0;  // wall time
  double plan_timeout_s = 600.0;     // wall time
  double plan_retry_period_s = 2.0;  // wall time
  double goal_snap_radius_m = 1.0;
  double footprint_radius_m = 0.0;  // 0: the roadmap message's
  std::string map_file;
  std::string collision_topic = "ground_truth/collision";
  std::string map_frame = "map";
  core::MissionSupervisorParams supervisor;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// Loads every key of config/mission_executive.yaml that is set (the node's own by hand, the supervisor's declared
/// fields through loadFields) and validates; throws ParamError naming the key.
ExecutiveParams loadExecutiveParams(const ros::NodeHandle& pnh);

}  // namespace uav_mdp_nav
