#include "uav_mdp_nav/ros/observation_conversions.h"

#include <cmath>

namespace uav_mdp_nav
{
uav_mdp_nav::MarkerObservation toMsg(const core::MarkerObservation& observation)
{
  uav_mdp_nav::MarkerObservation msg;
  msg.id = static_cast<std::uint32_t>(observation.id);
  msg.range_m = observation.range_m;
  msg.bearing_rad = observation.bearing_rad;
  msg.incidence_rad = observation.incidence_rad;
  for (int row = 0; row < 2; ++row)
  {
    for (int col = 0; col < 2; ++col)
    {
      msg.covariance[2 * row + col] = observation.covariance(row, col);
    }
  }
  return msg;
}

core::MarkerObservation fromMsg(const uav_mdp_nav::MarkerObservation& msg)
{
  core::MarkerObservation observation;
  observation.id = static_cast<int>(msg.id);
  observation.range_m = msg.range_m;
  observation.bearing_rad = msg.bearing_rad;
  observation.incidence_rad = msg.incidence_rad;
  observation.covariance << msg.covariance[0], msg.covariance[1], msg.covariance[2], msg.covariance[3];
  return observation;
}

std::string firstNonFiniteField(const uav_mdp_nav::MarkerObservation& msg)
{
  if (!std::isfinite(msg.range_m))
  {
    return "range_m";
  }
  if (!std::isfinite(msg.bearing_rad))
  {
    return "bearing_rad";
  }
  if (!std::isfinite(msg.incidence_rad))
  {
    return "incidence_rad";
  }
  for (std::size_t i = 0; i < msg.covariance.size(); ++i)
  {
    if (!std::isfinite(msg.covariance[i]))
    {
      return "covariance[" + std::to_string(i) + "]";
    }
  }
  return {};
}

}  // namespace uav_mdp_nav
