#include "uav_mdp_nav/ros/planner_params.h"

#include <filesystem>
#include <memory>
#include <string>

#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
std::string PlannerNodeParams::validate() const
{
  return core::checkFields("mdp_planner parameter", *this)
      .require(!map_file.empty() || !map_topic.empty(),
               "'map_file' (a map_server YAML file) or 'map_topic' (a nav_msgs/OccupancyGrid topic) is required")
      .require(transitions_file.empty() || std::filesystem::is_regular_file(transitions_file),
               "'transitions_file': no file '" + transitions_file + "'")
      .error();
}

PlannerNodeParams loadPlannerNodeParams(const ros::NodeHandle& nh)
{
  return loadValidFields<PlannerNodeParams>(nh);
}

core::TransitionEstimatorParams loadTransitionEstimatorParams(const ros::NodeHandle& nh)
{
  core::TransitionEstimatorParams params;
  loadFields(nh, params);
  noteKnownParam(nh, "marker_map_file");  // read with belief_model ekf only
  if (params.belief_model == core::BeliefModel::Ekf)
  {
    params.ekf_rollout.markers =
        std::make_shared<const core::MarkerMap>(loadMarkerMapParam(nh, "marker_map_file", true));
  }
  return requireValid(nh, params);
}

core::PlannerParams loadPlannerParams(const ros::NodeHandle& nh, const core::TransitionEstimatorParams& estimator)
{
  core::PlannerParams params;
  loadFields(nh, params);
  // The estimator's controller: its speed bounds A*'s heuristic, its heading law times the turns in place.
  params.max_linear_speed_mps = estimator.controller.max_linear_speed_mps;
  params.controller = estimator.controller;
  params.control_dt_s = estimator.dt_s;
  return requireValid(nh, params);
}

}  // namespace uav_mdp_nav
