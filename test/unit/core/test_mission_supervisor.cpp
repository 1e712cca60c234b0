// The MissionSupervisor: one set of defaults (config/mission_executive.yaml repeats them), validation naming the
// field, steps that allocate nothing, and each rule on scripted missions (hop timeouts from the plan's hop and
// turn times, the hold and its give-up, the settle at the goal, collisions, the time limit, planner replies).
#include <atomic>
#include <cstdlib>
#include <new>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "supervisor_scenarios.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/ros/mission_executive_params.h"  // ROS-free: the executive's declared keys

namespace
{
std::atomic<long> g_allocations{0};
}  // namespace

// GCC takes the replaced operator new's malloc for a mismatch with its free once both are inlined.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
// Counts every allocation of this test binary (the allocation-free step test reads it).
void* operator new(std::size_t size)
{
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size))
  {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept
{
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept
{
  std::free(p);
}

namespace
{
using namespace uav_mdp_nav::core;
using namespace supervisor_scenarios;

std::vector<SupervisorEvent> kinds(const std::vector<EventRecord>& events)
{
  std::vector<SupervisorEvent> out;
  for (const EventRecord& e : events)
  {
    out.push_back(e.event);
  }
  return out;
}

long stepOf(const std::vector<EventRecord>& events, SupervisorEvent event)
{
  for (const EventRecord& e : events)
  {
    if (e.event == event)
    {
      return e.step;
    }
  }
  return -1;
}

}  // namespace

TEST(MissionSupervisorParams, TheShippedYamlRepeatsEveryDefaultAndListsNoOtherSupervisionKey)
{
  const YAML::Node yaml = YAML::LoadFile(std::string(UAV_SOURCE_DIR) + "/config/mission_executive.yaml");
  // Every declared supervision key (the follower's among them, flat) with the core default.
  const nlohmann::json defaults = fieldsJson(MissionSupervisorParams{});
  ASSERT_EQ(defaults.size(), 18u) << defaults.dump();
  ASSERT_TRUE(defaults.contains("attach_radius_m")) << defaults.dump();
  // The node's own keys (ROS I/O: rates, wall-time waits, frames, the goal inputs), as the executive declares them
  // (ros/mission_executive_params.h, ROS-free): every other key of the file must be a supervisor field.
  const nlohmann::json executive = fieldsJson(uav_mdp_nav::ExecutiveParams{});
  std::set<std::string> node_keys;
  for (const auto& [key, value] : executive.items())
  {
    if (!defaults.contains(key))
    {
      node_keys.insert(key);
    }
  }
  EXPECT_TRUE(node_keys.count("update_rate_hz")) << "the executive's own keys were not found";
  for (const auto& [key, value] : defaults.items())
  {
    ASSERT_TRUE(yaml[key]) << "config/mission_executive.yaml lacks the supervisor key '" << key << "'";
    const double shipped = value.is_boolean() ? (yaml[key].as<bool>() ? 1.0 : 0.0) : yaml[key].as<double>();
    const double declared = value.is_boolean() ? (value.get<bool>() ? 1.0 : 0.0) : value.get<double>();
    EXPECT_EQ(shipped, declared) << "config/mission_executive.yaml's " << key
                                 << " differs from MissionSupervisorParams";
  }
  for (const auto& entry : yaml)
  {
    const std::string key = entry.first.as<std::string>();
    EXPECT_TRUE(defaults.contains(key) || node_keys.count(key)) << "unknown key '" << key << "'";
  }
}

TEST(MissionSupervisorParams, ValidateNamesTheBadField)
{
  MissionSupervisorParams p;
  EXPECT_EQ(p.validate(), "");
  p.final_settle_s = -1.0;
  EXPECT_NE(p.validate().find("final_settle_s"), std::string::npos) << p.validate();
  p = {};
  p.follower.min_hop_timeout_s = 0.0;
  EXPECT_NE(p.validate().find("min_hop_timeout_s"), std::string::npos) << p.validate();
  EXPECT_THROW(MissionSupervisor{p}, std::invalid_argument);
  p = {};
  p.belief_timeout_s = 0.0;
  EXPECT_EQ(p.validate(), "mission supervisor parameter 'belief_timeout_s' must be finite and > 0, got 0");
  p = {};
  p.follower.max_reattachments = -1;
  EXPECT_NE(p.validate().find("'max_reattachments' must be >= 0"), std::string::npos) << p.validate();
  p = {};
  p.follower.hop_time_factor = 0.5;
  EXPECT_NE(p.validate().find("'hop_time_factor' must be >= 1"), std::string::npos) << p.validate();
  p = {};
  p.reinit_position_std_m = 0.1;
  EXPECT_DOUBLE_EQ(p.holdParams().reset_confirm_radius_m, 0.3);
}

TEST(MissionSupervisor, ACleanFlightTurnsHopsAlignsAndSucceedsAfterTheSettle)
{
  MissionSupervisorParams params;
  const std::vector<EventRecord> events = flyInProcess(params, Script{});
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().end, MissionEnd::Succeeded) << describe(events);
  const std::vector<SupervisorEvent> expected = {SupervisorEvent::Started,    SupervisorEvent::Hopping,
                                                 SupervisorEvent::Turning,    SupervisorEvent::Hopping,
                                                 SupervisorEvent::FinalAlign, SupervisorEvent::Ended};
  EXPECT_EQ(kinds(events), expected) << describe(events);
  // FinalAlign's target equals the last hop's (goal heading 0 = the hop's): ARRIVED at once, then 2 s of settle.
  const long align = stepOf(events, SupervisorEvent::FinalAlign);
  EXPECT_GE(events.back().step - align, static_cast<long>(params.final_settle_s / kDt)) << describe(events);
  params.final_settle_s = 0.0;
  const std::vector<EventRecord> unsettled = flyInProcess(params, Script{});
  EXPECT_LT(unsettled.back().step, events.back().step - 15);
}

/// The approach of a pose goal 0.6 m north of the goal state 3 (4, 0).
GoalApproach approachNorthOfTheGoal()
{
  GoalApproach approach;
  approach.fly = true;
  approach.from_state = 3;
  approach.from_x = 4.0;
  approach.x = 4.0;
  approach.y = 0.6;
  approach.distance_m = 0.6;
  return approach;
}

TEST(MissionSupervisor, APoseGoalFliesItsApproachAfterTheLastHopThenAlignsAtTheRequest)
{
  MissionSupervisorParams params;
  const GoalApproach approach = approachNorthOfTheGoal();
  Pose2D end;
  const std::vector<EventRecord> events = flyInProcess(params, Script{}, 1200, &approach, &end);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().end, MissionEnd::Succeeded) << describe(events);
  const std::vector<SupervisorEvent> expected = {
      SupervisorEvent::Started,  SupervisorEvent::Hopping,    SupervisorEvent::Turning, SupervisorEvent::Hopping,
      SupervisorEvent::Approach, SupervisorEvent::FinalAlign, SupervisorEvent::Ended};
  EXPECT_EQ(kinds(events), expected) << describe(events);
  // At the requested position with the goal heading, not at the state.
  EXPECT_NEAR(end.x, 4.0, 1e-9);
  EXPECT_NEAR(end.y, 0.6, 1e-9);
  EXPECT_NEAR(end.theta, 0.0, 1e-9);
  // The approach (a quarter turn at 1 rad/s, 0.6 m at 0.5 m/s) comes between the last hop and the alignment.
  const long approach_step = stepOf(events, SupervisorEvent::Approach);
  const long align_step = stepOf(events, SupervisorEvent::FinalAlign);
  EXPECT_GE(align_step - approach_step, static_cast<long>((M_PI / 2.0 + 0.6 / 0.5) / kDt)) << describe(events);

  // An approach not from the goal state, or not to be flown, is no approach: the mission ends at the state.
  GoalApproach elsewhere = approach;
  elsewhere.from_state = 2;
  const std::vector<EventRecord> plain = flyInProcess(params, Script{}, 1200, &elsewhere, &end);
  EXPECT_EQ(stepOf(plain, SupervisorEvent::Approach), -1) << describe(plain);
  EXPECT_EQ(plain.back().end, MissionEnd::Succeeded) << describe(plain);
  EXPECT_NEAR(end.y, 0.0, 1e-9);
}

