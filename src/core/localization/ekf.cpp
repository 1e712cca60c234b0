#include "uav_mdp_nav/core/localization/ekf.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "uav_mdp_nav/core/common/angles.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
bool isSymmetricPositiveDefinite(const Eigen::Matrix3d& m)
{
  if (!m.allFinite() || !m.isApprox(m.transpose(), 1e-9))
  {
    return false;
  }
  return Eigen::LLT<Eigen::Matrix3d>(m).info() == Eigen::Success;
}

/// The 2x2 case in closed form (every correction checks its R): the same symmetry tolerance as isApprox, and
/// positive definite by Sylvester's criterion on the lower triangle, as a Cholesky factorization would see it.
bool isSymmetricPositiveDefinite(const Eigen::Matrix2d& m)
{
  if (!m.allFinite())
  {
    return false;
  }
  const double asymmetry = m(0, 1) - m(1, 0);
  // isApprox(m^T, p): ||m - m^T||^2 <= p^2 ||m||^2, with ||m - m^T||^2 = 2 asymmetry^2.
  if (!(2.0 * asymmetry * asymmetry <= 1e-18 * m.squaredNorm()))
  {
    return false;
  }
  return m(0, 0) > 0.0 && m(0, 0) * m(1, 1) - m(1, 0) * m(1, 0) > 0.0;
}
}  // namespace

std::string EkfParams::validate() const
{
  return checkFields("ekf", *this)
      .require(
          std::isfinite(camera_in_base.x) && std::isfinite(camera_in_base.y) && std::isfinite(camera_in_base.theta),
          "'camera_in_base' (the camera's pose in base_link) must be finite")
      .error();
}

const char* toString(CorrectionStatus status)
{
  switch (status)
  {
    case CorrectionStatus::Accepted:
      return "accepted";
    case CorrectionStatus::Gated:
      return "gated";
    case CorrectionStatus::Rejected:
      return "rejected";
  }
  return "unknown";
}

EkfLocalizer::EkfLocalizer(const EkfParams& params) : params_(params) {}

std::string EkfLocalizer::initialize(const Pose2D& pose, const Eigen::Matrix3d& covariance)
{
  if (!(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta)))
  {
    return "ekf initialize: 'pose' must be finite";
  }
  if (!isSymmetricPositiveDefinite(covariance))
  {
    return "ekf initialize: 'covariance' must be finite, symmetric and positive definite";
  }
  mean_ << pose.x, pose.y, wrapAngle(pose.theta);
  covariance_ = covariance;
  initialized_ = true;
  return {};
}

std::string EkfLocalizer::predict(const Velocity2D& velocity, double dt)
{
  if (!initialized_)
  {
    return "ekf predict: filter not initialized";
  }
  if (!std::isfinite(velocity.linear) || !std::isfinite(velocity.angular))
  {
    return "ekf predict: control 'velocity' must be finite";
  }
  if (!(std::isfinite(dt) && dt >= 0.0))
  {
    return "ekf predict: 'dt' must be finite and >= 0";
  }
  if (dt == 0.0)
  {
    return {};
  }
  const Pose2D prior = pose();
  const unicycle::HeadingTrig trig = unicycle::headingTrig(prior);          // one sincos for the mean, A and G
  const Eigen::Matrix3d a = unicycle::stateJacobian(trig, velocity, dt);    // eq. 12, corrected sign
  const Eigen::Matrix<double, 3, 2> g = unicycle::noiseJacobian(trig, dt);  // errata E3: 3x2 G
  const Eigen::Matrix2d q = unicycle::noiseCovariance(params_.motion_noise, velocity);  // eq. 4
  const Pose2D predicted = unicycle::propagate(prior, trig, velocity, dt);  // eq. 3: f(mu, u, 0), not A mu + B u
  mean_ << predicted.x, predicted.y, predicted.theta;
  covariance_ = a * covariance_ * a.transpose() + g * q * g.transpose();  // eq. 14
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());
  return {};
}

bool EkfLocalizer::noteGated(int id)
{
  if (params_.relocalize_after_gated <= 0)
  {
    return false;
  }
  ++gated_streak_;
  if (static_cast<int>(gated_ids_.size()) < params_.relocalize_min_markers &&
      std::find(gated_ids_.begin(), gated_ids_.end(), id) == gated_ids_.end())
  {
    gated_ids_.push_back(id);
  }
  if (gated_streak_ < params_.relocalize_after_gated ||
      static_cast<int>(gated_ids_.size()) < params_.relocalize_min_markers)
  {
    return false;
  }
  covariance_ *= params_.relocalize_inflation;
  gated_streak_ = 0;
  gated_ids_.clear();
  ++relocalizations_;
  return true;
}

