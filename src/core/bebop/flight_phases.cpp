#include "uav_mdp_nav/core/bebop/flight_phases.h"

namespace uav_mdp_nav
{
namespace core
{
const char* toString(FlightPhase phase)
{
  switch (phase)
  {
    case FlightPhase::WaitingForDriver:
      return "waiting_for_driver";
    case FlightPhase::OnGround:
      return "on_ground";
    case FlightPhase::TakingOff:
      return "taking_off";
    case FlightPhase::Airborne:
      return "airborne";
    case FlightPhase::Landing:
      return "landing";
    case FlightPhase::Landed:
      return "landed";
    case FlightPhase::Emergency:
      return "emergency";
  }
  return "unknown";
}

void FlightPhases::onFlyingState(BebopFlyingState state)
{
  switch (state)
  {
    case BebopFlyingState::Landed:
      // A take-off just sent is not undone by the report that still says landed.
      if (phase_ != FlightPhase::TakingOff)
      {
        phase_ = was_airborne_ ? FlightPhase::Landed : FlightPhase::OnGround;
      }
      break;
    case BebopFlyingState::TakingOff:
    case BebopFlyingState::UserTakeoff:
    case BebopFlyingState::MotorRamping:
      phase_ = FlightPhase::TakingOff;
      break;
    case BebopFlyingState::Hovering:
    case BebopFlyingState::Flying:
      was_airborne_ = true;
      // Still airborne after bebop/land (the driver's report lags): the landing stays the phase.
      if (phase_ != FlightPhase::Landing)
      {
        phase_ = FlightPhase::Airborne;
      }
      break;
    case BebopFlyingState::Landing:
    case BebopFlyingState::EmergencyLanding:
      was_airborne_ = true;
      phase_ = FlightPhase::Landing;
      break;
    case BebopFlyingState::Emergency:
      phase_ = FlightPhase::Emergency;
      break;
  }
}

void FlightPhases::onTakeoffSent()
{
  if (phase_ == FlightPhase::WaitingForDriver || phase_ == FlightPhase::OnGround || phase_ == FlightPhase::Landed)
  {
    phase_ = FlightPhase::TakingOff;
  }
}

void FlightPhases::onLandSent(const std::string& reason)
{
  land_reason_ = reason;
  if (phase_ == FlightPhase::TakingOff || phase_ == FlightPhase::Airborne)
  {
    phase_ = FlightPhase::Landing;
  }
}

std::string FlightPhases::describe() const
{
  std::string text = toString(phase_);
  if ((phase_ == FlightPhase::Landing || phase_ == FlightPhase::Landed) && !land_reason_.empty())
  {
    text += " (" + land_reason_ + ")";
  }
  return text;
}

}  // namespace core
}  // namespace uav_mdp_nav
