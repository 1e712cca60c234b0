#pragma once

// The localization error the controller acts on during a Monte Carlo rollout. In the real system the switching
// controller is fed the EKF's belief, not the true pose; the belief error (a few cm, correlated in time) is what
// makes a narrow gap risky. Without it the closed loop tracks the hop's line to millimetres and every
// collision-free hop gets p ~ 1 (docs/planning_notes.md, "The estimation-error model").
#include <cmath>
#include <string>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/common/random.h"

namespace uav_mdp_nav
{
namespace core
{
/// A first-order Gauss-Markov (Ornstein-Uhlenbeck) error per axis (x, y, theta): stationary std and correlation
/// time. All stds 0 (the default here) turn it off: the controller sees the true pose.
struct EstimationErrorParams
{
  double position_std_m = 0.0;      ///< stationary std of the x and y error, m
  double heading_std_rad = 0.0;     ///< stationary std of the heading error, rad
  double correlation_time_s = 1.0;  ///< tau: the autocorrelation is exp(-|t - t'| / tau)

  bool enabled() const { return position_std_m > 0.0 || heading_std_rad > 0.0; }
  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of EstimationErrorParams' fields (common/param_fields.h); the estimator's group prefixes them
/// with "belief_" (belief_position_std_m, ...).
template <typename Visitor>
void visitFields(EstimationErrorParams& p, Visitor& v)
{
  v.field(param("position_std_m", "m",
                "belief-error model: stationary std of the x and y error (0 with the "
                "heading's: off)")
              .nonNegative()
              .estimate()
              .cli("--belief-position-std"),
          p.position_std_m);
  v.field(param("heading_std_rad", "rad", "belief-error model: stationary std of the heading error")
              .nonNegative()
              .estimate()
              .cli("--belief-heading-std"),
          p.heading_std_rad);
  v.field(param("correlation_time_s", "s", "belief-error model: correlation time of the error")
              .positive()
              .estimate()
              .cli("--belief-correlation-time"),
          p.correlation_time_s);
}

/// What the planner assumes: somewhat above the EKF's measured belief error on paper_room (position RMSE ~3 cm,
/// heading ~0.008 rad, docs/localization_notes.md), with a 1 s correlation time.
inline EstimationErrorParams planningEstimationError()
{
  EstimationErrorParams params;
  params.position_std_m = 0.05;
  params.heading_std_rad = 0.02;
  params.correlation_time_s = 1.0;
  return params;
}

/// The error process sampled every dt with the exact discretisation of the OU process:
/// e_{k+1} = a e_k + sqrt(1 - a^2) sigma n_k, a = exp(-dt / tau), n_k ~ N(0, 1). It starts in the stationary
/// distribution (e_0 ~ N(0, sigma^2)), so the error has the same std at every step of a rollout.
class GaussMarkovPoseError
{
public:
  GaussMarkovPoseError(const EstimationErrorParams& params, double dt_s)
    : position_std_m_(params.position_std_m), heading_std_rad_(params.heading_std_rad)
  {
    decay_ = std::exp(-dt_s / params.correlation_time_s);
    innovation_scale_ = std::sqrt(1.0 - decay_ * decay_);
  }

  /// Draws e_0 from the stationary distribution.
  void start(RandomSource& rng)
  {
    error_.x = position_std_m_ * rng.standardNormal();
    error_.y = position_std_m_ * rng.standardNormal();
    error_.theta = heading_std_rad_ * rng.standardNormal();
  }

  /// One step of dt.
  void advance(RandomSource& rng)
  {
    error_.x = decay_ * error_.x + innovation_scale_ * position_std_m_ * rng.standardNormal();
    error_.y = decay_ * error_.y + innovation_scale_ * position_std_m_ * rng.standardNormal();
    error_.theta = decay_ * error_.theta + innovation_scale_ * heading_std_rad_ * rng.standardNormal();
  }

  /// The pose the controller believes: true pose + e, heading wrapped.
  Pose2D belief(const Pose2D& true_pose) const
  {
    return {true_pose.x + error_.x, true_pose.y + error_.y, wrapAngle(true_pose.theta + error_.theta)};
  }

  const Pose2D& error() const { return error_; }

private:
  double position_std_m_;
  double heading_std_rad_;
  double decay_ = 0.0;
  double innovation_scale_ = 0.0;
  Pose2D error_{0.0, 0.0, 0.0};
};

}  // namespace core
}  // namespace uav_mdp_nav
