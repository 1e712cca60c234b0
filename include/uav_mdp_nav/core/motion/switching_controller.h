#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"

namespace uav_mdp_nav
{
namespace core
{
/// Gains and limits of the switching controller (paper Sec. II-C, III-C). Defaults are the shipped ones.
struct ControllerParams
{
  // DFL, eq. 19. Equal, critically damped gains (kd^2 = 4 kp): the first printed condition holds with both sides
  // zero; the printed kp = 0.3, kd = 0.4 violate the printed conditions and are not used (errata E12).
  double kp1 = 0.5;
  double kp2 = 0.5;
  double kd1 = 1.4142135623730951;
  double kd2 = 1.4142135623730951;
  /// Floor on |xi| (the DFL compensator state, which w divides by, eq. 18); Oriolo et al. 2002 start it non-zero.
  double min_compensator_speed_mps = 0.02;

  // Heading controller, eq. 9 with the stable sign: w = -K_theta * tanh(k_theta * theta_err).
  double heading_gain_radps = 0.5;  ///< K_theta: the largest yaw rate the heading controller asks for
  double heading_shape = 2.0;       ///< k_theta, 1/rad: slope of tanh; K_theta*k_theta is the linear rate near 0

  double switch_radius_m = 0.1;  ///< epsilon of eq. 7: beyond it DFL always drives
  /// DFL hands over to the heading controller only once e_p < approach_radius_m (<= epsilon); the heading
  /// controller keeps control while e_p < epsilon. The band between is hysteresis: the drone stops well inside
  /// epsilon, and hover drift near the boundary cannot make the modes chatter. approach = epsilon is eq. 7 exactly.
  double approach_radius_m = 0.05;
  double heading_tolerance_rad = 0.01;   ///< |heading error| below which the target counts as reached
  double max_linear_speed_mps = 0.4;     ///< |V| <= 0.4 m/s (Sec. III-C)
  double max_angular_speed_radps = 0.5;  ///< |w| <= 0.5 rad/s

