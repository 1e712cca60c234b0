#pragma once

// The detector's error measured on rendered frames at known poses: range and bearing error against range and
// viewing angle, and how much of it persists from one frame to the next while the same marker stays in view (the
// figures behind eq. 6's model, docs/localization_notes.md).
#include <string>
#include <vector>

#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/camera_renderer.h"

namespace uav_mdp_nav
{
namespace core
{
/// Where and how the detector's error is measured: one marker at the camera height, viewed from every (range,
/// viewing angle) cell, along short tracks of consecutive frames at each of a few bearings.
struct DetectorErrorStudyParams
{
  std::vector<double> ranges_m = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0};
  std::vector<double> viewing_angles_rad = {0.0, 0.35, 0.7, 1.05};  ///< off the marker's normal
  std::vector<double> bearings_rad = {-0.3, 0.0, 0.3};              ///< the marker off the optical axis
  int frames_per_track = 8;
  /// Motion between consecutive frames of a track: the shipped speed (0.3 m/s) at the 10 Hz camera, across the
  /// line of sight, with a heading change that keeps the marker at its bearing.
  double step_m = 0.03;
  double marker_size_m = 0.2;
  CameraRendererParams renderer;  ///< blur and pixel noise of the frames
  ArucoDetectorParams detector;   ///< max_range_m is raised to cover ranges_m
};

/// The error statistics of one (range, viewing angle) cell.
struct DetectorErrorCell
{
  double range_m = 0.0;
  double viewing_angle_rad = 0.0;
  int frames = 0;
  int detected = 0;
  double range_bias_m = 0.0;  ///< mean of (detected - true) range
  double range_std_m = 0.0;   ///< spread around that mean
  double range_rms_m = 0.0;   ///< sqrt(bias^2 + std^2): the error the filter sees
  double bearing_bias_rad = 0.0;
  double bearing_std_rad = 0.0;
  double bearing_rms_rad = 0.0;
};

/// Least-squares fit of std = a + b * range^2 + c * |viewing angle| to the cells' rms errors (each term >= 0).
struct ErrorModelFit
{
  double base = 0.0;     ///< a
  double per_m2 = 0.0;   ///< b
  double per_rad = 0.0;  ///< c
  double rms_residual = 0.0;
};

/// Everything measured.
struct DetectorErrorStudy
{
  std::vector<DetectorErrorCell> cells;
  /// E[e_k e_k+1] / E[e^2] over consecutive detected frames of the same track (errors around zero, not around the
  /// cell's mean: the filter's noise is zero-mean): 1 = the error stays, 0 = white.
  double range_correlation = 0.0;
  double bearing_correlation = 0.0;
  ErrorModelFit range_fit;    ///< m
  ErrorModelFit bearing_fit;  ///< rad
};

/// Renders and detects every track of the study (deterministic for a renderer seed). Throws std::invalid_argument
/// on empty grids or a non-positive frame count or marker size.
DetectorErrorStudy measureDetectorError(const DetectorErrorStudyParams& params);

/// The fit of std = a + b r^2 + c |phi| (non-negative terms) to (range, angle, rms) samples.
ErrorModelFit fitErrorModel(const std::vector<double>& ranges_m, const std::vector<double>& angles_rad,
                            const std::vector<double>& rms);

}  // namespace core
}  // namespace uav_mdp_nav
