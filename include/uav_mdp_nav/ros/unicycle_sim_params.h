#pragma once

// unicycle_sim's own settings, declared once (docs/parameters.md; config/unicycle_sim.yaml holds each key): rates,
// frames, the loop report and the collision truth's map. The simulator's are SimulatorParams, the camera's
// SimCamera::Settings; the marker map and the start state are read by their loaders (ros/param_loading.h).
// ROS-free, so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/ros/camera_mount_params.h"

namespace uav_mdp_nav
{
struct SimNodeParams
{
  double sim_rate_hz = 100.0;
  double odom_rate_hz = 4.0;
  double ground_truth_rate_hz = 50.0;
  double real_time_factor = 1.0;
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string ground_truth_frame = "base_link_ground_truth";
  bool publish_ground_truth_tf = true;
  bool publish_odom_tf = true;
  CameraMountParams camera_mount;
  double report_period_s = 30.0;  // wall time
  std::string map_file;
  double footprint_radius_m = 0.25;
  bool obstacles_hold_back = false;  // true: an obstacle stops the drone instead of crashing it
  double min_cmd_vel_rate_hz = 5.0;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const { return core::checkFields("unicycle_sim parameter", *this).error(); }
};

template <typename Visitor>
void visitFields(SimNodeParams& p, Visitor& v)
{
  using core::param;
  v.field(
      param("sim_rate_hz", "Hz", "integration rate of eq. 3; with `use_sim_time` also the `/clock` rate").positive(),
      p.sim_rate_hz);
  v.field(param("odom_rate_hz", "Hz", "rate of the velocity readings on `odom` (the Bebop's optical flow)").positive(),
          p.odom_rate_hz);
  v.field(param("ground_truth_rate_hz", "Hz", "rate of `ground_truth/odom` and its tf").positive(),
          p.ground_truth_rate_hz);
  v.field(param("real_time_factor", "", "sim time runs this many times faster than wall time; only with `use_sim_time`")
              .positive(),
          p.real_time_factor);
  v.field(param("map_frame", "", "REP-105 map frame (ground truth, observations' map)"), p.map_frame);
  v.field(param("odom_frame", "", "frame of the dead-reckoned `odom` pose"), p.odom_frame);
  v.field(param("base_frame", "", "child frame of `odom`"), p.base_frame);
  v.field(param("ground_truth_frame", "",
                "tf child frame of the ground truth (kept apart from `base_link`, the localizer's)"),
          p.ground_truth_frame);
  v.field(param("publish_ground_truth_tf", "", "publish `map_frame` -> `ground_truth_frame`"),
          p.publish_ground_truth_tf);
  v.field(param("publish_odom_tf", "",
                "publish `odom_frame` -> `base_frame` from each `odom` message, at its stamp (REP-105: the odometry "
                "source's transform)"),
          p.publish_odom_tf);
  v.group("", p.camera_mount);
  v.field(param("report_period_s", "s", "period of the loop report (wall time)").positive(), p.report_period_s);
  v.field(param("map_file", "",
                "map_server YAML: its walls hide markers, and it enables `ground_truth/collision`; empty: neither"),
          p.map_file);
  v.field(param("footprint_radius_m", "m", "disc radius of the collision truth").positive(), p.footprint_radius_m);
  v.field(param("obstacles_hold_back", "",
                "with `map_file`: a step that would push the footprint into an obstacle is held at its last free pose "
                "(the drone still turns; no crash, no `ground_truth/collision`), as the core's mission simulation "
                "with `obstacles_hold_back` flies; false: the first touch is a crash"),
          p.obstacles_hold_back);
  v.field(param("min_cmd_vel_rate_hz", "Hz",
                "`/diagnostics`: `cmd_vel` below this rate is WARN, none for 5 s ERROR (sim time with `use_sim_time`)")
              .positive(),
          p.min_cmd_vel_rate_hz);
}

}  // namespace uav_mdp_nav
