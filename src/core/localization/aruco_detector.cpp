#include "uav_mdp_nav/core/localization/aruco_detector.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "uav_mdp_nav/core/common/angles.h"

namespace uav_mdp_nav
{
namespace core
{
std::string ArucoDetectorParams::validate() const
{
  const std::string error = FieldCheck("detector")
                                .include(camera.validate())
                                .include(checkFields("detector", *this).error())
                                .require(threshold_window_max_px >= threshold_window_min_px,
                                         "'threshold_window_max_px' must be >= 'threshold_window_min_px'")
                                .error();
  if (!error.empty())
  {
    return error;
  }
  std::ostringstream message;
  const std::size_t n = distortion_coefficients.size();
  if (n != 0 && n != 4 && n != 5 && n != 8)
  {
    message << "detector 'distortion_coefficients' must have 0, 4, 5 or 8 entries (k1, k2, p1, p2[, k3[, k4, k5, "
               "k6]]), got "
            << n;
    return message.str();
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!std::isfinite(distortion_coefficients[i]))
    {
      message << "detector 'distortion_coefficients[" << i << "]' must be finite, got " << distortion_coefficients[i];
      return message.str();
    }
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
  if (!params_.distortion_coefficients.empty())
  {
    distortion_ = cv::Mat(params_.distortion_coefficients, true).reshape(1, 1);
  }
  dictionary_ = cv::aruco::getPredefinedDictionary(markers_.dictionaryId());
  detector_parameters_ = cv::aruco::DetectorParameters::create();
  detector_parameters_->adaptiveThreshWinSizeMin = params_.threshold_window_min_px;
  detector_parameters_->adaptiveThreshWinSizeMax = params_.threshold_window_max_px;
  detector_parameters_->adaptiveThreshWinSizeStep = params_.threshold_window_step_px;
  detector_parameters_->cornerRefinementMethod =
      params_.subpixel_corners ? cv::aruco::CORNER_REFINE_SUBPIX : cv::aruco::CORNER_REFINE_NONE;
  detector_parameters_->cornerRefinementWinSize = params_.corner_refinement_window_px;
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
    // Per marker, since sizes may differ. (solvePnP's IPPE_SQUARE on OpenCV 4.6 returned a zero rotation here.)
    std::vector<cv::Vec3d> rvecs, tvecs;
    cv::aruco::estimatePoseSingleMarkers(std::vector<std::vector<cv::Point2f>>{corners[i]},
                                         static_cast<float>(marker->size_m), camera_matrix_, distortion_, rvecs, tvecs);
    if (tvecs.size() != 1 || !(tvecs[0][2] > 0.0))
    {
      continue;
    }
    const cv::Vec3d& rvec = rvecs[0];
    const cv::Vec3d& tvec = tvecs[0];
    // Camera frame: x right, y down, z forward. Horizontal range and counter-clockwise bearing (eq. 5).
    MarkerObservation observation;
    observation.id = ids[i];
    observation.range_m = std::hypot(tvec[0], tvec[2]);
    observation.bearing_rad = std::atan2(-tvec[0], tvec[2]);
    if (observation.range_m > params_.max_range_m)
    {
      continue;
    }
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

}  // namespace core
}  // namespace uav_mdp_nav
