#include "uav_mdp_nav/ros/mission_executive_params.h"

#include "uav_mdp_nav/core/common/field_check.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

std::string ExecutiveParams::validate() const
{
  PlanningAlgorithm algorithm;
  return FieldCheck("mission_executive parameter")
      .require(parsePlanningAlgorithm(default_algorithm, &algorithm),
               "'default_algorithm' must be astar, mdp_r1 or mdp_r2, got '" + default_algorithm + "'")
      .positive("update_rate_hz", update_rate_hz)
      .positive("status_rate_hz", status_rate_hz)
      .positive("startup_timeout_s", startup_timeout_s)
      .positive("plan_timeout_s", plan_timeout_s)
      .positive("plan_retry_period_s", plan_retry_period_s)
      .positive("goal_snap_radius_m", goal_snap_radius_m)
      .nonNegative("footprint_radius_m", footprint_radius_m)
      .include(supervisor.validate())
      .error();
}

ExecutiveParams loadExecutiveParams(const ros::NodeHandle& pnh)
{
  ExecutiveParams p;
  loadParam(pnh, "default_algorithm", p.default_algorithm);
  loadParam(pnh, "update_rate_hz", p.update_rate_hz);
  loadParam(pnh, "status_rate_hz", p.status_rate_hz);
  loadParam(pnh, "startup_timeout_s", p.startup_timeout_s);
  loadParam(pnh, "plan_timeout_s", p.plan_timeout_s);
  loadParam(pnh, "plan_retry_period_s", p.plan_retry_period_s);
  loadParam(pnh, "goal_snap_radius_m", p.goal_snap_radius_m);
  loadParam(pnh, "footprint_radius_m", p.footprint_radius_m);
  loadParam(pnh, "map_file", p.map_file);
  loadParam(pnh, "collision_topic", p.collision_topic);
  loadParam(pnh, "map_frame", p.map_frame);
  loadFields(pnh, p.supervisor);  // the declared supervision settings (core/mission/mission_supervisor.h)
  return requireValid(pnh, p);
}

}  // namespace uav_mdp_nav
