// The Bebop adapter's safety core: the flight-state gate, the battery landing, the teleop/autonomy mux, the e-stop
// latch and the command they let through.
#include <stdexcept>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/bebop/battery_monitor.h"
#include "uav_mdp_nav/core/bebop/command_mux.h"
#include "uav_mdp_nav/core/bebop/estop_latch.h"
#include "uav_mdp_nav/core/bebop/flight_phases.h"
#include "uav_mdp_nav/core/bebop/flight_state_gate.h"
#include "uav_mdp_nav/core/bebop/safe_command.h"

namespace
{
using namespace uav_mdp_nav::core;

BebopCommand command(double forward, double yaw)
{
  BebopCommand c;
  c.forward = forward;
  c.yaw = yaw;
  return c;
}

FlightStateGate gateIn(BebopFlyingState state)
{
  FlightStateGate gate;
  EXPECT_TRUE(gate.update(static_cast<int>(state), 0.0));
  return gate;
}
}  // namespace

TEST(FlightStateGate, CodesAreTheSdksAndOnlyHoveringAndFlyingTakeVelocity)
{
  // The codes of bebop_msgs/Ardrone3PilotingStateFlyingStateChanged's constants, in order.
  const char* names[] = {"landed",    "taking_off",   "hovering",      "flying",           "landing",
                         "emergency", "user_takeoff", "motor_ramping", "emergency_landing"};
  for (int code = 0; code <= 8; ++code)
  {
    const auto state = flyingStateFromCode(code);
    ASSERT_TRUE(state.has_value()) << code;
    EXPECT_EQ(static_cast<int>(*state), code);
    EXPECT_STREQ(toString(*state), names[code]);
    EXPECT_EQ(isAirborne(*state), code == 2 || code == 3) << names[code];
  }
  EXPECT_FALSE(flyingStateFromCode(-1).has_value());
  EXPECT_FALSE(flyingStateFromCode(9).has_value());
  EXPECT_FALSE(flyingStateFromCode(255).has_value());
}

TEST(FlightStateGate, ClosedUntilAirborneAndAgainOnLanding)
{
  FlightStateGate gate;
  EXPECT_FALSE(gate.velocityAllowed());  // no report yet
  EXPECT_FALSE(gate.state().has_value());
  EXPECT_STREQ(gate.describe(), "no report yet");
  EXPECT_DOUBLE_EQ(gate.secondsInState(5.0), 0.0);

  EXPECT_TRUE(gate.update(0, 1.0));  // landed
  EXPECT_FALSE(gate.velocityAllowed());
  EXPECT_TRUE(gate.update(1, 2.0));  // taking off
  EXPECT_FALSE(gate.velocityAllowed());
  EXPECT_TRUE(gate.update(2, 4.5));  // hovering
  EXPECT_TRUE(gate.velocityAllowed());
  EXPECT_DOUBLE_EQ(gate.secondsInState(6.0), 1.5);
  EXPECT_TRUE(gate.update(3, 7.0));  // flying
  EXPECT_TRUE(gate.velocityAllowed());
  EXPECT_TRUE(gate.update(3, 8.0));  // the same state again keeps its start time
  EXPECT_DOUBLE_EQ(gate.secondsInState(9.0), 2.0);

  // An unknown code changes nothing.
  EXPECT_FALSE(gate.update(42, 9.0));
  EXPECT_EQ(gate.state(), BebopFlyingState::Flying);
  EXPECT_TRUE(gate.velocityAllowed());

  for (int closed : {4, 5, 8, 0})  // landing, emergency, emergency landing, landed
  {
    EXPECT_TRUE(gate.update(closed, 10.0));
    EXPECT_FALSE(gate.velocityAllowed()) << gate.describe();
  }
}

TEST(BatteryMonitor, LandsOnceAtOrBelowTheThreshold)
{
  BatteryMonitor battery(20.0);
  EXPECT_FALSE(battery.percent().has_value());
  EXPECT_FALSE(battery.update(80, 0.0).land);
  EXPECT_FALSE(battery.update(21, 10.0).land);
  EXPECT_FALSE(battery.low());
  EXPECT_EQ(battery.percent(), 21);
  EXPECT_DOUBLE_EQ(battery.ageS(12.5), 2.5);

  EXPECT_TRUE(battery.update(20, 20.0).land);  // at the threshold
  EXPECT_TRUE(battery.low());
  EXPECT_FALSE(battery.update(19, 30.0).land);  // once only
  EXPECT_FALSE(battery.update(25, 40.0).land);  // a recovering voltage does not re-arm it
  EXPECT_FALSE(battery.update(10, 50.0).land);
  EXPECT_TRUE(battery.low());
}

