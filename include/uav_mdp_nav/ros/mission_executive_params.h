#pragma once

// mission_executive's parameters, declared once (docs/parameters.md; config/mission_executive.yaml holds each key).
// ROS-free but for the loader's declaration, so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"

namespace ros
{
class NodeHandle;
}

namespace uav_mdp_nav
{
/// The executive's settings: its ROS I/O here, the supervision rules in `supervisor` (core MissionSupervisorParams,
/// declared under the same flat keys).
struct ExecutiveParams
{
  std::string default_algorithm = "mdp_r1";
  double update_rate_hz = 10.0;
  double status_rate_hz = 5.0;
  double heartbeat_rate_hz = 10.0;
  double startup_timeout_s = 120.0;  // wall time
  double plan_timeout_s = 600.0;     // wall time
  double plan_retry_period_s = 2.0;  // wall time
  double goal_snap_radius_m = 1.0;
  double xy_goal_tolerance_m = 0.2;     // move_base's xy_goal_tolerance
  double yaw_goal_tolerance_rad = 0.1;  // move_base's yaw_goal_tolerance
  std::string map_file;
  double footprint_radius_m = 0.0;  // 0: the roadmap message's
  std::string collision_topic = "ground_truth/collision";
  std::string flight_phase_topic;  // empty: no take-off to wait for
  std::string map_frame = "map";
  double goal_transform_timeout_s = 0.5;
  double min_belief_rate_hz = 5.0;
  core::MissionSupervisorParams supervisor;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

template <typename Visitor>
void visitFields(ExecutiveParams& p, Visitor& v)
{
  using core::param;
  v.field(param("default_algorithm", "",
                "algorithm of a goal whose `algorithm` is empty, and of `move_base` / `move_base_simple` goals: "
                "`astar`, `mdp_r1` or `mdp_r2`")
              .reconfigurable(),
          p.default_algorithm);
  v.field(
      param("update_rate_hz", "Hz", "rate of the follow loop and of feedback (sim time)").positive().reconfigurable(),
      p.update_rate_hz);
  v.field(param("status_rate_hz", "Hz", "rate of `mission/status` (wall time, so it runs before sim time starts)")
              .positive(),
          p.status_rate_hz);
  v.field(param("heartbeat_rate_hz", "Hz",
                "rate of `heartbeat` (node time): the drone side's `cmd_vel_watchdog` holds the drone when it stops")
              .positive()
              .reconfigurable(),
          p.heartbeat_rate_hz);
  v.field(param("startup_timeout_s", "s",
                "wall time to wait for the roadmap, a fresh certain belief and the controller before NOT_READY")
              .positive()
              .reconfigurable(),
          p.startup_timeout_s);
  v.field(param("plan_timeout_s", "s", "wall time to keep retrying the plan service before NOT_READY")
              .positive()
              .reconfigurable(),
          p.plan_timeout_s);
  v.field(param("plan_retry_period_s", "s", "wall time between plan retries").positive().reconfigurable(),
          p.plan_retry_period_s);
  v.field(param("goal_snap_radius_m", "m", "a pose goal is taken to the nearest state within this, else INVALID_GOAL")
              .positive()
              .reconfigurable(),
          p.goal_snap_radius_m);
  v.field(param("xy_goal_tolerance_m", "m",
                "a pose goal farther than this from its state flies a final approach to it (when free); it SUCCEEDS "
                "when the belief ends this close to the requested position (without an approach: the state), else "
                "OUTSIDE_GOAL_TOLERANCE (move_base's `xy_goal_tolerance`)")
              .positive()
              .reconfigurable(),
          p.xy_goal_tolerance_m);
  v.field(param("yaw_goal_tolerance_rad", "rad",
                "... and the belief's heading at arrival this close to the requested yaw (a zero quaternion: not "
                "checked; move_base's `yaw_goal_tolerance`)")
              .positive()
              .reconfigurable(),
          p.yaw_goal_tolerance_rad);
  v.field(param("map_file", "",
                "map_server YAML: a pose goal where the footprint collides is INVALID_GOAL, a final approach whose "
                "segment collides is not flown; empty: no check, no approach"),
          p.map_file);
  v.field(param("footprint_radius_m", "m", "footprint for those checks; 0 = the roadmap message's").nonNegative(),
          p.footprint_radius_m);
  v.field(
      param("collision_topic", "", "`std_msgs/Bool` topic reporting a collision; empty: not subscribed (a real drone)"),
      p.collision_topic);
  v.field(param("flight_phase_topic", "",
                "`std_msgs/String` topic of the drone's flight phase (`bebop_adapter`'s `bebop/flight_phase`): a "
                "mission waits, within `startup_timeout_s`, until it says `airborne`; empty: no wait (the simulator)"),
          p.flight_phase_topic);
  v.field(param("map_frame", "", "frame of beliefs, goals and targets"), p.map_frame);
  v.field(param("goal_transform_timeout_s", "s",
                "a pose goal in another frame is brought into `map_frame` through tf at its stamp (the latest "
                "transform when unstamped), waiting up to this long (sim time); missing: INVALID_GOAL naming the "
                "frames")
              .nonNegative()
              .reconfigurable(),
          p.goal_transform_timeout_s);
  v.field(param("min_belief_rate_hz", "Hz",
                "`/diagnostics`: `belief` below this rate is WARN, none for 5 s ERROR (sim time in simulation)")
              .positive(),
          p.min_belief_rate_hz);
  v.group("", p.supervisor);  // the supervision settings under the same flat keys
}

/// Every declared key that is set overrides its default, then validate(); throws ParamError naming the key.
ExecutiveParams loadExecutiveParams(const ros::NodeHandle& pnh);

}  // namespace uav_mdp_nav
