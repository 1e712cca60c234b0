#pragma once

// unicycle_sim's camera outputs, declared once (docs/parameters.md; config/unicycle_sim.yaml holds each key): the
// rate and what a frame publishes. The renderer is core CameraRendererParams, the ideal observations core
// ArucoDetectorParams. ROS-free, so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"

namespace uav_mdp_nav
{
struct SimCameraParams
{
  double rate_hz = 30.0;
  bool publish_images = true;
  bool publish_ideal_observations = false;
  std::string camera_frame = "camera";

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const
  {
    const std::string fields = core::checkFields("unicycle_sim parameter", *this).error();
    if (!fields.empty())
    {
      return fields;
    }
    if (publish_images == publish_ideal_observations)
    {
      return "unicycle_sim parameters 'publish_images' and 'publish_ideal_observations': exactly one must be true";
    }
    return {};
  }
};

template <typename Visitor>
void visitFields(SimCameraParams& p, Visitor& v)
{
  using core::param;
  v.field(param("camera_rate_hz", "Hz", "camera frames per second (sim time)").positive(), p.rate_hz);
  v.field(param("publish_images", "", "render and publish camera/image_raw (the detector's input)"), p.publish_images);
  v.field(param("publish_ideal_observations", "", "publish eq. 5-6 observations instead of images (exactly one)"),
          p.publish_ideal_observations);
  v.field(param("camera_frame", "", "frame of the camera images"), p.camera_frame);
}

}  // namespace uav_mdp_nav
