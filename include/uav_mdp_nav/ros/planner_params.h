#pragma once

// Parameters of the mdp_planner node (config/mdp_planner.yaml documents each): its own settings, declared here, and
// the transition estimator's and the planner's, defaults from the core structs, validated by the core's validate().
// ROS-free but for the loaders' declarations, so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/ros/camera_mount_params.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/planning/planner.h"

namespace ros
{
class NodeHandle;
}

namespace uav_mdp_nav
{
/// The node's own settings: the map, the transition cache's place, a transitions file planned with instead.
struct PlannerNodeParams
{
  std::string map_file;             // empty: the map of map_topic
  std::string map_topic;            // read only without map_file; empty: none
  double footprint_radius_m = 0.0;  // 0: the roadmap message's
  bool use_cache = true;
  std::string cache_dir;         // empty: defaultTransitionCacheDir()
  std::string transitions_file;  // empty: estimate (Algorithm 1)
  std::string base_frame = "base_link";
  CameraMountParams camera_mount;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

template <typename Visitor>
void visitFields(PlannerNodeParams& p, Visitor& v)
{
  using core::param;
  v.field(param("map_file", "",
                "map_server YAML of the roadmap's map, the file `roadmap_builder` loads; empty: the first message on "
                "`map_topic` (set by the launch files)"),
          p.map_file);
  v.field(param("map_topic", "",
                "without `map_file`: the nav_msgs/OccupancyGrid topic of the roadmap's map, waited for (the transition "
                "cache then keys on its cells alone)"),
          p.map_topic);
  v.field(param("footprint_radius_m", "m", "the drone's disc radius; 0 = the roadmap message's `footprint_radius_m`")
              .nonNegative(),
          p.footprint_radius_m);
  v.field(param("use_cache", "", "false: estimate every time, neither read nor write the cache"), p.use_cache);
  v.field(param("cache_dir", "",
                "cache directory; empty = `$ROS_HOME/uav_mdp_nav/transition_cache` (`~/.ros/...` under roslaunch), "
                "`~/.cache/uav_mdp_nav/transition_cache` without `ROS_HOME`"),
          p.cache_dir);
  v.field(param("transitions_file", "",
                "a transitions file (`plan --write-transitions`, the posteriors of `learn_from_bags --out`) to plan "
                "with instead of estimating: its hop estimates and phase risks; a roadmap other than the file's is "
                "refused, naming the file; empty = estimate"),
          p.transitions_file);
  v.field(param("base_frame", "",
                "the drone's body frame: the camera mount is read from tf `base_frame` -> "
                "`camera_mount_frame` (belief_model ekf only)"),
          p.base_frame);
  v.group("", p.camera_mount);
}

/// Every declared key of PlannerNodeParams that is set overrides its default, then validate(); throws ParamError
/// naming the parameter.
PlannerNodeParams loadPlannerNodeParams(const ros::NodeHandle& nh);

/// Every field declared by visitFields(TransitionEstimatorParams&) from nh: Algorithm 1's settings, the motion
/// noise, the belief_* error model, belief_model, the controller under controller/ (the switching_controller's
/// keys), with belief_model ekf the EKF rollouts' ekf_* keys, the filter's under ekf/ (the ekf_localization's) and
/// eq. 6's noise under detector/ (the aruco_detector's), and the marker map of marker_map_file (required then).
/// Throws ParamError naming the parameter.
core::TransitionEstimatorParams loadTransitionEstimatorParams(const ros::NodeHandle& nh);

/// time_half_life_s and price_turns from nh; the estimator's controller bounds A*'s heuristic and times the turns in
/// place. Throws ParamError naming the parameter.
core::PlannerParams loadPlannerParams(const ros::NodeHandle& nh, const core::TransitionEstimatorParams& estimator);

}  // namespace uav_mdp_nav
