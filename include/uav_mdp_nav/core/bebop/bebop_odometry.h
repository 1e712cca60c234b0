#pragma once

// The bebop_autonomy driver's odometry as the velocity readings our EKF consumes.
//
// The driver publishes bebop/odom (nav_msgs/Odometry) at about 5 Hz, the rate of the Bebop's state messages: pose
// = its own integration of the velocities in an ENU-aligned `odom` frame (yaw from the attitude, so the frame's x
// is east or north depending on the driver version, not the take-off heading), twist.linear = the velocity rotated
// into base_link (body frame), and twist.angular left zero (bebop_driver_nodelet.cpp, AuxThread). Our
// ekf_localization predicts with twist.linear.x = V (forward) and twist.angular.z = w, each the mean over the
// period ending at the stamp (TimedEkf::addVelocityReading). So the yaw rate has to come from the yaw difference
// of consecutive poses, and V is the mean forward speed of the two readings (trapezoid).
#include <optional>
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"

namespace uav_mdp_nav
{
namespace core
{
/// The frame the driver's twist.linear is expressed in.
enum class OdometryTwistFrame
{
  Body,  ///< child frame (base_link): linear.x forward — bebop_autonomy
  Odom,  ///< the odom frame: rotated into the body frame by the pose's yaw
};

/// Where the yaw rate comes from.
enum class YawRateSource
{
  PoseDifference,  ///< wrapped yaw difference of consecutive readings / their stamp difference — bebop_autonomy
  Twist,           ///< twist.angular.z as given (a driver that fills it)
};

const char* toString(OdometryTwistFrame frame);  ///< "body", "odom"
const char* toString(YawRateSource source);      ///< "pose_difference", "twist"

struct BebopOdometryParams
{
  OdometryTwistFrame twist_frame = OdometryTwistFrame::Body;
  YawRateSource yaw_rate_source = YawRateSource::PoseDifference;
  /// Readings further apart than this (s, > 0) are not differenced: the yaw may have turned by more than half a
  /// turn (at 100 deg/s within 1.8 s) and the mean speed would describe a long unknown flight. The later reading
  /// starts afresh.
  double max_gap_s = 1.0;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of BebopOdometryParams' fields (common/param_fields.h): the keys of config/bebop_adapter.yaml.
template <typename Visitor>
void visitFields(BebopOdometryParams& p, Visitor& v)
{
  v.field(param("odom_twist_frame", "", "the frame of the driver's odom twist: body (bebop_autonomy) or odom")
              .oneOf("body|odom"),
          p.twist_frame);
  v.field(param("yaw_rate_source", "", "pose_difference (bebop_autonomy's twist has none) or twist")
              .oneOf("pose_difference|twist"),
          p.yaw_rate_source);
  v.field(param("max_odom_gap_s", "s", "readings further apart are not differenced").positive(), p.max_gap_s);
}

/// One driver odometry message, planar part.
struct BebopOdometryInput
{
  double time_s = 0.0;           ///< header.stamp
  Pose2D pose;                   ///< pose.pose: x, y and the yaw of the orientation, in the driver's odom frame
  double linear_x_mps = 0.0;     ///< twist.twist.linear.x
  double linear_y_mps = 0.0;     ///< twist.twist.linear.y
  double angular_z_radps = 0.0;  ///< twist.twist.angular.z
};

/// What the EKF gets: the planar pose and the unicycle velocity over the period ending at time_s.
struct OdometryReading
{
  double time_s = 0.0;
  Pose2D pose;                     ///< as given (odom frame), yaw only
  Velocity2D velocity;             ///< V = mean forward speed, w = mean yaw rate over the period
  double lateral_speed_mps = 0.0;  ///< body-frame lateral speed of this reading (the unicycle model ignores it)
  double period_s = 0.0;           ///< time since the previous reading (0 for the first with YawRateSource::Twist)
};

/// Outcome of one driver message.
struct BebopOdometryResult
{
  std::optional<OdometryReading> reading;  ///< none: nothing to publish yet (reason says why)
  std::string reason;                      ///< why there is no reading; "" when there is one
  bool rejected = false;                   ///< the message was bad (non-finite, stamp not increasing): an error
};

/// Turns the driver's odometry messages, in order, into readings. Time is an argument (docs/style.md 2).
class BebopOdometryAdapter
{
public:
  /// Throws std::invalid_argument when params are invalid.
  explicit BebopOdometryAdapter(const BebopOdometryParams& params);

  /// Uses one message. With PoseDifference the first one (and the first after a gap) only starts the differencing.
  /// A non-finite field (named in the reason) or a stamp not after the previous one is rejected, state unchanged.
  BebopOdometryResult update(const BebopOdometryInput& input);

  /// Forgets the previous reading (the next one starts afresh).
  void reset() { previous_.reset(); }

  const BebopOdometryParams& params() const { return params_; }

private:
  struct Sample
  {
    double time_s;
    Pose2D pose;
    double forward_mps;
  };

  BebopOdometryParams params_;
  std::optional<Sample> previous_;
};

}  // namespace core
}  // namespace uav_mdp_nav
