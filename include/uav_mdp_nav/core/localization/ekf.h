#pragma once

#include <string>
#include <vector>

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
  /// Re-localization: when the gated corrections outnumber the accepted ones by relocalize_after_gated (each gated
  /// one counts +1, each accepted one -1, never below 0; 0 = never) and come from at least relocalize_min_markers
  /// distinct markers, the estimate is taken to be lost rather than the markers wrong, and the covariance is
  /// multiplied by relocalize_inflation so that the next observations pull it back. Counting net of the accepted
  /// ones, a filter that a few markers keep on a wrong pose while the others are gated is not locked there; one wrong
  /// marker, however often seen, cannot trigger it.
  int relocalize_after_gated = 10;
  int relocalize_min_markers = 2;
  double relocalize_inflation = 4.0;
  /// The camera's planar pose in base_link (observation::cameraPose): observations are range and bearing from it.
  /// Not a key of config/ekf_localization.yaml: the nodes take it from tf (`camera_mount_frame`, docs/frames.md);
  /// zero (default): the camera at base_link.
  Pose2D camera_in_base;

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
  v.field(param("relocalize_after_gated", "",
                "gated corrections net of accepted ones that inflate the covariance (0 = never)")
              .atLeast(0)
              .estimate(),
          p.relocalize_after_gated);
  v.field(param("relocalize_min_markers", "", "distinct markers those gated corrections must come from")
              .atLeast(1)
              .estimate(),
          p.relocalize_min_markers);
  v.field(
      param("relocalize_inflation", "", "factor on the covariance when re-localizing (> 1)").atLeast(1.0).estimate(),
      p.relocalize_inflation);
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

  /// Whether correct() words a gated correction's reason (true, the default). The Monte Carlo rollouts count the
  /// statuses only and turn it off: formatting the message costs more than the correction itself.
  void setGatedReasons(bool on) { gated_reasons_ = on; }

  bool initialized() const { return initialized_; }
  Pose2D pose() const { return {mean_(0), mean_(1), mean_(2)}; }
  const Eigen::Vector3d& mean() const { return mean_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  const EkfParams& params() const { return params_; }
  /// How often the covariance was inflated because the corrections stayed gated.
  long relocalizations() const { return relocalizations_; }

private:
  /// Counts a gated correction of marker id; inflates the covariance when they add up to a lost estimate.
  bool noteGated(int id);

  EkfParams params_;
  bool initialized_ = false;
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Identity();
  int gated_streak_ = 0;        ///< gated corrections net of accepted ones, >= 0
  std::vector<int> gated_ids_;  ///< distinct markers of the streak, up to relocalize_min_markers
  long relocalizations_ = 0;
  bool gated_reasons_ = true;
};

}  // namespace core
}  // namespace uav_mdp_nav