TEST(BatteryMonitor, BadReportsAndThresholdsAreNamed)
{
  BatteryMonitor battery(15.0);
  const BatteryUpdate bad = battery.update(101, 0.0);
  EXPECT_FALSE(bad.land);
  EXPECT_NE(bad.error.find("101"), std::string::npos) << bad.error;
  EXPECT_FALSE(battery.percent().has_value());  // nothing changed
  EXPECT_FALSE(battery.update(-1, 0.0).error.empty());
  EXPECT_TRUE(battery.update(5, 1.0).land);  // a first report already low lands

  EXPECT_THROW(BatteryMonitor(-1.0), std::invalid_argument);
  EXPECT_THROW(BatteryMonitor(100.5), std::invalid_argument);
  try
  {
    BatteryMonitor monitor(150.0);
    FAIL() << "150 accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("land_battery_percent"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(BatteryMonitor(0.0).update(0, 0.0).land);  // 0: only an empty battery
  EXPECT_FALSE(BatteryMonitor(0.0).update(1, 0.0).land);
}

TEST(CommandMux, TeleopBeatsAutonomyWhileFreshThenAutonomyResumes)
{
  CommandMux mux(0.5, 1.0);  // cmd_vel_timeout_s 0.5, teleop_timeout_s 1.0
  EXPECT_FALSE(mux.hasAutonomy());
  EXPECT_FALSE(mux.hasTeleop());
  MuxSelection s = mux.select(0.0);
  EXPECT_EQ(s.source, CommandSource::None);
  EXPECT_EQ(s.command.forward, 0.0);

  mux.setAutonomy(command(0.3, 0.1), 1.0);
  s = mux.select(1.2);
  EXPECT_EQ(s.source, CommandSource::Autonomy);
  EXPECT_DOUBLE_EQ(s.command.forward, 0.3);
  EXPECT_DOUBLE_EQ(s.command.yaw, 0.1);

  // The operator's command wins while fresher than 1 s, even with a fresh autonomy command.
  mux.setTeleop(command(-0.5, 0.0), 1.3);
  mux.setAutonomy(command(0.3, 0.1), 1.4);
  s = mux.select(1.5);
  EXPECT_EQ(s.source, CommandSource::Teleop);
  EXPECT_DOUBLE_EQ(s.command.forward, -0.5);
  EXPECT_TRUE(mux.teleopFresh(2.3));  // 1.0 s old: still fresh
  mux.setAutonomy(command(0.2, 0.0), 2.0);
  EXPECT_EQ(mux.select(2.3).source, CommandSource::Teleop);

  // Teleop silent for more than its timeout: the autonomy's (fresh) command again.
  s = mux.select(2.31);
  EXPECT_EQ(s.source, CommandSource::Autonomy);
  EXPECT_DOUBLE_EQ(s.command.forward, 0.2);

  // Autonomy stale as well: nothing.
  s = mux.select(2.51);
  EXPECT_EQ(s.source, CommandSource::None);
  EXPECT_EQ(s.command.forward, 0.0);
  EXPECT_EQ(s.command.yaw, 0.0);
  EXPECT_TRUE(mux.hasTeleop());
  EXPECT_TRUE(mux.hasAutonomy());

  // A teleop zero is a command too: the operator holds the drone still against a moving autonomy.
  mux.setAutonomy(command(0.9, 0.9), 3.0);
  mux.setTeleop(command(0.0, 0.0), 3.0);
  s = mux.select(3.1);
  EXPECT_EQ(s.source, CommandSource::Teleop);
  EXPECT_EQ(s.command.forward, 0.0);

  EXPECT_STREQ(toString(CommandSource::None), "none");
  EXPECT_STREQ(toString(CommandSource::Autonomy), "autonomy");
  EXPECT_STREQ(toString(CommandSource::Teleop), "teleop");
}

TEST(CommandMux, TimeoutsMustBePositive)
{
  EXPECT_THROW(CommandMux(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(CommandMux(0.5, -1.0), std::invalid_argument);
}

TEST(EstopLatch, LandsOnceAndOpensOnlyWhenLanded)
{
  EstopLatch estop;
  EXPECT_FALSE(estop.engaged());
  EXPECT_FALSE(estop.reset(BebopFlyingState::Landed));  // nothing to reset

  EXPECT_TRUE(estop.engage(5.0));
  EXPECT_TRUE(estop.engaged());
  EXPECT_EQ(estop.engagedAtS(), 5.0);
  EXPECT_FALSE(estop.engage(6.0));  // already latched: no second landing
  EXPECT_EQ(estop.engagedAtS(), 5.0);

  EXPECT_FALSE(estop.reset(BebopFlyingState::Landing));
  EXPECT_FALSE(estop.reset(BebopFlyingState::Hovering));
  EXPECT_FALSE(estop.reset(std::nullopt));
  EXPECT_TRUE(estop.engaged());
  EXPECT_TRUE(estop.reset(BebopFlyingState::Landed));
  EXPECT_FALSE(estop.engaged());
  EXPECT_TRUE(estop.engage(9.0));  // and it can engage again
}

TEST(SafeCommand, ZeroUnlessAirborneAndNotEstopped)
{
  MuxSelection selection{CommandSource::Autonomy, command(0.4, -0.2)};
  EstopLatch estop;

  const SafeCommand before = safeCommand(selection, FlightStateGate{}, estop);
  EXPECT_EQ(before.command.forward, 0.0);
  EXPECT_EQ(before.command.yaw, 0.0);
  EXPECT_EQ(before.source, CommandSource::Autonomy);
  EXPECT_EQ(before.held, "not airborne (no report yet)");

  EXPECT_EQ(safeCommand(selection, gateIn(BebopFlyingState::TakingOff), estop).held, "not airborne (taking_off)");
  EXPECT_EQ(safeCommand(selection, gateIn(BebopFlyingState::Landed), estop).command.forward, 0.0);

  for (BebopFlyingState airborne : {BebopFlyingState::Hovering, BebopFlyingState::Flying})
  {
    const SafeCommand flying = safeCommand(selection, gateIn(airborne), estop);
    EXPECT_TRUE(flying.held.empty()) << flying.held;
    EXPECT_DOUBLE_EQ(flying.command.forward, 0.4);
    EXPECT_DOUBLE_EQ(flying.command.yaw, -0.2);
  }

  estop.engage(1.0);
  const SafeCommand stopped = safeCommand(selection, gateIn(BebopFlyingState::Flying), estop);
  EXPECT_EQ(stopped.command.forward, 0.0);
  EXPECT_EQ(stopped.command.yaw, 0.0);
  EXPECT_EQ(stopped.held, "e-stop latched");
}

TEST(FlightPhases, TakeOffFlightAndLandingFollowRequestsAndReports)
{
  FlightPhases phases;
  EXPECT_EQ(phases.phase(), FlightPhase::WaitingForDriver);
  phases.onFlyingState(BebopFlyingState::Landed);
  EXPECT_EQ(phases.phase(), FlightPhase::OnGround);

  phases.onTakeoffSent();
  EXPECT_EQ(phases.phase(), FlightPhase::TakingOff);
  phases.onFlyingState(BebopFlyingState::Landed);  // the report lagging behind the request
  EXPECT_EQ(phases.phase(), FlightPhase::TakingOff);
  phases.onFlyingState(BebopFlyingState::TakingOff);
  EXPECT_EQ(phases.phase(), FlightPhase::TakingOff);
  phases.onFlyingState(BebopFlyingState::Hovering);
  EXPECT_EQ(phases.phase(), FlightPhase::Airborne);
  EXPECT_STREQ(toString(phases.phase()), "airborne");
  phases.onFlyingState(BebopFlyingState::Flying);
  EXPECT_EQ(phases.phase(), FlightPhase::Airborne);
  EXPECT_EQ(phases.describe(), "airborne");

  phases.onLandSent("e-stop");
  EXPECT_EQ(phases.phase(), FlightPhase::Landing);
  phases.onFlyingState(BebopFlyingState::Flying);  // lagging again
  EXPECT_EQ(phases.phase(), FlightPhase::Landing);
  EXPECT_EQ(phases.describe(), "landing (e-stop)");
  phases.onFlyingState(BebopFlyingState::Landing);
  phases.onFlyingState(BebopFlyingState::Landed);
  EXPECT_EQ(phases.phase(), FlightPhase::Landed);
  EXPECT_EQ(phases.describe(), "landed (e-stop)");
  EXPECT_EQ(phases.landReason(), "e-stop");

  // An operator's take-off by hand and the firmware's own landing.
  phases.onFlyingState(BebopFlyingState::TakingOff);
  phases.onFlyingState(BebopFlyingState::Hovering);
  EXPECT_EQ(phases.phase(), FlightPhase::Airborne);
  phases.onFlyingState(BebopFlyingState::EmergencyLanding);
  EXPECT_EQ(phases.phase(), FlightPhase::Landing);
  phases.onFlyingState(BebopFlyingState::Emergency);
  EXPECT_EQ(phases.phase(), FlightPhase::Emergency);
  EXPECT_STREQ(toString(FlightPhase::Emergency), "emergency");
}

TEST(FlightPhases, LandingOnTheGroundStaysOnTheGround)
{
  FlightPhases phases;
  phases.onFlyingState(BebopFlyingState::Landed);
  phases.onLandSent("low battery");  // nothing to land
  EXPECT_EQ(phases.phase(), FlightPhase::OnGround);
  EXPECT_EQ(phases.describe(), "on_ground");
}
