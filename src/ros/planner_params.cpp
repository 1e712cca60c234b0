#include "uav_mdp_nav/ros/planner_params.h"

#include <string>

#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
core::TransitionEstimatorParams loadTransitionEstimatorParams(const ros::NodeHandle& nh)
{
  core::TransitionEstimatorParams params;
  int seed = static_cast<int>(params.seed);
  loadParam(nh, "samples", params.samples);
  loadParam(nh, "margin_m", params.margin_m);
  loadParam(nh, "seed", seed);
  loadParam(nh, "threads", params.threads);
  loadParam(nh, "dt_s", params.dt_s);
  loadParam(nh, "time_limit_factor", params.time_limit_factor);
  loadParam(nh, "adaptive", params.adaptive);
  loadParam(nh, "adaptive_ci_width", params.adaptive_ci_width);
  loadParam(nh, "adaptive_batch", params.adaptive_batch);
  loadParam(nh, "belief_position_std_m", params.estimation_error.position_std_m);
  loadParam(nh, "belief_heading_std_rad", params.estimation_error.heading_std_rad);
  loadParam(nh, "belief_correlation_time_s", params.estimation_error.correlation_time_s);
  if (seed < 0)
  {
    throw ParamError("parameter '" + nh.resolveName("seed") + "' must be >= 0, got " + std::to_string(seed));
  }
  params.seed = static_cast<std::uint64_t>(seed);
  params.controller = loadControllerParams(nh);
  params.noise = loadMotionNoiseParams(nh);
  return requireValid(nh, params);
}

core::PlannerParams loadPlannerParams(const ros::NodeHandle& nh, double max_linear_speed_mps)
{
  core::PlannerParams params;
  loadParam(nh, "time_weight", params.time_weight);
  params.max_linear_speed_mps = max_linear_speed_mps;
  return requireValid(nh, params);
}

}  // namespace uav_mdp_nav
