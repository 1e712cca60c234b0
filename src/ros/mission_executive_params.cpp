#include "uav_mdp_nav/ros/mission_executive_params.h"

#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

std::string ExecutiveParams::validate() const
{
  PlanningAlgorithm algorithm;
  return checkFields("mission_executive parameter", *this)
      .require(parsePlanningAlgorithm(default_algorithm, &algorithm),
               "'default_algorithm' must be astar, mdp_r1 or mdp_r2, got '" + default_algorithm + "'")
      .error();
}

ExecutiveParams loadExecutiveParams(const ros::NodeHandle& pnh)
{
  return loadValidFields<ExecutiveParams>(pnh);
}

}  // namespace uav_mdp_nav
