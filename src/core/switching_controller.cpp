#include "uav_mdp_nav/core/switching_controller.h"

#include <sstream>

namespace uav_mdp_nav
{
namespace core
{
std::string ControllerParams::validate() const
{
  const std::pair<const char*, double> positive_fields[] = {
      {"kp1", kp1},
      {"kp2", kp2},
      {"kd1", kd1},
      {"kd2", kd2},
      {"min_compensator_speed_mps", min_compensator_speed_mps},
      {"heading_gain_radps", heading_gain_radps},
      {"heading_shape", heading_shape},
      {"switch_radius_m", switch_radius_m},
      {"approach_radius_m", approach_radius_m},
      {"heading_tolerance_rad", heading_tolerance_rad},
      {"max_linear_speed_mps", max_linear_speed_mps},
      {"max_angular_speed_radps", max_angular_speed_radps},
  };
  std::ostringstream error;
  for (const auto& [name, value] : positive_fields)
  {
    if (!(std::isfinite(value) && value > 0.0))
    {
      error << "controller parameter '" << name << "' must be finite and > 0, got " << value;
      return error.str();
    }
  }
  if (approach_radius_m > switch_radius_m)
  {
    error << "controller parameter 'approach_radius_m' (" << approach_radius_m
          << ") must not exceed 'switch_radius_m' (" << switch_radius_m << ")";
  }
  else if (min_compensator_speed_mps >= max_linear_speed_mps)
  {
    error << "controller parameter 'min_compensator_speed_mps' (" << min_compensator_speed_mps
          << ") must be below 'max_linear_speed_mps' (" << max_linear_speed_mps << ")";
  }
  return error.str();
}

const char* toString(ControlMode mode)
{
  switch (mode)
  {
    case ControlMode::Idle:
      return "IDLE";
    case ControlMode::Dfl:
      return "DFL";
    case ControlMode::Heading:
      return "HEADING";
    case ControlMode::Arrived:
      return "ARRIVED";
  }
  return "UNKNOWN";
}

}  // namespace core
}  // namespace uav_mdp_nav
