#pragma once

#include <string>

#include <Eigen/Core>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"

namespace uav_mdp_nav
{
namespace core
{
/// Settings of the EKF localizer.
struct EkfParams
{
  MotionNoiseParams motion_noise;  ///< Q of eq. 4 used in the prediction
  /// Mahalanobis gate on the innovation: chi-square quantile for 2 dof (9.21 = 99%); larger ones are outliers.
  double gate_chi2 = 9.21;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of EkfParams' fields (common/param_fields.h): the keys of config/ekf_localization.yaml.
template <typename Visitor>
void visitFields(EkfParams& p, Visitor& v)
{
  v.group("", p.motion_noise);
  v.field(param("gate_chi2", "", "Mahalanobis gate on each innovation (chi-square, 2 dof; 9.21 = 99%)")
              .positive()
              .estimate(),
          p.gate_chi2);
}

/// What became of one correction.
enum class CorrectionStatus
{
  Accepted,  ///< fused into the estimate
  Gated,     ///< innovation beyond the Mahalanobis gate: an outlier, not fused
  Rejected,  ///< invalid input (NaN, inf, bad covariance) or filter not initialized: not fused
};
const char* toString(CorrectionStatus status);

/// Outcome of a correction, with the reason when it was not fused.
struct CorrectionResult
{
  CorrectionStatus status = CorrectionStatus::Rejected;
  double mahalanobis_sq = 0.0;  ///< nu^T S^-1 nu
  std::string reason;           ///< empty when accepted
};

/// EKF on the pose (x, y, theta) with the unicycle of eq. 3 and range/bearing to known markers (eq. 5), following
/// the paper's eqs. 13-17 as corrected in docs/errata.md (E1-E3) and Thrun et al., Probabilistic Robotics, Table 7.2.
/// Time is an argument: the filter never reads a clock.
class EkfLocalizer
{
public:
  explicit EkfLocalizer(const EkfParams& params);

  /// Sets the estimate; returns a reason (and leaves the filter unchanged) on a non-finite pose or a covariance that
  /// is not symmetric positive definite, else an empty string.
  std::string initialize(const Pose2D& pose, const Eigen::Matrix3d& covariance);

  /// Prediction over dt seconds under velocity u (eqs. 13-14 with the nonlinear f of eq. 3). Returns a reason and
  /// leaves the estimate unchanged on non-finite or negative input, else an empty string.
  std::string predict(const Velocity2D& velocity, double dt);

  /// Correction with one marker observation at a known landmark position (eqs. 15-17); gated and Joseph-form.
  CorrectionResult correct(const MarkerObservation& observation, const Eigen::Vector2d& landmark);

  bool initialized() const { return initialized_; }
  Pose2D pose() const { return {mean_(0), mean_(1), mean_(2)}; }
  const Eigen::Vector3d& mean() const { return mean_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  const EkfParams& params() const { return params_; }

private:
  EkfParams params_;
  bool initialized_ = false;
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Identity();
};

}  // namespace core
}  // namespace uav_mdp_nav
