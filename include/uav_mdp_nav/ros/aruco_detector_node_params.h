#pragma once

// aruco_detector's own settings, declared once (docs/parameters.md; config/aruco_detector.yaml holds each key). The
// detector itself is core ArucoDetectorParams; the marker map is read by its loader (ros/param_loading.h). ROS-free,
// so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/localization/pinhole_camera.h"

namespace uav_mdp_nav
{
struct ArucoDetectorNodeParams
{
  double camera_height_m = core::PinholeCamera().height_m;
  double stats_period_s = 30.0;  // wall time
  double min_camera_rate_hz = 5.0;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const { return core::checkFields("aruco_detector parameter", *this).error(); }
};

template <typename Visitor>
void visitFields(ArucoDetectorNodeParams& p, Visitor& v)
{
  using core::param;
  v.field(param("camera_height_m", "m", "camera height; markers without a `z` hang at this height").finite(),
          p.camera_height_m);
  v.field(param("stats_period_s", "s", "period of the processing-time log line (wall time)").positive(),
          p.stats_period_s);
  v.field(param("min_camera_rate_hz", "Hz",
                "`/diagnostics`: camera images below this rate are WARN, none for 5 s ERROR (the node's time)")
              .positive(),
          p.min_camera_rate_hz);
}

}  // namespace uav_mdp_nav