TEST(MissionSupervisor, AMissedApproachReattachesOnceAndFinishesAtTheGoalState)
{
  MissionSupervisorParams params;
  params.follower.min_hop_timeout_s = 10.0;
  Script script;
  script.stuck_from_s = 9.0;  // at state 3 after 8 s of hops: stuck in the approach's turn for 11 s
  script.stuck_until_s = 20.0;
  const GoalApproach approach = approachNorthOfTheGoal();
  Pose2D end;
  const std::vector<EventRecord> events = flyInProcess(params, script, 1200, &approach, &end);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().end, MissionEnd::Succeeded) << describe(events);
  const std::vector<SupervisorEvent> expected = {
      SupervisorEvent::Started,  SupervisorEvent::Hopping,    SupervisorEvent::Turning, SupervisorEvent::Hopping,
      SupervisorEvent::Approach, SupervisorEvent::Reattached, SupervisorEvent::Ended};
  EXPECT_EQ(kinds(events), expected) << describe(events);
  // Missed after min_hop_timeout_s, not flown again: aligned at the state (the executive reports the distance).
  const long approach_step = stepOf(events, SupervisorEvent::Approach);
  EXPECT_NEAR(stepOf(events, SupervisorEvent::Reattached) - approach_step, params.follower.min_hop_timeout_s / kDt, 2.0)
      << describe(events);
  EXPECT_NEAR(end.x, 4.0, 1e-9);
  EXPECT_NEAR(end.y, 0.0, 1e-9);
}

