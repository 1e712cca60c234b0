#pragma once

// Take-off and landing as phases of a mission on the Bebop: what the adapter asked for (bebop/takeoff,
// bebop/land and why) combined with what the driver reports (FlightStateGate's states), for /diagnostics and the
// adapter's bebop/flight_phase topic. The mission's flight runs in `airborne`; before it the drone waits for the
// driver, stands on the ground or takes off; after it lands (low battery, e-stop, mission end, shutdown).
#include <string>

#include "uav_mdp_nav/core/bebop/flight_state_gate.h"

namespace uav_mdp_nav
{
namespace core
{
enum class FlightPhase
{
  WaitingForDriver,  ///< no flying-state report yet
  OnGround,          ///< landed, never airborne yet
  TakingOff,         ///< bebop/takeoff sent, or the driver reports taking off
  Airborne,          ///< hovering or flying: velocity commands are sent
  Landing,           ///< bebop/land sent, or the driver reports landing
  Landed,            ///< landed after a flight
  Emergency,         ///< the driver reports an emergency (motors cut)
};

/// "waiting_for_driver", "on_ground", "taking_off", "airborne", "landing", "landed", "emergency".
const char* toString(FlightPhase phase);

class FlightPhases
{
public:
  /// The driver's report.
  void onFlyingState(BebopFlyingState state);
  /// The adapter sent bebop/takeoff.
  void onTakeoffSent();
  /// The adapter sent bebop/land for `reason` ("low battery", "e-stop", "mission end", ...).
  void onLandSent(const std::string& reason);

  FlightPhase phase() const { return phase_; }
  /// Why the last landing was asked for ("" when none was).
  const std::string& landReason() const { return land_reason_; }
  /// The phase's name, with the landing's reason in landing and landed ("landing (e-stop)").
  std::string describe() const;

private:
  FlightPhase phase_ = FlightPhase::WaitingForDriver;
  bool was_airborne_ = false;
  std::string land_reason_;
};

}  // namespace core
}  // namespace uav_mdp_nav