CorrectionResult EkfLocalizer::correct(const MarkerObservation& observation, const Eigen::Vector2d& landmark)
{
  // Runs for every marker of every frame, so the accepted path stays on fixed-size 2x2 / 3x3 arithmetic with no heap
  // allocation: the reason strings are only built when a correction is refused.
  CorrectionResult result;
  if (!initialized_)
  {
    result.reason = "ekf correct: filter not initialized";
    return result;
  }
  if (!std::isfinite(observation.range_m) || !std::isfinite(observation.bearing_rad))
  {
    result.reason = "ekf correct: observation of marker " + std::to_string(observation.id) +
                    ": 'range_m' and 'bearing_rad' must be finite";
    return result;
  }
  if (observation.range_m <= 0.0)
  {
    result.reason = "ekf correct: observation of marker " + std::to_string(observation.id) + ": 'range_m' must be > 0";
    return result;
  }
  const Eigen::Matrix2d& r = observation.covariance;
  if (!isSymmetricPositiveDefinite(r))
  {
    result.reason = "ekf correct: observation of marker " + std::to_string(observation.id) +
                    ": 'covariance' must be finite, symmetric and positive definite";
    return result;
  }
  if (!landmark.allFinite())
  {
    result.reason = "ekf correct: 'landmark' of marker " + std::to_string(observation.id) + " must be finite";
    return result;
  }
  // eq. 5 and the H of eq. 12 from one (dx, dy), with the same expressions as observation::predict (hypot) and
  // observation::jacobian (sqrt), so z-hat and H are theirs bit for bit; hypot serves the coincidence check too.
  // With a camera off base_link they are taken at the camera's pose, H then times d camera / d pose.
  const bool at_base = observation::cameraAtBase(params_.camera_in_base);
  const Pose2D camera = at_base ? pose() : observation::cameraPose(pose(), params_.camera_in_base);
  const double dx = landmark.x() - camera.x;
  const double dy = landmark.y() - camera.y;
  const double expected_range = std::hypot(dx, dy);
  if (expected_range < 1e-6)
  {
    result.reason =
        "ekf correct: estimate coincides with marker " + std::to_string(observation.id) + " (bearing undefined)";
    return result;
  }
  const double expected_bearing = wrapAngle(std::atan2(dy, dx) - camera.theta);
  const Eigen::Vector2d innovation(observation.range_m - expected_range,
                                   wrapAngle(observation.bearing_rad - expected_bearing));
  const double range_sq = dx * dx + dy * dy;
  const double range = std::sqrt(range_sq);
  Eigen::Matrix<double, 2, 3> h;
  h << -dx / range, -dy / range, 0.0, dy / range_sq, -dx / range_sq, -1.0;
  if (!at_base)
  {
    h = (h * observation::cameraPoseJacobian(pose(), params_.camera_in_base)).eval();
  }

  // Sigma H^T serves both S and K (eq. 17).
  const Eigen::Matrix<double, 3, 2> sigma_ht = covariance_ * h.transpose();
  const Eigen::Matrix2d s = h * sigma_ht + r;              // innovation covariance
  const double s_offdiagonal = 0.5 * (s(0, 1) + s(1, 0));  // S is symmetric up to rounding
  const double s_det = s(0, 0) * s(1, 1) - s_offdiagonal * s_offdiagonal;
  if (!(s_det > 0.0 && s(0, 0) > 0.0))
  {
    result.reason =
        "ekf correct: innovation covariance of marker " + std::to_string(observation.id) + " is not positive definite";
    return result;
  }
  Eigen::Matrix2d s_inverse;  // closed form: S is 2x2 symmetric positive definite
  s_inverse << s(1, 1) / s_det, -s_offdiagonal / s_det, -s_offdiagonal / s_det, s(0, 0) / s_det;
  result.mahalanobis_sq = innovation.dot(s_inverse * innovation);
  if (!(result.mahalanobis_sq <= params_.gate_chi2))
  {
    result.status = CorrectionStatus::Gated;
    const bool relocalized = noteGated(observation.id);
    if (gated_reasons_)
    {
      std::ostringstream reason;
      reason << "marker " << observation.id << " gated out: Mahalanobis^2 " << result.mahalanobis_sq << " > "
             << params_.gate_chi2;
      if (relocalized)
      {
        reason << "; " << params_.relocalize_after_gated << " more gated than accepted: covariance x "
               << params_.relocalize_inflation << " to re-localize";
      }
      result.reason = reason.str();
    }
    return result;
  }
  const Eigen::Matrix<double, 3, 2> k = sigma_ht * s_inverse;  // eq. 17: K = Sigma H^T S^-1
  mean_ += k * innovation;                                     // eq. 15
  mean_(2) = wrapAngle(mean_(2));
  // eq. 16 in Joseph form, (I-KH) Sigma (I-KH)^T + K R K^T: stays symmetric positive definite under rounding.
  const Eigen::Matrix3d i_kh = Eigen::Matrix3d::Identity() - k * h;
  const Eigen::Matrix3d joseph = i_kh * covariance_ * i_kh.transpose() + k * r * k.transpose();
  covariance_ = 0.5 * (joseph + joseph.transpose());
  if (gated_streak_ > 0 && --gated_streak_ == 0)
  {
    gated_ids_.clear();
  }
  result.status = CorrectionStatus::Accepted;
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
