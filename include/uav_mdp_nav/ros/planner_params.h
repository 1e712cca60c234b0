#pragma once

// Parameters of the mdp_planner node (config/mdp_planner.yaml documents each): the transition estimator's and
// the planner's, defaults from the core structs, validated by the core's validate().
#include <ros/node_handle.h>

#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
/// Every field declared by visitFields(TransitionEstimatorParams&) from nh: Algorithm 1's settings, the motion
/// noise, the belief_* error model, belief_model, the controller under controller/ (the switching_controller's
/// keys), with belief_model ekf the EKF rollouts' ekf_* keys, the filter's under ekf/ (the ekf_localization's) and
/// eq. 6's noise under detector/ (the aruco_detector's), and the marker map of marker_map_file (required then).
/// Throws ParamError naming the parameter.
core::TransitionEstimatorParams loadTransitionEstimatorParams(const ros::NodeHandle& nh);

/// time_weight and price_turns from nh; the estimator's controller bounds A*'s heuristic and times the turns in
/// place. Throws ParamError naming the parameter.
core::PlannerParams loadPlannerParams(const ros::NodeHandle& nh, const core::TransitionEstimatorParams& estimator);

}  // namespace uav_mdp_nav
