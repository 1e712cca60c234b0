#pragma once

// bebop_adapter's own settings, declared once (docs/parameters.md; config/bebop_adapter.yaml holds each key): the
// command stream and its teleop override, take-off and landing (low battery, mission end), the statistics line and
// the odometry's frames. The command scaling's and the odometry's are core BebopCommandScalingParams and
// BebopOdometryParams. ROS-free, so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"

namespace uav_mdp_nav
{
struct BebopAdapterParams
{
  double command_rate_hz = 20.0;   // wall time
  double cmd_vel_timeout_s = 0.5;  // wall time
  bool auto_takeoff = false;
  double takeoff_wait_s = 10.0;
  bool land_on_shutdown = true;
  double stats_period_s = 30.0;  // wall time
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  bool publish_odom_tf = true;
  double min_cmd_vel_rate_hz = 5.0;
  double min_bebop_odom_rate_hz = 2.0;
  double land_battery_percent = 20.0;
  double teleop_timeout_s = 0.5;  // wall time
  bool land_at_mission_end = false;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const { return core::checkFields("bebop_adapter parameter", *this).error(); }
};

template <typename Visitor>
void visitFields(BebopAdapterParams& p, Visitor& v)
{
  using core::param;
  v.field(param("command_rate_hz", "Hz",
                "rate of `bebop/cmd_vel` (wall time); above 5 Hz because of the driver's 0.2 s timeout")
              .positive(),
          p.command_rate_hz);
  v.field(param("cmd_vel_timeout_s", "s",
                "a `cmd_vel` older than this (wall time), none yet, or one with a NaN/inf field is replaced by the "
                "zero command")
              .positive(),
          p.cmd_vel_timeout_s);
  v.field(param("auto_takeoff", "", "send `bebop/takeoff` once the driver subscribes to it"), p.auto_takeoff);
  v.field(param("takeoff_wait_s", "s", "`auto_takeoff` only within this long of the start, else never").positive(),
          p.takeoff_wait_s);
  v.field(
      param("land_on_shutdown", "", "on Ctrl-C send the zero command, then `bebop/land`; false: only the zero command"),
      p.land_on_shutdown);
  v.field(param("stats_period_s", "s", "period of the statistics line (wall time)").positive(), p.stats_period_s);
  v.field(param("odom_frame", "", "frame_id of our `odom` (REP-105)"), p.odom_frame);
  v.field(param("base_frame", "", "child_frame_id of our `odom`"), p.base_frame);
  v.field(param("publish_odom_tf", "",
                "publish `odom_frame` -> `base_frame` from each `odom` message, at its stamp (start the driver with "
                "its own `publish_odom_tf` false)"),
          p.publish_odom_tf);
  v.field(param("min_cmd_vel_rate_hz", "Hz", "`/diagnostics`: `cmd_vel` below this rate is WARN, none for 5 s ERROR")
              .positive(),
          p.min_cmd_vel_rate_hz);
  v.field(param("min_bebop_odom_rate_hz", "Hz",
                "`/diagnostics`: `bebop/odom` below this rate is WARN (the driver's is about 5 Hz), none for 5 s "
                "ERROR")
              .positive(),
          p.min_bebop_odom_rate_hz);
  v.field(param("land_battery_percent", "%",
                "send `bebop/land` once when the driver's battery report is at or below this (0: only when empty)")
              .inRange(0.0, 100.0),
          p.land_battery_percent);
  v.field(param("teleop_timeout_s", "s",
                "a `teleop/cmd_vel` younger than this (wall time) is sent instead of `cmd_vel`; then `cmd_vel` again")
              .positive(),
          p.teleop_timeout_s);
  v.field(param("land_at_mission_end", "",
                "send `bebop/land` when `mission/status` turns from a flight to SUCCEEDED or ABORTED"),
          p.land_at_mission_end);
}

}  // namespace uav_mdp_nav
