#pragma once

// The drone-side link check of two-host flight (docs/two_hosts.md): the ground station's executive sends a
// heartbeat; velocity commands pass to the drone only while the latest one arrived less than a timeout ago, by the
// drone host's own clock. Otherwise the drone hovers (zero velocity) until heartbeats return.
#include <optional>
#include <string>

namespace uav_mdp_nav
{
namespace core
{
struct HeartbeatVerdict
{
  bool pass = false;   ///< forward velocity commands; false: send zero velocity
  bool ever = false;   ///< a heartbeat has arrived at some time (false: still waiting for the first)
  double age_s = 0.0;  ///< now minus the latest arrival (0 when none arrived)
  std::string reason;  ///< why the drone is held, empty when pass
};

/// Pass or hold, from the arrival time of the latest heartbeat (none yet: nullopt) and now, both on the watchdog's
/// clock (s). Holds when no heartbeat has arrived, when the latest is older than timeout_s, and when now is before
/// it (the clock went back: a restarted simulation).
HeartbeatVerdict judgeHeartbeat(std::optional<double> last_arrival_s, double now_s, double timeout_s);

}  // namespace core
}  // namespace uav_mdp_nav
