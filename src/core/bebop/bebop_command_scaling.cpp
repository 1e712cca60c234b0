#include "uav_mdp_nav/core/bebop/bebop_command_scaling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
constexpr double kDegPerRad = 180.0 / M_PI;

/// Clamps to [-1, 1]; saturated is set when clamping changed the value.
double clampUnit(double value, bool* saturated)
{
  *saturated = std::abs(value) > 1.0;
  return std::clamp(value, -1.0, 1.0);
}
}  // namespace

std::string BebopCommandScalingParams::validate() const
{
  return checkFields("bebop command scaling parameter", *this).error();
}

double BebopCommandScalingParams::maxYawRateRadps() const
{
  return max_rotation_speed_deg_s / kDegPerRad;
}

BebopCommandScaling::BebopCommandScaling(const BebopCommandScalingParams& params) : params_(params)
{
  const std::string error = params_.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
}

BebopCommandResult BebopCommandScaling::toNormalized(const Velocity2D& velocity) const
{
  BebopCommandResult result;
  if (!std::isfinite(velocity.linear) || !std::isfinite(velocity.angular))
  {
    result.error = std::string("non-finite ") + (!std::isfinite(velocity.linear) ? "linear" : "angular") +
                   " velocity: zero (hover) command";
    return result;
  }
  result.unclamped.forward = velocity.linear / params_.fullTiltSpeedMps();
  result.unclamped.yaw = velocity.angular / params_.maxYawRateRadps();
  result.command.forward = clampUnit(result.unclamped.forward, &result.forward_saturated);
  result.command.yaw = clampUnit(result.unclamped.yaw, &result.yaw_saturated);
  return result;
}

Velocity2D BebopCommandScaling::toPhysical(const BebopCommand& command) const
{
  return {command.forward * params_.fullTiltSpeedMps(), command.yaw * params_.maxYawRateRadps()};
}

}  // namespace core
}  // namespace uav_mdp_nav
