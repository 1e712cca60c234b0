#pragma once

// The command the adapter sends: the mux's choice, unless the e-stop is latched or the drone is not airborne
// (hovering or flying), in which case the zero command.
#include <string>

#include "uav_mdp_nav/core/bebop/command_mux.h"
#include "uav_mdp_nav/core/bebop/estop_latch.h"
#include "uav_mdp_nav/core/bebop/flight_state_gate.h"

namespace uav_mdp_nav
{
namespace core
{
struct SafeCommand
{
  BebopCommand command;                        ///< what to send on bebop/cmd_vel
  CommandSource source = CommandSource::None;  ///< the mux's choice (also when held)
  std::string held;                            ///< non-empty: why the mux's command is replaced by zero
};

SafeCommand safeCommand(const MuxSelection& selection, const FlightStateGate& flight, const EstopLatch& estop);

}  // namespace core
}  // namespace uav_mdp_nav