TEST(MissionSupervisor, AHopTimesOutAfterFactorTimesItsNominalPlusTurnTimeAndReattaches)
{
  MissionSupervisorParams params;
  params.follower.min_hop_timeout_s = 10.0;  // the plan's 3 x (4 + 1) = 15 s decides the hop
  Script script;
  script.stuck_from_s = 0.0;
  script.stuck_until_s = 30.0;
  const std::vector<EventRecord> events = flyInProcess(params, script);
  // Stuck at state 1: the turn (facing 2 already) is done at once, the hop then misses after 15 s.
  const long hop = stepOf(events, SupervisorEvent::Hopping);
  const long missed = stepOf(events, SupervisorEvent::Reattached);
  ASSERT_GE(hop, 0) << describe(events);
  ASSERT_GE(missed, 0) << describe(events);
  EXPECT_NEAR((missed - hop) * kDt, 15.0, 0.15) << describe(events);
  EXPECT_EQ(events.back().end, MissionEnd::Succeeded) << describe(events);
}

TEST(MissionSupervisor, LostMarkersMidHopHoldThenResumeFromTheNearerEnd)
{
  Script script;
  script.lost_from_s = 5.0;  // mid-hop 1 -> 2
  script.lost_until_s = 9.0;
  const std::vector<EventRecord> events = flyInProcess(MissionSupervisorParams{}, script);
  const long hold = stepOf(events, SupervisorEvent::Holding);
  const long resume = stepOf(events, SupervisorEvent::Resumed);
  ASSERT_GE(hold, 0) << describe(events);
  EXPECT_NEAR(hold * kDt, 5.0, 0.15);
  EXPECT_NEAR(resume * kDt, 9.0, 0.15);
  EXPECT_EQ(events.back().end, MissionEnd::Succeeded) << describe(events);
}

TEST(MissionSupervisor, AHoldLongerThanTheRecoveryTimeoutIsLostLocalization)
{
  Script script;
  script.lost_from_s = 5.0;
  const std::vector<EventRecord> events = flyInProcess(MissionSupervisorParams{}, script);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().end, MissionEnd::LostLocalization) << describe(events);
  EXPECT_NEAR(events.back().step * kDt, 5.0 + 30.0, 0.15);
}

TEST(MissionSupervisor, CollisionAndTimeLimitEndTheFlight)
{
  Script script;
  script.collision_at_s = 3.0;
  EXPECT_EQ(flyInProcess(MissionSupervisorParams{}, script).back().end, MissionEnd::Collision);
  MissionSupervisorParams params;
  params.max_mission_time_s = 4.0;
  const std::vector<EventRecord> events = flyInProcess(params, Script{});
  EXPECT_EQ(events.back().end, MissionEnd::Timeout);
  EXPECT_NEAR(events.back().step * kDt, 4.1, 0.05);
}

