#include "uav_mdp_nav/core/aruco_detector.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "uav_mdp_nav/core/angles.h"

namespace uav_mdp_nav
{
std::string ArucoDetectorParams::validate() const
{
  std::string error = camera.validate();
  if (error.empty())
  {
    error = noise.validate();
  }
  if (!error.empty())
  {
    return error;
  }
  std::ostringstream message;
  if (threshold_window_min_px < 3 || threshold_window_max_px < threshold_window_min_px || threshold_window_step_px <= 0)
  {
    message << "detector threshold windows must satisfy 3 <= 'threshold_window_min_px' <= 'threshold_window_max_px' "
               "and 'threshold_window_step_px' > 0, got "
            << threshold_window_min_px << ", " << threshold_window_max_px << ", " << threshold_window_step_px;
  }
  return message.str();
}

ArucoDetector::ArucoDetector(const ArucoDetectorParams& params, const MarkerMap& markers)
  : params_(params), markers_(markers), camera_matrix_(params.camera.cameraMatrix())
{
  const std::string error = params_.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  dictionary_ = cv::aruco::getPredefinedDictionary(markers_.dictionaryId());
  detector_parameters_ = cv::aruco::DetectorParameters::create();
  detector_parameters_->adaptiveThreshWinSizeMin = params_.threshold_window_min_px;
  detector_parameters_->adaptiveThreshWinSizeMax = params_.threshold_window_max_px;
  detector_parameters_->adaptiveThreshWinSizeStep = params_.threshold_window_step_px;
  detector_parameters_->cornerRefinementMethod =
      params_.subpixel_corners ? cv::aruco::CORNER_REFINE_SUBPIX : cv::aruco::CORNER_REFINE_NONE;
}

MarkerDetections ArucoDetector::detect(const cv::Mat& grey) const
{
  const PinholeCamera& cam = params_.camera;
  if (grey.type() != CV_8UC1 || grey.cols != cam.width_px || grey.rows != cam.height_px)
  {
    std::ostringstream error;
    error << "aruco detector: expected an 8-bit grey " << cam.width_px << "x" << cam.height_px << " image, got type "
          << grey.type() << " " << grey.cols << "x" << grey.rows;
    throw std::invalid_argument(error.str());
  }
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(grey, dictionary_, corners, ids, detector_parameters_);

  MarkerDetections detections;
  for (std::size_t i = 0; i < ids.size(); ++i)
  {
    const MarkerPose* marker = markers_.find(ids[i]);
    if (marker == nullptr)
    {
      detections.unknown_ids.push_back(ids[i]);
      continue;
    }
    // Object points in the order solvePnP's IPPE_SQUARE requires (the ArUco corner order): x right, y up.
    const float half = static_cast<float>(0.5 * marker->size_m);
    const std::vector<cv::Point3f> object = {
        {-half, half, 0.f}, {half, half, 0.f}, {half, -half, 0.f}, {-half, -half, 0.f}};
    cv::Vec3d rvec, tvec;
    if (!cv::solvePnP(object, corners[i], camera_matrix_, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE_SQUARE))
    {
      continue;
    }
    // Camera frame: x right, y down, z forward. Horizontal range and counter-clockwise bearing (eq. 5).
    MarkerObservation observation;
    observation.id = ids[i];
    observation.range_m = std::hypot(tvec[0], tvec[2]);
    observation.bearing_rad = std::atan2(-tvec[0], tvec[2]);
    // Incidence: the marker's normal (its z axis, pointing out of the face) against the line of sight back to
    // the camera, both projected on the horizontal plane.
    cv::Matx33d rotation;
    cv::Rodrigues(rvec, rotation);
    const double normal_x = rotation(0, 2);
    const double normal_z = rotation(2, 2);
    const double angle_normal = std::atan2(normal_x, normal_z);
    const double angle_to_camera = std::atan2(-tvec[0], -tvec[2]);
    observation.incidence_rad = std::abs(wrapAngle(angle_to_camera - angle_normal));
    observation.covariance =
        observation::noiseCovariance(params_.noise, observation.range_m, observation.incidence_rad);
    detections.observations.push_back(observation);
  }
  return detections;
}

}  // namespace uav_mdp_nav
