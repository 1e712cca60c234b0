#include "uav_mdp_nav/ros/planner_params.h"

#include <memory>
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
  std::string belief_model = core::toString(params.belief_model);
  loadParam(nh, "belief_model", belief_model);
  if (!core::parseBeliefModel(belief_model, &params.belief_model))
  {
    throw ParamError("parameter '" + nh.resolveName("belief_model") +
                     "' must be 'gauss_markov', 'exact' or 'ekf', got '" + belief_model + "'");
  }
  if (params.belief_model == core::BeliefModel::Ekf)
  {
    params.ekf_rollout = loadEkfRolloutParams(nh);
  }
  return requireValid(nh, params);
}

core::EkfRolloutParams loadEkfRolloutParams(const ros::NodeHandle& nh)
{
  core::EkfRolloutParams params;
  params.markers = std::make_shared<const core::MarkerMap>(loadMarkerMapParam(nh, "marker_map_file", true));
  loadParam(nh, "ekf_walls_hide_markers", params.walls_hide_markers);
  params.camera_rate_hz = loadPositiveParam(nh, "ekf_camera_rate_hz", params.camera_rate_hz);
  params.odometry_rate_hz = loadPositiveParam(nh, "ekf_odometry_rate_hz", params.odometry_rate_hz);
  loadParam(nh, "ekf_reading_noise_linear_mps", params.reading_noise_linear_mps);
  loadParam(nh, "ekf_reading_noise_angular_radps", params.reading_noise_angular_radps);
  params.initial_position_std_m = loadPositiveParam(nh, "ekf_initial_position_std_m", params.initial_position_std_m);
  params.initial_heading_std_rad = loadPositiveParam(nh, "ekf_initial_heading_std_rad", params.initial_heading_std_rad);
  loadParam(nh, "ekf_warmup_s", params.warmup_s);
  loadParam(nh, "ekf_start_offset_position_std_m", params.start_offset_position_std_m);
  loadParam(nh, "ekf_start_offset_heading_std_rad", params.start_offset_heading_std_rad);
  std::string hop_start = core::toString(params.hop_start);
  loadParam(nh, "ekf_hop_start", hop_start);
  if (!core::parseHopStartMode(hop_start, &params.hop_start))
  {
    throw ParamError("parameter '" + nh.resolveName("ekf_hop_start") + "' must be 'fixed' or 'measured', got '" +
                     hop_start + "'");
  }
  core::HopStartPilotParams& pilot = params.hop_start_pilot;
  loadParam(nh, "ekf_hop_start_pilot_hops", pilot.max_hops);
  loadParam(nh, "ekf_hop_start_pilot_rollouts", pilot.rollouts_per_hop);
  loadParam(nh, "ekf_hop_start_pilot_rounds", pilot.max_rounds);
  core::MotionNoiseParams& q = params.filter.ekf.motion_noise;
  loadParam(nh, "ekf_eta_v", q.eta_v);
  loadParam(nh, "ekf_eta_w", q.eta_w);
  loadParam(nh, "ekf_sigma_v", q.sigma_v);
  loadParam(nh, "ekf_sigma_w", q.sigma_w);
  loadParam(nh, "ekf_gate_chi2", params.filter.ekf.gate_chi2);
  params.observations.noise = loadObservationNoiseParams(nh);
  loadParam(nh, "ekf_max_range_m", params.observations.max_range_m);
  loadParam(nh, "ekf_half_fov_rad", params.observations.half_fov_rad);
  loadParam(nh, "ekf_max_incidence_rad", params.observations.max_incidence_rad);
  return requireValid(nh, params);
}

core::PlannerParams loadPlannerParams(const ros::NodeHandle& nh, const core::TransitionEstimatorParams& estimator)
{
  core::PlannerParams params;
  loadParam(nh, "time_weight", params.time_weight);
  loadParam(nh, "price_turns", params.price_turns);
  // The estimator's controller: its speed bounds A*'s heuristic, its heading law times the turns in place.
  params.max_linear_speed_mps = estimator.controller.max_linear_speed_mps;
  params.controller = estimator.controller;
  params.control_dt_s = estimator.dt_s;
  return requireValid(nh, params);
}

}  // namespace uav_mdp_nav
