#pragma once

// ekf_localization's own settings, declared once (docs/parameters.md; config/ekf_localization.yaml holds each key):
// the prediction input, the initial belief, rates, frames and tfs. The filter's are TimedEkfParams; the marker map
// and the start state are read by their loaders (ros/param_loading.h). ROS-free, so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/ros/camera_mount_params.h"

namespace uav_mdp_nav
{
struct EkfNodeParams
{
  std::string prediction_source = "odom";
  double initial_x = 0.0;
  double initial_y = 0.0;
  double initial_theta = 0.0;
  double initial_sigma_x_m = 0.1;
  double initial_sigma_y_m = 0.1;
  double initial_sigma_theta_rad = 0.1;
  double publish_rate_hz = 20.0;
  double max_prediction_only_s = 5.0;
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  bool publish_map_odom_tf = true;
  double transform_tolerance_s = 0.1;
  double transform_timeout_s = 0.1;
  CameraMountParams camera_mount;
  double min_prediction_rate_hz = 2.0;
  double position_std_warn_m = 0.3;
  double position_std_error_m = 0.5;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const
  {
    return core::checkFields("ekf_localization parameter", *this)
        .require(prediction_source == "odom" || prediction_source == "cmd_vel",
                 "'prediction_source' must be 'odom' or 'cmd_vel', got '" + prediction_source + "'")
        .require(position_std_warn_m <= position_std_error_m,
                 "'position_std_warn_m' must be <= 'position_std_error_m', got " + std::to_string(position_std_warn_m) +
                     " > " + std::to_string(position_std_error_m))
        .error();
  }
};

template <typename Visitor>
void visitFields(EkfNodeParams& p, Visitor& v)
{
  using core::param;
  v.field(param("prediction_source", "",
                "`odom` (the twist of the velocity readings, each over the period it averages, then held) or "
                "`cmd_vel` (the command, held from its receipt)"),
          p.prediction_source);
  v.field(param("initial_x", "m", "initial belief x in `map_frame`"), p.initial_x);
  v.field(param("initial_y", "m", "initial belief y"), p.initial_y);
  v.field(param("initial_theta", "rad", "initial belief heading"), p.initial_theta);
  v.field(param("initial_sigma_x_m", "m", "initial std of x").positive(), p.initial_sigma_x_m);
  v.field(param("initial_sigma_y_m", "m", "initial std of y").positive(), p.initial_sigma_y_m);
  v.field(param("initial_sigma_theta_rad", "rad", "initial std of the heading").positive(), p.initial_sigma_theta_rad);
  v.field(param("publish_rate_hz", "Hz", "rate of `belief` and of the map -> odom tf").positive(), p.publish_rate_hz);
  v.field(param("max_prediction_only_s", "s",
                "warn when no marker correction was accepted for this long (the covariance only grows meanwhile)")
              .positive(),
          p.max_prediction_only_s);
  v.field(param("map_frame", "", "REP-105 map frame"), p.map_frame);
  v.field(param("odom_frame", "", "REP-105 odom frame"), p.odom_frame);
  v.field(param("base_frame", "", "the drone's body frame"), p.base_frame);
  v.field(param("publish_map_odom_tf", "",
                "publish `map_frame` -> `odom_frame` at `publish_rate_hz` (needs odom messages; `odom_frame` -> "
                "`base_frame` is the odometry source's)"),
          p.publish_map_odom_tf);
  v.field(param("transform_tolerance_s", "s",
                "`map_frame` -> `odom_frame` is stamped this far ahead of now (amcl's transform_tolerance), so that "
                "lookups at the current time find it between publications")
              .nonNegative(),
          p.transform_tolerance_s);
  v.field(param("transform_timeout_s", "s",
                "wait up to this long for the tf bringing an `initialpose` in another frame into `map_frame`; "
                "rejected with the frames named when it is missing")
              .nonNegative(),
          p.transform_timeout_s);
  v.group("", p.camera_mount);
  v.field(param("min_prediction_rate_hz", "Hz",
                "`/diagnostics`: the prediction input (`odom` or `cmd_vel`) below this rate is WARN, none for 5 s "
                "ERROR")
              .positive(),
          p.min_prediction_rate_hz);
  v.field(param("position_std_warn_m", "m",
                "`/diagnostics`: a belief position std (sqrt of the larger eigenvalue of its x-y covariance) above "
                "this is WARN")
              .positive(),
          p.position_std_warn_m);
  v.field(param("position_std_error_m", "m", "... above this ERROR (the executive holds the drone at its own limit)")
              .positive(),
          p.position_std_error_m);
}

}  // namespace uav_mdp_nav
