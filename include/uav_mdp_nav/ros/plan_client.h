#pragma once

// The mission executive's call of the planner's `plan` service: asked again while the planner is not ready (the
// transition estimate runs) or the service is absent, every retry_period_s for at most timeout_s (wall time); the
// reply converted to the core PlanReply and decided on by the supervisor's rule (decidePlanReply), never on text.
#include <functional>
#include <string>
#include <vector>

#include <ros/ros.h>

#include "uav_mdp_nav/Plan.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"

namespace uav_mdp_nav
{
struct PlanCall
{
  bool fly = false;          ///< the reply is OK: fly reply.plan
  bool interrupted = false;  ///< keep_waiting said stop
  core::PlanReply reply;
  core::MissionEnd end = core::MissionEnd::None;  ///< otherwise: how the mission ends ...
  std::string message;                            ///< ... and why
};

/// The plan from start_state to goal_state with algorithm, the first turn priced from start_heading_rad.
uav_mdp_nav::Plan planRequest(int start_state, int goal_state, const std::string& algorithm, double start_heading_rad);

/// The request's hop overrides (live re-planning: the supervisor's posteriors).
void setHopOverrides(const std::vector<core::HopOverride>& overrides, uav_mdp_nav::Plan* srv);

/// keep_waiting: sleeps a short poll and returns false when the mission must end (a cancel, a newer goal).
/// on_retry: told why the call is repeated (status text). Logs the plan it flies; a plan predicted below
/// min_success_probability ends the mission NoPlan (core::minSuccessRefusal).
PlanCall callPlanner(ros::ServiceClient& client, uav_mdp_nav::Plan* srv, double timeout_s, double retry_period_s,
                     double min_success_probability, const std::function<bool()>& keep_waiting,
                     const std::function<void(const std::string&)>& on_retry);

}  // namespace uav_mdp_nav
