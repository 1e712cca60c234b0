#pragma once

// The mission executive's reports: mission/status (uav_mdp_nav/MissionStatus, on a wall timer so it goes out before
// sim time starts too) and the navigate feedback of the running mission's progress.
#include <cstdint>
#include <mutex>
#include <string>

#include <ros/ros.h>

#include "uav_mdp_nav/MissionStatus.h"
#include "uav_mdp_nav/NavigateToStateAction.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/ros/mission_goal_inbox.h"

namespace uav_mdp_nav
{
class MissionReporter
{
public:
  /// Advertises mission/status on nh and publishes it at status_rate_hz (wall time).
  MissionReporter(ros::NodeHandle nh, const std::string& map_frame, double status_rate_hz);

  /// A new mission: the status is reset (phase PLANNING, nothing known yet).
  void begin(const std::string& algorithm, const std::string& message);
  void setPhase(std::uint8_t phase, const std::string& message);
  void setGoal(int goal_state, double x, double y, double heading_rad);
  /// The running mission's progress: the status, and the feedback to send to its client (predicted success and
  /// time left from the plan's per-state values; 0 s left in the final alignment).
  NavigateToStateFeedback progress(const core::FollowerOutput& out, const core::PlanReply& plan,
                                   std::uint32_t reattachments, const std::string& message);
  /// Logs a supervisor step's event or command (a hop, a re-attachment, a hold and its reset, a resumption); a hold
  /// also becomes the status (phase HOLDING and why).
  void logStep(const core::SupervisorStep& step, const core::FollowerOutput& out, const core::PlanReply& plan,
               std::uint32_t reattachments, const core::MissionSupervisorParams& params);
  /// The mission ended so: the status's outcome and phase (SUCCEEDED, CANCELED or ABORTED), the log line; returns
  /// the result's text, e.g. "COLLISION (104): why".
  std::string finished(const MissionEnding& ending, const NavigateToStateResult& result);
  /// The status as last set (for /diagnostics).
  uav_mdp_nav::MissionStatus current();

private:
  void publish();

  std::string map_frame_;
  ros::Publisher status_pub_;
  ros::WallTimer timer_;
  std::mutex mutex_;  // guards status_ and mission_start_ (the timer reads them)
  uav_mdp_nav::MissionStatus status_;
  ros::Time mission_start_;
};

}  // namespace uav_mdp_nav
