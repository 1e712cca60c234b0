#pragma once

// The unicycle command (V m/s, w rad/s) as the bebop_autonomy driver's normalized piloting command, and back.
//
// The driver's bebop/cmd_vel (geometry_msgs/Twist) takes every field in [-1, 1]: linear.x is the pitch angle as a
// fraction of PilotingSettingsMaxTiltCurrent (deg), angular.z the yaw rate as a fraction of
// SpeedSettingsMaxRotationSpeedCurrent (deg/s), counter-clockwise positive (REP-103; the driver flips the sign for
// the SDK). See https://bebop-autonomy.readthedocs.io/en/latest/piloting.html.
//
// Model (needs calibrating on the real drone, docs/real_drone.md): a held pitch of t degrees makes the
// Bebop fly forward at the steady speed V = speed_per_tilt_mps_per_deg * t (drag balancing the tilted thrust:
// V ∝ tan t, within 1 % of linear below 10 degrees). So linear.x = V / (speed_per_tilt * max_tilt) and
// angular.z = w [deg/s] / max_rotation_speed. The tilt really sets an acceleration; the firmware's own velocity
// loop and drag make the steady speed the quantity a slow planar controller can rely on.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"

namespace uav_mdp_nav
{
namespace core
{
/// The drone's settings the scaling depends on. The first and third must equal the values the driver sets on the
/// drone (its parameters of the same meaning); the second is measured.
struct BebopCommandScalingParams
{
  /// The driver's ~PilotingSettingsMaxTiltCurrent (deg, in (0, 45]): linear.x = 1 is this pitch.
  double max_tilt_deg = 10.0;
  /// Steady forward speed per degree of held pitch (m/s per deg, > 0). Calibrate: hold linear.x = c for a few
  /// seconds, read the steady speed v on bebop/odom, set v / (c * max_tilt_deg).
  double speed_per_tilt_mps_per_deg = 0.4;
  /// The driver's ~SpeedSettingsMaxRotationSpeedCurrent (deg/s, in (0, 900]): angular.z = 1 is this yaw rate.
  double max_rotation_speed_deg_s = 100.0;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
  /// Forward speed at linear.x = 1 (m/s).
  double fullTiltSpeedMps() const { return speed_per_tilt_mps_per_deg * max_tilt_deg; }
  /// Yaw rate at angular.z = 1 (rad/s).
  double maxYawRateRadps() const;
};

/// The declaration of BebopCommandScalingParams' fields (common/param_fields.h): the keys of
/// config/bebop_adapter.yaml. The bounds: the Bebop2 accepts tilts up to a few tens of degrees (45 is far beyond
/// indoor use) and the driver's dynamic_reconfigure range of the rotation speed ends at 900 deg/s.
template <typename Visitor>
void visitFields(BebopCommandScalingParams& p, Visitor& v)
{
  v.field(param("max_tilt_deg", "deg", "the driver's PilotingSettingsMaxTiltCurrent: linear.x = 1 is this pitch")
              .inRange(0.0, 45.0, true),
          p.max_tilt_deg);
  v.field(param("speed_per_tilt_mps_per_deg", "m/s/deg", "steady forward speed per degree of held pitch (measured)")
              .positive(),
          p.speed_per_tilt_mps_per_deg);
  v.field(param("max_rotation_speed_deg_s", "deg/s",
                "the driver's SpeedSettingsMaxRotationSpeedCurrent: angular.z = 1 is this yaw rate")
              .inRange(0.0, 900.0, true),
          p.max_rotation_speed_deg_s);
}

/// The driver's normalized command: each in [-1, 1].
struct BebopCommand
{
  double forward = 0.0;  ///< bebop/cmd_vel linear.x: pitch as a fraction of the max tilt, + forward
  double yaw = 0.0;      ///< bebop/cmd_vel angular.z: yaw rate as a fraction of the max rotation speed, + CCW
};

/// A scaled command: what to send, and what clamping did to it.
struct BebopCommandResult
{
  BebopCommand command;            ///< clamped to [-1, 1]; zero (hover) when error is set
  BebopCommand unclamped;          ///< before clamping (zero when error is set)
  bool forward_saturated = false;  ///< |unclamped.forward| > 1
  bool yaw_saturated = false;      ///< |unclamped.yaw| > 1
  std::string error;               ///< non-empty: the input was unusable (names the field), command is zero

  bool saturated() const { return forward_saturated || yaw_saturated; }
};

/// Maps unicycle commands to the driver's normalized commands and back.
class BebopCommandScaling
{
public:
  /// Throws std::invalid_argument when params are invalid.
  explicit BebopCommandScaling(const BebopCommandScalingParams& params);

  /// (V, w) -> normalized, clamped to [-1, 1] with the saturation reported. A NaN/inf V or w gives the zero (hover)
  /// command and an error naming "linear" (V) or "angular" (w).
  BebopCommandResult toNormalized(const Velocity2D& velocity) const;

  /// Normalized -> (V, w) under the same model (not clamped; for tests and logging).
  Velocity2D toPhysical(const BebopCommand& command) const;

  const BebopCommandScalingParams& params() const { return params_; }

private:
  BebopCommandScalingParams params_;
};

}  // namespace core
}  // namespace uav_mdp_nav