  /// Empty when valid, otherwise a message naming the bad field and its value.
  std::string validate() const;
};

/// The declaration of ControllerParams' fields (common/param_fields.h): the keys of config/switching_controller.yaml.
template <typename Visitor>
void visitFields(ControllerParams& p, Visitor& v)
{
  v.field(param("kp1", "1/s^2", "DFL proportional gain along x, eq. 19").positive().estimate(), p.kp1);
  v.field(param("kp2", "1/s^2", "DFL proportional gain along y, eq. 19").positive().estimate(), p.kp2);
  v.field(param("kd1", "1/s", "DFL derivative gain along x, eq. 19").positive().estimate(), p.kd1);
  v.field(param("kd2", "1/s", "DFL derivative gain along y, eq. 19").positive().estimate(), p.kd2);
  v.field(param("min_compensator_speed_mps", "m/s",
                "floor on |xi|, the DFL compensator state w divides by (eq. 18); below max_linear_speed_mps")
              .positive()
              .estimate(),
          p.min_compensator_speed_mps);
  v.field(param("heading_gain_radps", "rad/s", "K_theta of eq. 9: the largest yaw rate the heading law asks for")
              .positive()
              .estimate(),
          p.heading_gain_radps);
  v.field(param("heading_shape", "1/rad", "k_theta of eq. 9: slope of the tanh").positive().estimate(),
          p.heading_shape);
  v.field(param("switch_radius_m", "m", "epsilon of eq. 7: beyond it DFL always drives").positive().estimate(),
          p.switch_radius_m);
  v.field(param("approach_radius_m", "m",
                "DFL hands over to the heading law below this (<= switch_radius_m; the band is hysteresis)")
              .positive()
              .estimate(),
          p.approach_radius_m);
  v.field(param("heading_tolerance_rad", "rad", "heading error below which the target counts as reached")
              .positive()
              .estimate(),
          p.heading_tolerance_rad);
  v.field(
      param("max_linear_speed_mps", "m/s", "|V| limit (Sec. III-C); also A*'s heuristic speed").positive().estimate(),
      p.max_linear_speed_mps);
  v.field(param("max_angular_speed_radps", "rad/s", "|w| limit (Sec. III-C)").positive().estimate(),
          p.max_angular_speed_radps);
}

/// Which law produced a command (eq. 7), or why there is none.
enum class ControlMode : std::uint8_t
{
  Idle = 0,     ///< no target
  Dfl = 1,      ///< dynamic feedback linearization, e_p >= epsilon
  Heading = 2,  ///< heading controller, e_p < epsilon
  Arrived = 3,  ///< e_p < epsilon and heading error within tolerance: hold still
};
const char* toString(ControlMode mode);

/// Errors of a pose with respect to a target, expressed in the target frame (eq. 8).
struct TargetError
{
  double x = 0.0;         ///< x-breve, m
  double y = 0.0;         ///< y-breve, m
  double theta = 0.0;     ///< theta-breve, rad, wrapped
  double position = 0.0;  ///< e_p, m (eq. 7)
};

/// targetError with cos and sin of target.theta given: a flight's target is fixed, so the hot loop computes them
/// once (the result is bit-identical to the overload below).
inline TargetError targetError(const Pose2D& pose, const Pose2D& target, double c, double s)
{
  const double dx = pose.x - target.x;
  const double dy = pose.y - target.y;
  TargetError error;
  error.x = c * dx + s * dy;  // eq. 8: R(v_theta)^-1 (p - v)
  error.y = -s * dx + c * dy;
  error.theta = wrapAngle(pose.theta - target.theta);
  error.position = std::sqrt(dx * dx + dy * dy);
  return error;
}

inline TargetError targetError(const Pose2D& pose, const Pose2D& target)
{
  return targetError(pose, target, std::cos(target.theta), std::sin(target.theta));
}

/// A command with the mode and errors it was computed from.
struct ControlOutput
{
  Velocity2D command;
  ControlMode mode = ControlMode::Idle;
  TargetError error;
};

/// Dynamic feedback linearization of the unicycle (Oriolo, De Luca, Vendittelli 2002; paper eqs. 8, 18, 19). The
/// compensator state xi is the commanded forward speed; it is kept out of the band |xi| < min speed, where the
/// decoupling matrix is singular, never changes sign there, and is clamped to the speed limit (anti-windup).
class DflController
{
public:
  explicit DflController(const ControllerParams& params) : params_(params) {}

  /// Restarts the compensator for a new target: xi = +-min speed, forward if the target lies ahead.
  void reset(const Pose2D& pose, const Pose2D& target)
  {
    const double ahead = (target.x - pose.x) * std::cos(pose.theta) + (target.y - pose.y) * std::sin(pose.theta);
    xi_ = ahead >= 0.0 ? params_.min_compensator_speed_mps : -params_.min_compensator_speed_mps;
  }

  /// One control step of length dt (s) from the target-frame error; returns saturated (V, w).
  Velocity2D compute(const TargetError& error, double dt)
  {
    const double c = std::cos(error.theta);
    const double s = std::sin(error.theta);
    const double u1 = -params_.kp1 * error.x - params_.kd1 * xi_ * c;  // eq. 19, x-breve-dot = xi cos(theta)
    const double u2 = -params_.kp2 * error.y - params_.kd2 * xi_ * s;
    const double angular = (u2 * c - u1 * s) / xi_;  // eq. 18, divides by V_{k-1}
    const double acceleration = u1 * c + u2 * s;
    double xi_next = xi_ + acceleration * dt;  // eq. 18
    if (std::abs(xi_next) < params_.min_compensator_speed_mps)
    {
      // Never cross the singular band: hold the floor in the current direction and let w turn the drone round
      // (a jump to the far side makes V and w flip sign every step, a chattering standstill).
      xi_next = std::copysign(params_.min_compensator_speed_mps, xi_);
    }
    xi_ = clamp(xi_next, params_.max_linear_speed_mps);
    return {xi_, clamp(angular, params_.max_angular_speed_radps)};
  }

