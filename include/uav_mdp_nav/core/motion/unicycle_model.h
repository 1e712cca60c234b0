#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/common/random.h"

namespace uav_mdp_nav
{
namespace core
{
/// When the motion noise (n_v, n_w) is drawn.
enum class NoiseMode
{
  PerStep,     ///< eq. 3: a fresh sample every step, a Brownian disturbance (default; what the EKF assumes)
  PerRollout,  ///< Algorithm 1: one sample per rollout, applied as a constant velocity bias
};

/// Parameters of the motion noise covariance, eq. 4: std = eta * |u| + sigma_b (|u|: errata E4).
struct MotionNoiseParams
{
  double eta_v = 0.1;     ///< proportional part for V (unitless)
  double eta_w = 0.1;     ///< proportional part for w (unitless); the paper uses one eta for both
  double sigma_v = 0.01;  ///< base std of n_v, m/s
  double sigma_w = 0.01;  ///< base std of n_w, rad/s
  NoiseMode mode = NoiseMode::PerStep;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// Parses "per_step" / "per_rollout"; returns false on anything else.
bool parseNoiseMode(const std::string& text, NoiseMode* mode);
const char* toString(NoiseMode mode);

/// The declaration of MotionNoiseParams' fields (common/param_fields.h).
template <typename Visitor>
void visitFields(MotionNoiseParams& p, Visitor& v)
{
  v.field(param("eta_v", "", "eq. 4: std(n_v) grows by this per m/s of |V|").nonNegative().estimate(), p.eta_v);
  v.field(param("eta_w", "", "eq. 4: std(n_w) grows by this per rad/s of |w|").nonNegative().estimate(), p.eta_w);
  v.field(param("sigma_v", "m/s", "eq. 4: base std of n_v").nonNegative().estimate(), p.sigma_v);
  v.field(param("sigma_w", "rad/s", "eq. 4: base std of n_w").nonNegative().estimate(), p.sigma_w);
  v.field(param("noise_mode", "", "per_step (eq. 3: a draw every step) or per_rollout (one per rollout)")
              .oneOf("per_step|per_rollout")
              .estimate(),
          p.mode);
}

/// The unicycle kinematics of eq. 3 and its Jacobians. One model serves the simulator, the EKF and the Monte
/// Carlo rollouts (docs/style.md 3).
namespace unicycle
{
/// eq. 3 with the noise folded into the velocity: V*dt + n_v*sqrt(dt) = (V + n_v/sqrt(dt))*dt, so a noisy step
/// is a noise-free step with an "effective" velocity (see NoisyUnicycle). The heading is wrapped to [-pi, pi).
/// cos and sin of a pose's heading, taken once by a caller that needs several of the functions below at one pose
/// (the EKF's prediction: the mean, A and G).
struct HeadingTrig
{
  double cos;
  double sin;
};
inline HeadingTrig headingTrig(const Pose2D& pose)
{
  return {std::cos(pose.theta), std::sin(pose.theta)};
}

/// propagate(pose, velocity, dt) with the heading's trig given (trig = headingTrig(pose)).
inline Pose2D propagate(const Pose2D& pose, const HeadingTrig& trig, const Velocity2D& velocity, double dt)
{
  const double distance = velocity.linear * dt;
  return {pose.x + distance * trig.cos, pose.y + distance * trig.sin, wrapAngle(pose.theta + velocity.angular * dt)};
}

inline Pose2D propagate(const Pose2D& pose, const Velocity2D& velocity, double dt)
{
  return propagate(pose, headingTrig(pose), velocity, dt);
}

/// Standard deviations of (n_v, n_w) for a command, eq. 4 (with |V|, |w|).
inline Velocity2D noiseStd(const MotionNoiseParams& params, const Velocity2D& command)
{
  return {params.eta_v * std::abs(command.linear) + params.sigma_v,
          params.eta_w * std::abs(command.angular) + params.sigma_w};
}

/// Q of eq. 4.
Eigen::Matrix2d noiseCovariance(const MotionNoiseParams& params, const Velocity2D& command);

/// A = df/dX at (pose, velocity), eq. 12 with the sign the paper drops: dx'/dtheta = -V*dt*sin(theta).
Eigen::Matrix3d stateJacobian(const Pose2D& pose, const Velocity2D& velocity, double dt);
/// The same with the heading's trig given (trig = headingTrig(pose)).
Eigen::Matrix3d stateJacobian(const HeadingTrig& trig, const Velocity2D& velocity, double dt);

/// df/du: the Jacobian with respect to the command (V, w).
Eigen::Matrix<double, 3, 2> inputJacobian(const Pose2D& pose, double dt);

/// G = df/d(n_v, n_w) = [sqrt(dt) cos(theta) 0; sqrt(dt) sin(theta) 0; 0 sqrt(dt)] (errata E3: the printed 3x5 G
/// is not usable).
Eigen::Matrix<double, 3, 2> noiseJacobian(const Pose2D& pose, double dt);
/// The same with the heading's trig given (trig = headingTrig(pose)).
Eigen::Matrix<double, 3, 2> noiseJacobian(const HeadingTrig& trig, double dt);
}  // namespace unicycle

/// Draws the motion noise of eqs. 3-4 and turns a command into the velocity the drone really flies.
class NoisyUnicycle
{
public:
  explicit NoisyUnicycle(const MotionNoiseParams& params) : params_(params) {}

  /// Starts a new rollout: in PerRollout mode this draws the rollout's standard-normal noise once.
  void startRollout(RandomSource& rng)
  {
    rollout_z_v_ = rng.standardNormal();
    rollout_z_w_ = rng.standardNormal();
  }

  /// The velocity actually flown during a step of dt under command: eq. 3's noise folded into the velocity.
  Velocity2D actualVelocity(const Velocity2D& command, double dt, RandomSource& rng) const
  {
    const Velocity2D std_dev = unicycle::noiseStd(params_, command);
    if (params_.mode == NoiseMode::PerStep)
    {
      // n ~ N(0, std^2) enters as n*sqrt(dt) per step, i.e. as n/sqrt(dt) in the velocity.
      const double scale = 1.0 / std::sqrt(dt);
      return {command.linear + rng.standardNormal() * std_dev.linear * scale,
              command.angular + rng.standardNormal() * std_dev.angular * scale};
    }
    // A constant bias: eq. 3's sqrt(dt) with a constant n would make the outcome depend on the step size.
    return {command.linear + rollout_z_v_ * std_dev.linear, command.angular + rollout_z_w_ * std_dev.angular};
  }

  /// One noisy step of eq. 3.
  Pose2D step(const Pose2D& pose, const Velocity2D& command, double dt, RandomSource& rng) const
  {
    return unicycle::propagate(pose, actualVelocity(command, dt, rng), dt);
  }

  const MotionNoiseParams& params() const { return params_; }

private:
  MotionNoiseParams params_;
  double rollout_z_v_ = 0.0;
  double rollout_z_w_ = 0.0;
};

}  // namespace core
}  // namespace uav_mdp_nav