TEST(MissionSupervisor, PlannerRepliesAreDecidedOnTheStatus)
{
  EXPECT_TRUE(decidePlanReply(PlannerStatus::Ok).fly);
  EXPECT_TRUE(decidePlanReply(PlannerStatus::NotReady).retry);
  EXPECT_EQ(decidePlanReply(PlannerStatus::BadGoal).end, MissionEnd::InvalidGoal);
  EXPECT_EQ(decidePlanReply(PlannerStatus::BadStart).end, MissionEnd::InvalidStart);
  EXPECT_EQ(decidePlanReply(PlannerStatus::Unreachable).end, MissionEnd::NoPlan);
  EXPECT_EQ(decidePlanReply(PlannerStatus::NotWorthFlying).end, MissionEnd::NoPlan);
  EXPECT_EQ(decidePlanReply(PlannerStatus::BadAlgorithm).end, MissionEnd::NoPlan);
}

TEST(MissionSupervisor, APlanPredictedBelowTheMinimumSuccessIsRefusedNamingTheOption)
{
  EXPECT_EQ(minSuccessRefusal(0.2, 0.0), "");  // the default: off
  EXPECT_EQ(minSuccessRefusal(0.9, 0.9), "");  // at the threshold it flies
  const std::string why = minSuccessRefusal(0.62, 0.8);
  EXPECT_NE(why.find("min_success_probability"), std::string::npos) << why;
  EXPECT_NE(why.find("0.62"), std::string::npos) << why;
  EXPECT_NE(why.find("0.8"), std::string::npos) << why;
  MissionSupervisorParams params;
  params.min_success_probability = 1.5;
  EXPECT_NE(params.validate().find("min_success_probability"), std::string::npos) << params.validate();
}

TEST(MissionSupervisor, StartingOffTheRoadmapIsInvalidStart)
{
  MissionSupervisor supervisor;
  supervisor.setPlan(linePlan());
  supervisor.onBelief({1.0, 1.0, 0.0}, 0.05, 0.0);
  const SupervisorStep& s = supervisor.start(3, 0.0, 0.0);
  EXPECT_EQ(s.end, MissionEnd::InvalidStart);
  EXPECT_FALSE(supervisor.flying());
}

TEST(MissionSupervisor, AStepWithoutAnEventAllocatesNothing)
{
  MissionSupervisor supervisor;
  supervisor.setPlan(linePlan());
  Script script;
  ScriptedDrone drone(script);
  supervisor.onBelief(drone.pose(), 0.05, 0.0);
  drone.apply(supervisor.start(3, 0.0, 0.0));
  long quiet_steps = 0, allocations_in_quiet_steps = 0;
  for (long k = 1; k < 400 && supervisor.flying(); ++k)
  {
    const double t = k * kDt;
    drone.advance(t);
    const long before = g_allocations.load();
    const SupervisorStep& s = superviseInProcess(supervisor, drone.pose(), 0.05, drone.arrived(), t);
    const long allocated = g_allocations.load() - before;
    if (s.event == SupervisorEvent::None)
    {
      ++quiet_steps;
      allocations_in_quiet_steps += allocated;
    }
    drone.apply(s);
  }
  EXPECT_GT(quiet_steps, 80);
  EXPECT_EQ(allocations_in_quiet_steps, 0);
}