  double compensatorSpeed() const { return xi_; }

private:
  static double clamp(double value, double limit) { return value > limit ? limit : (value < -limit ? -limit : value); }

  ControllerParams params_;
  double xi_ = 0.0;
};

/// The heading controller of eq. 9 with the stable sign (errata E8): V = 0, w = -K_theta tanh(k_theta theta-breve).
/// With L = theta-breve^2 / 2, dL/dt = -K_theta theta-breve tanh(k_theta theta-breve) <= 0.
inline Velocity2D headingControl(const ControllerParams& params, const TargetError& error)
{
  double angular = -params.heading_gain_radps * std::tanh(params.heading_shape * error.theta);
  if (angular > params.max_angular_speed_radps)
  {
    angular = params.max_angular_speed_radps;
  }
  else if (angular < -params.max_angular_speed_radps)
  {
    angular = -params.max_angular_speed_radps;
  }
  return {0.0, angular};
}

/// The switching controller of eq. 7: DFL while e_p >= epsilon, the heading controller inside, and Arrived (zero
/// command) once the heading error is within tolerance. DFL hands over at approach_radius_m (hysteresis, see
/// ControllerParams). Arrived is left when e_p >= epsilon or the heading error exceeds twice the tolerance, so
/// noise at a threshold does not make the mode chatter.
class SwitchingController
{
public:
  explicit SwitchingController(const ControllerParams& params) : params_(params), dfl_(params) {}

  /// Sets a new target; the DFL compensator restarts from the current pose.
  void setTarget(const Pose2D& target, const Pose2D& current_pose)
  {
    target_ = target;
    target_cos_ = std::cos(target.theta);
    target_sin_ = std::sin(target.theta);
    has_target_ = true;
    mode_ = ControlMode::Idle;
    dfl_.reset(current_pose, target);
  }
  void clearTarget()
  {
    has_target_ = false;
    mode_ = ControlMode::Idle;
  }

  /// One control step of length dt (s) from the current pose estimate.
  ControlOutput update(const Pose2D& pose, double dt)
  {
    ControlOutput out;
    if (!has_target_)
    {
      mode_ = ControlMode::Idle;
      return out;
    }
    out.error = targetError(pose, target_, target_cos_, target_sin_);
    const bool approaching = mode_ == ControlMode::Idle || mode_ == ControlMode::Dfl;
    const double handover_radius_m = approaching ? params_.approach_radius_m : params_.switch_radius_m;
    if (out.error.position >= handover_radius_m)
    {
      if (mode_ != ControlMode::Dfl)
      {
        dfl_.reset(pose, target_);  // the drone was holding still: restart the compensator
      }
      mode_ = ControlMode::Dfl;
      out.command = dfl_.compute(out.error, dt);
    }
    else
    {
      const double heading_band =
          mode_ == ControlMode::Arrived ? 2.0 * params_.heading_tolerance_rad : params_.heading_tolerance_rad;
      mode_ = std::abs(out.error.theta) < heading_band ? ControlMode::Arrived : ControlMode::Heading;
      if (mode_ == ControlMode::Heading)
      {
        out.command = headingControl(params_, out.error);
      }
    }
    out.mode = mode_;
    return out;
  }

  ControlMode mode() const { return mode_; }
  bool hasTarget() const { return has_target_; }
  const Pose2D& target() const { return target_; }
  const ControllerParams& params() const { return params_; }

private:
  ControllerParams params_;
  DflController dfl_;
  Pose2D target_;
  double target_cos_ = 1.0;  ///< cos and sin of target_.theta, computed once per target
  double target_sin_ = 0.0;
  bool has_target_ = false;
  ControlMode mode_ = ControlMode::Idle;
};

}  // namespace core
}  // namespace uav_mdp_nav
