#pragma once

#include <string>
#include <vector>

#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/localization/pinhole_camera.h"

namespace uav_mdp_nav
{
namespace core
{
/// Settings of the marker detector.
struct ArucoDetectorParams
{
  PinholeCamera camera;
  ObservationNoiseParams noise;  ///< eq. 6 covariance attached to each observation
  /// Adaptive-threshold window sizes (px, odd, >= 3): fewer windows is faster; the defaults find markers from
  /// about 12 px to 200 px side.
  int threshold_window_min_px = 5;
  int threshold_window_max_px = 25;
  int threshold_window_step_px = 10;
  bool subpixel_corners = true;  ///< cornerRefinementMethod SUBPIX: needed for cm-level range beyond ~2 m
  /// Half-size of the sub-pixel corner search window, px: small, so it cannot reach the marker's inner corners on
  /// small (distant) markers.
  int corner_refinement_window_px = 3;
  /// Markers estimated farther than this are dropped: the range error grows with range squared (a fixed sub-pixel
  /// corner bias), beyond what eq. 6's linear model describes (docs/localization_notes.md).
  double max_range_m = 4.0;
  /// Lens distortion in OpenCV's order (k1, k2, p1, p2[, k3[, k4, k5, k6]]): camera_info's D of a plumb_bob (5) or
  /// rational_polynomial (8) model. Empty: an undistorted pinhole (the simulator's). The corners are detected on the
  /// distorted image and the pose is estimated through this model.
  std::vector<double> distortion_coefficients;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of ArucoDetectorParams' fields (common/param_fields.h): the keys of config/aruco_detector.yaml.
/// The camera comes from camera_info, the distortion too; the noise is eq. 6's. The threshold windows' relation is
/// checked by validate().
template <typename Visitor>
void visitFields(ArucoDetectorParams& p, Visitor& v)
{
  v.group("", p.noise);
  v.field(param("max_range_m", "m", "markers estimated farther away are dropped").positive().estimate(), p.max_range_m);
  v.field(param("threshold_window_min_px", "px", "smallest adaptive-threshold window (odd, >= 3)")
              .atLeast(3)
              .reconfigurable(),
          p.threshold_window_min_px);
  v.field(param("threshold_window_max_px", "px", "largest adaptive-threshold window").reconfigurable(),
          p.threshold_window_max_px);
  v.field(param("threshold_window_step_px", "px", "step between threshold windows").atLeast(1).reconfigurable(),
          p.threshold_window_step_px);
  v.field(param("subpixel_corners", "", "refine corners to sub-pixel (needed for cm-level range beyond ~2 m)")
              .reconfigurable(),
          p.subpixel_corners);
  v.field(param("corner_refinement_window_px", "px", "half-size of the sub-pixel corner search window")
              .atLeast(1)
              .reconfigurable(),
          p.corner_refinement_window_px);
}

/// The result of one frame.
struct MarkerDetections
{
  std::vector<MarkerObservation> observations;  ///< markers the map knows, with range/bearing/incidence and R
  std::vector<int> unknown_ids;                 ///< detected ids the map does not know (the caller reports them)
};

/// ArUco detection (Garrido-Jurado et al. 2014, OpenCV's cv::aruco) and per-marker pose (estimatePoseSingleMarkers),
/// turned into the range/bearing observation of eq. 5 (corrected bearing sign, errata E5) with the covariance of
/// eq. 6.
class ArucoDetector
{
public:
  /// Throws std::invalid_argument when params are invalid.
  ArucoDetector(const ArucoDetectorParams& params, const MarkerMap& markers);

  /// Detects markers on an 8-bit grey image of the camera's size (throws std::invalid_argument otherwise).
  MarkerDetections detect(const cv::Mat& grey) const;

  const ArucoDetectorParams& params() const { return params_; }

private:
  ArucoDetectorParams params_;
  const MarkerMap& markers_;
  cv::Ptr<cv::aruco::Dictionary> dictionary_;
  cv::Ptr<cv::aruco::DetectorParameters> detector_parameters_;
  cv::Matx33d camera_matrix_;
  cv::Mat distortion_;  // 1xN CV_64F, or empty
};

}  // namespace core
}  // namespace uav_mdp_nav
