#include "uav_mdp_nav/core/localization/detector_error.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/localization/observation_model.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
struct Moments
{
  int n = 0;
  double sum = 0.0;
  double sum_sq = 0.0;

  void add(double e)
  {
    ++n;
    sum += e;
    sum_sq += e * e;
  }
  double mean() const { return n > 0 ? sum / n : 0.0; }
  double rms() const { return n > 0 ? std::sqrt(sum_sq / n) : 0.0; }
  double std() const { return n > 0 ? std::sqrt(std::max(0.0, sum_sq / n - mean() * mean())) : 0.0; }
};

/// E[e_k e_k+1] / sqrt(E[e_k^2] E[e_k+1^2]) accumulated over consecutive pairs.
struct LagOneCorrelation
{
  double cross = 0.0;
  double first_sq = 0.0;
  double second_sq = 0.0;

  void add(double first, double second)
  {
    cross += first * second;
    first_sq += first * first;
    second_sq += second * second;
  }
  double value() const { return first_sq > 0.0 && second_sq > 0.0 ? cross / std::sqrt(first_sq * second_sq) : 0.0; }
};
}  // namespace

ErrorModelFit fitErrorModel(const std::vector<double>& ranges_m, const std::vector<double>& angles_rad,
                            const std::vector<double>& rms)
{
  const int n = static_cast<int>(rms.size());
  Eigen::MatrixXd design(n, 3);
  Eigen::VectorXd target(n);
  for (int i = 0; i < n; ++i)
  {
    design.row(i) << 1.0, ranges_m[i] * ranges_m[i], std::abs(angles_rad[i]);
    target(i) = rms[i];
  }
  // Non-negative least squares over three terms: the best unconstrained fit on every subset of them, keeping the
  // best whose coefficients are all >= 0.
  ErrorModelFit best;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int subset = 1; subset < 8; ++subset)
  {
    std::vector<int> columns;
    for (int c = 0; c < 3; ++c)
    {
      if (subset & (1 << c))
      {
        columns.push_back(c);
      }
    }
    Eigen::MatrixXd a(n, static_cast<int>(columns.size()));
    for (std::size_t c = 0; c < columns.size(); ++c)
    {
      a.col(static_cast<int>(c)) = design.col(columns[c]);
    }
    const Eigen::VectorXd x = a.colPivHouseholderQr().solve(target);
    if ((x.array() < 0.0).any())
    {
      continue;
    }
    const double sse = (a * x - target).squaredNorm();
    if (sse < best_sse)
    {
      best_sse = sse;
      Eigen::Vector3d full = Eigen::Vector3d::Zero();
      for (std::size_t c = 0; c < columns.size(); ++c)
      {
        full(columns[c]) = x(static_cast<int>(c));
      }
      best.base = full(0);
      best.per_m2 = full(1);
      best.per_rad = full(2);
      best.rms_residual = n > 0 ? std::sqrt(sse / n) : 0.0;
    }
  }
  return best;
}

DetectorErrorStudy measureDetectorError(const DetectorErrorStudyParams& params)
{
  if (params.ranges_m.empty() || params.viewing_angles_rad.empty() || params.bearings_rad.empty())
  {
    throw std::invalid_argument(
        "detector error study: 'ranges_m', 'viewing_angles_rad' and 'bearings_rad' must not "
        "be empty");
  }
  if (params.frames_per_track < 2 || !(params.marker_size_m > 0.0))
  {
    throw std::invalid_argument("detector error study: 'frames_per_track' must be >= 2 and 'marker_size_m' > 0");
  }
  // One marker at the origin on a wall x = 0, facing +x, at the camera height.
  const MarkerMap markers("DICT_4X4_50", {{7, 0.0, 0.0, 0.0, params.marker_size_m, {}}});
  CameraRenderer renderer(params.renderer, markers);
  ArucoDetectorParams detector_params = params.detector;
  for (double r : params.ranges_m)
  {
    detector_params.max_range_m = std::max(detector_params.max_range_m, r + 1.0);
  }
  const ArucoDetector detector(detector_params, markers);

  DetectorErrorStudy study;
  LagOneCorrelation range_lag;
  LagOneCorrelation bearing_lag;
  for (double range : params.ranges_m)
  {
    for (double angle : params.viewing_angles_rad)
    {
      DetectorErrorCell cell;
      cell.range_m = range;
      cell.viewing_angle_rad = angle;
      Moments range_error;
      Moments bearing_error;
      for (double bearing : params.bearings_rad)
      {
        bool previous_detected = false;
        Eigen::Vector2d previous_error = Eigen::Vector2d::Zero();
        for (int k = 0; k < params.frames_per_track; ++k)
        {
          // Across the line of sight, centred on the cell's viewpoint.
          const double offset = (k - 0.5 * (params.frames_per_track - 1)) * params.step_m;
          const double x = range * std::cos(angle) - offset * std::sin(angle);
          const double y = range * std::sin(angle) + offset * std::cos(angle);
          const Pose2D pose{x, y, wrapAngle(std::atan2(-y, -x) - bearing)};
          const Eigen::Vector2d truth = observation::predict(pose, {0.0, 0.0});
          const MarkerDetections detections = detector.detect(renderer.render(pose));
          ++cell.frames;
          if (detections.observations.size() != 1)
          {
            previous_detected = false;
            continue;
          }
          ++cell.detected;
          const Eigen::Vector2d error(detections.observations[0].range_m - truth(0),
                                      wrapAngle(detections.observations[0].bearing_rad - truth(1)));
          range_error.add(error(0));
          bearing_error.add(error(1));
          if (previous_detected)
          {
            range_lag.add(previous_error(0), error(0));
            bearing_lag.add(previous_error(1), error(1));
          }
          previous_detected = true;
          previous_error = error;
        }
      }
      cell.range_bias_m = range_error.mean();
      cell.range_std_m = range_error.std();
      cell.range_rms_m = range_error.rms();
      cell.bearing_bias_rad = bearing_error.mean();
      cell.bearing_std_rad = bearing_error.std();
      cell.bearing_rms_rad = bearing_error.rms();
      study.cells.push_back(cell);
    }
  }
  study.range_correlation = range_lag.value();
  study.bearing_correlation = bearing_lag.value();
  std::vector<double> ranges, angles, range_rms, bearing_rms;
  for (const DetectorErrorCell& cell : study.cells)
  {
    if (cell.detected > 0)
    {
      ranges.push_back(cell.range_m);
      angles.push_back(cell.viewing_angle_rad);
      range_rms.push_back(cell.range_rms_m);
      bearing_rms.push_back(cell.bearing_rms_rad);
    }
  }
  study.range_fit = fitErrorModel(ranges, angles, range_rms);
  study.bearing_fit = fitErrorModel(ranges, angles, bearing_rms);
  return study;
}

}  // namespace core
}  // namespace uav_mdp_nav
