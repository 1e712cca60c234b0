#include "uav_mdp_nav/core/bebop/bebop_odometry.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// Name of the first non-finite field of the message, or empty.
std::string firstNonFinite(const BebopOdometryInput& input)
{
  const std::pair<const char*, double> fields[] = {{"header.stamp", input.time_s},
                                                   {"pose.pose.position.x", input.pose.x},
                                                   {"pose.pose.position.y", input.pose.y},
                                                   {"pose.pose.orientation (yaw)", input.pose.theta},
                                                   {"twist.twist.linear.x", input.linear_x_mps},
                                                   {"twist.twist.linear.y", input.linear_y_mps},
                                                   {"twist.twist.angular.z", input.angular_z_radps}};
  for (const auto& [name, value] : fields)
  {
    if (!std::isfinite(value))
    {
      return name;
    }
  }
  return {};
}
}  // namespace

const char* toString(OdometryTwistFrame frame)
{
  return frame == OdometryTwistFrame::Body ? "body" : "odom";
}

const char* toString(YawRateSource source)
{
  return source == YawRateSource::PoseDifference ? "pose_difference" : "twist";
}

std::string BebopOdometryParams::validate() const
{
  return checkFields("bebop odometry parameter", *this).error();
}

BebopOdometryAdapter::BebopOdometryAdapter(const BebopOdometryParams& params) : params_(params)
{
  const std::string error = params_.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
}

BebopOdometryResult BebopOdometryAdapter::update(const BebopOdometryInput& input)
{
  BebopOdometryResult result;
  const std::string bad = firstNonFinite(input);
  if (!bad.empty())
  {
    result.rejected = true;
    result.reason = "non-finite " + bad;
    return result;
  }
  if (previous_ && input.time_s <= previous_->time_s)
  {
    std::ostringstream reason;
    reason << "stamp " << input.time_s << " s is not after the previous reading's " << previous_->time_s << " s";
    result.rejected = true;
    result.reason = reason.str();
    return result;
  }

  // The body-frame velocity: bebop_autonomy already rotates it into base_link; an odom-frame twist is rotated by
  // the inverse of the yaw.
  double forward = input.linear_x_mps, lateral = input.linear_y_mps;
  if (params_.twist_frame == OdometryTwistFrame::Odom)
  {
    const double c = std::cos(input.pose.theta), s = std::sin(input.pose.theta);
    forward = c * input.linear_x_mps + s * input.linear_y_mps;
    lateral = -s * input.linear_x_mps + c * input.linear_y_mps;
  }
  const Sample current{input.time_s, {input.pose.x, input.pose.y, wrapAngle(input.pose.theta)}, forward};

  const bool has_period = previous_ && input.time_s - previous_->time_s <= params_.max_gap_s;
  if (!has_period && params_.yaw_rate_source == YawRateSource::PoseDifference)
  {
    result.reason = previous_ ? "gap since the previous reading longer than max_gap_s: the yaw-rate difference "
                                "starts afresh"
                              : "first reading: starts the yaw-rate difference";
    previous_ = current;
    return result;
  }

  OdometryReading reading;
  reading.time_s = current.time_s;
  reading.pose = current.pose;
  reading.lateral_speed_mps = lateral;
  if (has_period)
  {
    reading.period_s = current.time_s - previous_->time_s;
    reading.velocity.linear = 0.5 * (previous_->forward_mps + current.forward_mps);  // mean over the period
  }
  else
  {
    reading.velocity.linear = current.forward_mps;
  }
  reading.velocity.angular = params_.yaw_rate_source == YawRateSource::PoseDifference
                                 ? wrapAngle(current.pose.theta - previous_->pose.theta) / reading.period_s
                                 : input.angular_z_radps;
  previous_ = current;
  result.reading = reading;
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
