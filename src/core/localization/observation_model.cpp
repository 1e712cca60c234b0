#include "uav_mdp_nav/core/localization/observation_model.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
std::string ObservationNoiseParams::validate() const
{
  return checkFields("observation noise parameter", *this).error();
}

namespace observation
{
Eigen::Vector2d predict(const Pose2D& pose, const Eigen::Vector2d& landmark)
{
  const double dx = landmark.x() - pose.x;
  const double dy = landmark.y() - pose.y;
  return {std::hypot(dx, dy), wrapAngle(std::atan2(dy, dx) - pose.theta)};  // eq. 5, corrected
}

Eigen::Matrix<double, 2, 3> jacobian(const Pose2D& pose, const Eigen::Vector2d& landmark)
{
  const double dx = landmark.x() - pose.x;
  const double dy = landmark.y() - pose.y;
  const double r2 = dx * dx + dy * dy;
  const double r = std::sqrt(r2);
  Eigen::Matrix<double, 2, 3> h;
  h << -dx / r, -dy / r, 0.0,  // eq. 12: cos(gamma), sin(gamma) with gamma the direction of p - L
      dy / r2, -dx / r2, -1.0;
  return h;
}

Eigen::Matrix3d cameraPoseJacobian(const Pose2D& pose, const Pose2D& camera_in_base)
{
  // camera = (x + c bx - s by, y + s bx + c by, theta + b_theta) with (c, s) of theta and b = camera_in_base.
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
  j(0, 2) = -s * camera_in_base.x - c * camera_in_base.y;
  j(1, 2) = c * camera_in_base.x - s * camera_in_base.y;
  return j;
}

Eigen::Matrix2d noiseCovariance(const ObservationNoiseParams& params, double range_m, double incidence_rad)
{
  const double incidence = std::abs(incidence_rad);
  const double range_std = params.eta_range_per_m2 * range_m * range_m + params.eta_range_per_m * range_m +
                           params.eta_range_per_rad * incidence + params.sigma_range_m;
  const double bearing_std =
      params.eta_bearing_per_m * range_m + params.eta_bearing_per_rad * incidence + params.sigma_bearing_rad;
  Eigen::Matrix2d r = Eigen::Matrix2d::Zero();  // eq. 6
  r(0, 0) = params.correlated_frames * range_std * range_std;
  r(1, 1) = params.correlated_frames * bearing_std * bearing_std;
  return r;
}

double incidenceAngle(double marker_x, double marker_y, double marker_yaw, double viewer_x, double viewer_y)
{
  const double to_viewer = std::atan2(viewer_y - marker_y, viewer_x - marker_x);
  return std::abs(wrapAngle(to_viewer - marker_yaw));
}
}  // namespace observation

}  // namespace core
}  // namespace uav_mdp_nav
