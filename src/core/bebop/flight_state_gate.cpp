#include "uav_mdp_nav/core/bebop/flight_state_gate.h"

namespace uav_mdp_nav
{
namespace core
{
std::optional<BebopFlyingState> flyingStateFromCode(int code)
{
  if (code < static_cast<int>(BebopFlyingState::Landed) || code > static_cast<int>(BebopFlyingState::EmergencyLanding))
  {
    return std::nullopt;
  }
  return static_cast<BebopFlyingState>(code);
}

const char* toString(BebopFlyingState state)
{
  switch (state)
  {
    case BebopFlyingState::Landed:
      return "landed";
    case BebopFlyingState::TakingOff:
      return "taking_off";
    case BebopFlyingState::Hovering:
      return "hovering";
    case BebopFlyingState::Flying:
      return "flying";
    case BebopFlyingState::Landing:
      return "landing";
    case BebopFlyingState::Emergency:
      return "emergency";
    case BebopFlyingState::UserTakeoff:
      return "user_takeoff";
    case BebopFlyingState::MotorRamping:
      return "motor_ramping";
    case BebopFlyingState::EmergencyLanding:
      return "emergency_landing";
  }
  return "unknown";
}

bool isAirborne(BebopFlyingState state)
{
  return state == BebopFlyingState::Hovering || state == BebopFlyingState::Flying;
}

bool FlightStateGate::update(int code, double time_s)
{
  const std::optional<BebopFlyingState> state = flyingStateFromCode(code);
  if (!state)
  {
    return false;
  }
  if (state != state_)
  {
    state_ = state;
    since_s_ = time_s;
  }
  return true;
}

}  // namespace core
}  // namespace uav_mdp_nav
