#pragma once

// The drone's flying state as the bebop_autonomy driver reports it, and whether a velocity command may be sent.
//
// The driver publishes bebop/states/ardrone3/PilotingState/FlyingStateChanged (latched, on each change) with the
// Parrot SDK's codes; msg/Ardrone3PilotingStateFlyingStateChanged.msg is that definition, vendored under its own
// name and fields (docs/real_drone.md). Only hovering and flying take piloting commands: before the first report,
// on the ground, taking off, landing and in an emergency the adapter sends the zero command.
#include <optional>

namespace uav_mdp_nav
{
namespace core
{
/// The SDK's flying states, with their codes (Ardrone3PilotingStateFlyingStateChanged.state).
enum class BebopFlyingState
{
  Landed = 0,
  TakingOff = 1,
  Hovering = 2,
  Flying = 3,
  Landing = 4,
  Emergency = 5,
  UserTakeoff = 6,       ///< waiting for the user's throw
  MotorRamping = 7,      ///< fixed wings
  EmergencyLanding = 8,  ///< a defective sensor: the autopilot lands, only yaw is taken
};

/// The state of a code, none for a code outside 0..8.
std::optional<BebopFlyingState> flyingStateFromCode(int code);

/// "landed", "taking_off", "hovering", "flying", "landing", "emergency", "user_takeoff", "motor_ramping",
/// "emergency_landing".
const char* toString(BebopFlyingState state);

/// Hovering or flying: the states in which the drone takes piloting commands.
bool isAirborne(BebopFlyingState state);

/// The latest flying state and since when. Time is an argument (docs/style.md 2).
class FlightStateGate
{
public:
  /// Uses one report; false (and nothing changes) for an unknown code.
  bool update(int code, double time_s);

  /// None before the first report.
  std::optional<BebopFlyingState> state() const { return state_; }

  /// A velocity other than zero may be sent: the last report said hovering or flying.
  bool velocityAllowed() const { return state_ && isAirborne(*state_); }

  /// Seconds since the state last changed (0 before the first report).
  double secondsInState(double time_s) const { return state_ ? time_s - since_s_ : 0.0; }

  /// "no report yet" or the state's name.
  const char* describe() const { return state_ ? toString(*state_) : "no report yet"; }

private:
  std::optional<BebopFlyingState> state_;
  double since_s_ = 0.0;
};

}  // namespace core
}  // namespace uav_mdp_nav
