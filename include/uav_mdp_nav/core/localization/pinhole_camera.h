#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "uav_mdp_nav/core/common/param_fields.h"

namespace uav_mdp_nav
{
namespace core
{
/// The drone's front camera: an undistorted pinhole looking forward along the heading, horizontal, at a height.
struct PinholeCamera
{
  int width_px = 640;
  int height_px = 480;
  double fx_px = 530.0;  ///< about 62 degrees horizontal field of view at 640 px
  double fy_px = 530.0;
  double cx_px = 319.5;
  double cy_px = 239.5;
  double height_m = 1.0;  ///< camera height above the floor

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
  /// The 3x3 intrinsic matrix K (CV_64F).
  cv::Matx33d cameraMatrix() const { return {fx_px, 0.0, cx_px, 0.0, fy_px, cy_px, 0.0, 0.0, 1.0}; }
};

/// The declaration of PinholeCamera's fields (common/param_fields.h): the simulator's camera keys (the detector takes
/// its camera from camera_info, the height from camera_height_m).
template <typename Visitor>
void visitFields(PinholeCamera& p, Visitor& v)
{
  v.field(param("image_width_px", "px", "image width").atLeast(1), p.width_px);
  v.field(param("image_height_px", "px", "image height").atLeast(1), p.height_px);
  v.field(param("fx_px", "px", "focal length along x").positive(), p.fx_px);
  v.field(param("fy_px", "px", "focal length along y").positive(), p.fy_px);
  v.field(param("cx_px", "px", "principal point x").finite(), p.cx_px);
  v.field(param("cy_px", "px", "principal point y").finite(), p.cy_px);
  v.field(param("camera_height_m", "m", "camera height above the floor").finite(), p.height_m);
}

}  // namespace core
}  // namespace uav_mdp_nav
