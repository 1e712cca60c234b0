#pragma once

// switching_controller's own settings, declared once (docs/parameters.md; config/switching_controller.yaml holds each
// key): the control rate, the pose input and its timeout, the world frame. The controller's are core
// ControllerParams. ROS-free, so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"

namespace uav_mdp_nav
{
struct SwitchingControllerNodeParams
{
  double control_rate_hz = 20.0;
  std::string pose_topic = "ground_truth/odom";
  std::string pose_type = "odometry";
  double pose_timeout_s = 0.5;
  std::string world_frame = "map";
  double min_pose_rate_hz = 5.0;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const
  {
    return core::checkFields("switching_controller parameter", *this)
        .require(pose_type == "odometry" || pose_type == "pose_with_covariance",
                 "'pose_type' must be 'odometry' or 'pose_with_covariance', got '" + pose_type + "'")
        .error();
  }
};

template <typename Visitor>
void visitFields(SwitchingControllerNodeParams& p, Visitor& v)
{
  using core::param;
  v.field(param("control_rate_hz", "Hz", "rate of `cmd_vel` and `controller/status`").positive(), p.control_rate_hz);
  v.field(param("pose_topic", "", "the pose input (relative names resolve in the node's namespace)"), p.pose_topic);
  v.field(param("pose_type", "",
                "`odometry` (`nav_msgs/Odometry`) or `pose_with_covariance` "
                "(`geometry_msgs/PoseWithCovarianceStamped`)"),
          p.pose_type);
  v.field(param("pose_timeout_s", "s", "a pose older than this stops the drone").positive(), p.pose_timeout_s);
  v.field(param("world_frame", "", "frame poses and targets must be in"), p.world_frame);
  v.field(param("min_pose_rate_hz", "Hz",
                "`/diagnostics`: the pose input below this rate is WARN, none for 5 s ERROR (the node's time)")
              .positive(),
          p.min_pose_rate_hz);
}

}  // namespace uav_mdp_nav
