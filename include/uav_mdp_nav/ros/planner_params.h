#pragma once

// Parameters of the mdp_planner node (config/mdp_planner.yaml documents each): the transition estimator's and
// the planner's, defaults from the core structs, validated by the core's validate().
#include <ros/node_handle.h>

#include "uav_mdp_nav/core/planner.h"
#include "uav_mdp_nav/core/transition_estimator.h"

namespace uav_mdp_nav
{
/// samples, margin_m, seed, threads, dt_s, time_limit_factor, adaptive, adaptive_ci_width, adaptive_batch,
/// belief_position_std_m, belief_heading_std_rad, belief_correlation_time_s, the controller gains
/// (loadControllerParams) and the motion noise (loadMotionNoiseParams), all from nh. Throws ParamError naming the
/// parameter.
core::TransitionEstimatorParams loadTransitionEstimatorParams(const ros::NodeHandle& nh);

/// time_weight from nh; A*'s heuristic speed is the controller's limit. Throws ParamError naming the parameter.
core::PlannerParams loadPlannerParams(const ros::NodeHandle& nh, double max_linear_speed_mps);

}  // namespace uav_mdp_nav
