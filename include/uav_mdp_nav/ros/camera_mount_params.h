#pragma once

// Where a node finds the camera's mount on the drone (docs/frames.md): a tf frame whose transform from the node's
// base frame is the camera's pose in base_link, declared once for every node that uses it (ekf_localization,
// unicycle_sim, mdp_planner). ROS-free, so that param_docs documents it.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"

namespace uav_mdp_nav
{
struct CameraMountParams
{
  std::string camera_mount_frame;
  double camera_mount_timeout_s = 10.0;  // wall time

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

template <typename Visitor>
void visitFields(CameraMountParams& p, Visitor& v)
{
  using core::param;
  v.field(param("camera_mount_frame", "",
                "tf frame of the camera (x along its optical axis, z up: a `camera_link`, not an optical frame); "
                "its planar transform from `base_frame` is the camera's mount, read once at start (a static "
                "transform: `navigation.launch`'s `camera_x`, `camera_y`, `camera_yaw`). Empty: the camera at "
                "`base_frame`"),
          p.camera_mount_frame);
  v.field(param("camera_mount_timeout_s", "s",
                "wall time to wait for that transform at start; then the node refuses to start, naming both frames")
              .positive(),
          p.camera_mount_timeout_s);
}

inline std::string CameraMountParams::validate() const
{
  return core::checkFields("camera mount parameter", *this).error();
}

}  // namespace uav_mdp_nav
