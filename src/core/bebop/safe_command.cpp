#include "uav_mdp_nav/core/bebop/safe_command.h"

namespace uav_mdp_nav
{
namespace core
{
SafeCommand safeCommand(const MuxSelection& selection, const FlightStateGate& flight, const EstopLatch& estop)
{
  SafeCommand result;
  result.source = selection.source;
  if (estop.engaged())
  {
    result.held = "e-stop latched";
  }
  else if (!flight.velocityAllowed())
  {
    result.held = std::string("not airborne (") + flight.describe() + ")";
  }
  else
  {
    result.command = selection.command;
  }
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
