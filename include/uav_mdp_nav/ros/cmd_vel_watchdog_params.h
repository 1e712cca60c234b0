#pragma once

// cmd_vel_watchdog's settings, declared once (docs/parameters.md; config/cmd_vel_watchdog.yaml holds each key).
// ROS-free, so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"

namespace uav_mdp_nav
{
struct CmdVelWatchdogParams
{
  double heartbeat_timeout_s = 0.5;
  double stop_rate_hz = 20.0;
  double min_heartbeat_rate_hz = 2.0;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const { return core::checkFields("cmd_vel_watchdog parameter", *this).error(); }
};

template <typename Visitor>
void visitFields(CmdVelWatchdogParams& p, Visitor& v)
{
  using core::param;
  v.field(param("heartbeat_timeout_s", "s",
                "a heartbeat older than this (by its arrival, on this node's clock) holds the drone: zero `cmd_vel`")
              .positive()
              .reconfigurable(),
          p.heartbeat_timeout_s);
  v.field(param("stop_rate_hz", "Hz", "rate of the zero `cmd_vel` while the drone is held").positive().reconfigurable(),
          p.stop_rate_hz);
  v.field(param("min_heartbeat_rate_hz", "Hz",
                "`/diagnostics`: `heartbeat` below this rate is WARN, none for 5 s ERROR (the node's time)")
              .positive(),
          p.min_heartbeat_rate_hz);
}

}  // namespace uav_mdp_nav
