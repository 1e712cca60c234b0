#include "uav_mdp_nav/ros/plan_client.h"

#include "uav_mdp_nav/ros/plan_conversions.h"

namespace uav_mdp_nav
{
uav_mdp_nav::Plan planRequest(int start_state, int goal_state, const std::string& algorithm, double start_heading_rad)
{
  uav_mdp_nav::Plan srv;
  srv.request.start_state = start_state;
  srv.request.goal_state = goal_state;
  srv.request.algorithm = algorithm;
  srv.request.use_start_heading = true;  // the first turn in place is priced from where the drone faces
  srv.request.start_heading_rad = start_heading_rad;
  return srv;
}

void setHopOverrides(const std::vector<core::HopOverride>& overrides, uav_mdp_nav::Plan* srv)
{
  srv->request.override_from.clear();
  srv->request.override_to.clear();
  srv->request.override_p.clear();
  for (const core::HopOverride& hop : overrides)
  {
    srv->request.override_from.push_back(hop.from);
    srv->request.override_to.push_back(hop.to);
    srv->request.override_p.push_back(hop.probability);
  }
}

PlanCall callPlanner(ros::ServiceClient& client, uav_mdp_nav::Plan* srv, double timeout_s, double retry_period_s,
                     double min_success_probability, const std::function<bool()>& keep_waiting,
                     const std::function<void(const std::string&)>& on_retry)
{
  PlanCall call;
  const ros::WallTime start = ros::WallTime::now();
  std::string last_problem;
  while (true)
  {
    if (client.exists() && client.call(*srv))
    {
      call.reply = fromMsg(srv->response);
      const core::PlanReplyDecision decision = core::decidePlanReply(call.reply.status);
      const std::string refusal =
          decision.fly ? core::minSuccessRefusal(call.reply.predicted_success_probability, min_success_probability)
                       : "";
      if (decision.fly && refusal.empty())
      {
        ROS_INFO(
            "mission_executive: %s plan of %zu states: predicted success %.3f in %.1f s (nominal %.1f s + %.1f s "
            "of turns)",
            srv->request.algorithm.c_str(), call.reply.path.size(), call.reply.predicted_success_probability,
            call.reply.predicted_time_s, call.reply.path_nominal_time_s, call.reply.path_turn_time_s);
        call.fly = true;
        return call;
      }
      if (decision.fly)
      {
        call.end = core::MissionEnd::NoPlan;
        call.message = "mission_executive: " + refusal;
        return call;
      }
      if (!decision.retry)
      {
        call.end = decision.end;
        call.message = "planner: " + call.reply.message;
        return call;
      }
      last_problem = "planner: " + call.reply.message;
    }
    else
    {
      // A planner that died mid-call (respawned by navigation.launch) is asked again once it is back.
      last_problem = "mdp_planner: the " + client.getService() + " service is not available";
    }
    const double waited_s = (ros::WallTime::now() - start).toSec();
    if (waited_s > timeout_s)
    {
      call.end = core::MissionEnd::NotReady;
      call.message = last_problem + " after plan_timeout_s (" + std::to_string(timeout_s) + " s)";
      return call;
    }
    ROS_INFO("mission_executive: %s; retrying (%.0f of %.0f s)", last_problem.c_str(), waited_s, timeout_s);
    on_retry(last_problem);
    const ros::WallTime retry = ros::WallTime::now() + ros::WallDuration(retry_period_s);
    while (ros::WallTime::now() < retry)
    {
      if (!keep_waiting())
      {
        call.interrupted = true;
        return call;
      }
    }
  }
}

}  // namespace uav_mdp_nav