namespace
{
/// What a flight with a controller that goes silent in [silent_from_s, silent_until_s) reported.
struct ControllerLossFlight
{
  std::vector<EventRecord> events;
  std::string hold_reason;
  std::string end_reason;
  long targets_after_hold = 0;  ///< SetTarget commands after the hold began
};

/// Flies the line plan as the executive does (belief and controller status each step, then the step); the drone
/// stands still while its controller is silent (the simulator's command timeout).
ControllerLossFlight flyWithSilentController(const MissionSupervisorParams& params, double silent_from_s,
                                             double silent_until_s, long max_steps = 1200)
{
  Script script;
  script.stuck_from_s = silent_from_s;
  script.stuck_until_s = silent_until_s;
  MissionSupervisor supervisor(params);
  supervisor.setPlan(linePlan());
  ScriptedDrone drone(script);
  ControllerLossFlight flight;
  supervisor.onBelief(drone.pose(), drone.positionStd(0.0), 0.0);
  supervisor.onControllerStatus(0.0);
  const SupervisorStep& first = supervisor.start(3, 0.0, 0.0);
  record(0, first, supervisor.follower(), &flight.events);
  drone.apply(first);
  for (long k = 1; k <= max_steps && supervisor.flying(); ++k)
  {
    const double t = k * kDt;
    drone.advance(t);
    supervisor.onBelief(drone.pose(), drone.positionStd(t), t);
    if (t < silent_from_s || t >= silent_until_s)
    {
      supervisor.onControllerStatus(t);
    }
    const SupervisorStep& s = supervisor.step(t, drone.arrived(), true);
    record(k, s, supervisor.follower(), &flight.events);
    if (s.event == SupervisorEvent::Holding)
    {
      flight.hold_reason = s.reason;
    }
    if (s.event == SupervisorEvent::Ended)
    {
      flight.end_reason = s.reason;
    }
    if (!flight.hold_reason.empty() && s.command == SupervisorCommand::SetTarget)
    {
      ++flight.targets_after_hold;
    }
    drone.apply(s);
  }
  return flight;
}
}  // namespace

TEST(MissionSupervisor, ASilentControllerHoldsNamingItAndTheFlightResumesWithAFreshTarget)
{
  // Silent from 5 s (mid-hop 1 -> 2) to 8 s: the last status at 4.9 s is older than 1 s at 6.0 s.
  const ControllerLossFlight flight = flyWithSilentController(MissionSupervisorParams{}, 5.0, 8.0);
  const long hold = stepOf(flight.events, SupervisorEvent::Holding);
  const long resume = stepOf(flight.events, SupervisorEvent::Resumed);
  ASSERT_GE(hold, 0) << describe(flight.events);
  EXPECT_NEAR(hold * kDt, 6.0, 0.15);
  EXPECT_NE(flight.hold_reason.find("switching_controller: no status for 1.1 s"), std::string::npos)
      << flight.hold_reason;
  EXPECT_NEAR(resume * kDt, 8.0, 0.15) << describe(flight.events);
  EXPECT_GE(flight.targets_after_hold, 1);  // the respawned controller is told the target again
  // No hop timed out while held: the only re-attachment is the resumption.
  EXPECT_EQ(stepOf(flight.events, SupervisorEvent::Reattached), -1) << describe(flight.events);
  EXPECT_EQ(flight.events.back().end, MissionEnd::Succeeded) << describe(flight.events);
}

TEST(MissionSupervisor, AControllerSilentForGoodAbortsNodeLostNamingIt)
{
  MissionSupervisorParams params;
  params.node_loss_abort_s = 5.0;
  const ControllerLossFlight flight = flyWithSilentController(params, 5.0, kInf);
  ASSERT_FALSE(flight.events.empty());
  EXPECT_EQ(flight.events.back().end, MissionEnd::NodeLost) << describe(flight.events);
  EXPECT_NEAR(flight.events.back().step * kDt, 6.0 + 5.0, 0.15);
  EXPECT_NE(flight.end_reason.find("switching_controller: no status for"), std::string::npos) << flight.end_reason;
  EXPECT_NE(flight.end_reason.find("node_loss_abort_s (5 s)"), std::string::npos) << flight.end_reason;
}

TEST(MissionSupervisor, AControllerNeverHeardIsNotJudged)
{
  // The in-process drivers never report a status: the flight must not hold on them.
  const std::vector<EventRecord> events = flyInProcess(MissionSupervisorParams{}, Script{});
  EXPECT_EQ(stepOf(events, SupervisorEvent::Holding), -1) << describe(events);
  EXPECT_EQ(events.back().end, MissionEnd::Succeeded);
}

TEST(MissionSupervisorParams, NodeLossTimesMustBePositive)
{
  MissionSupervisorParams params;
  params.node_loss_timeout_s = 0.0;
  EXPECT_NE(params.validate().find("node_loss_timeout_s"), std::string::npos) << params.validate();
  params = MissionSupervisorParams{};
  params.node_loss_abort_s = -1.0;
  EXPECT_NE(params.validate().find("node_loss_abort_s"), std::string::npos) << params.validate();
}
