#include "uav_mdp_nav/core/motion/switching_controller.h"

#include <sstream>

#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
std::string ControllerParams::validate() const
{
  return checkFields("controller parameter", *this)
      .require(approach_radius_m <= switch_radius_m, "'approach_radius_m' must not exceed 'switch_radius_m'")
      .require(min_compensator_speed_mps < max_linear_speed_mps,
               "'min_compensator_speed_mps' must be below 'max_linear_speed_mps'")
      .error();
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
