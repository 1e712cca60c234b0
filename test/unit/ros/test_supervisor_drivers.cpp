// The two drivers of the MissionSupervisor fly the same scripted missions and make the same decisions: the
// in-process simulation's calls (core superviseInProcess, as mission_simulation makes them) and the executive's
// ROS glue (ExecutiveSupervision, as mission_executive calls it from its callbacks: belief and controller-status
// messages, receipt times). Scenarios: a clean flight, lost markers mid-hop, a missed hop, a lost localization,
// a correction right after arrival at the goal, a collision; and every planner status through Plan's fromMsg.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "supervisor_scenarios.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/executive_supervision.h"
#include "uav_mdp_nav/ros/plan_conversions.h"

namespace
{
using namespace uav_mdp_nav;
using namespace supervisor_scenarios;

geometry_msgs::PoseWithCovarianceStamped beliefMsg(const Pose2D& pose, double std_m)
{
  geometry_msgs::PoseWithCovarianceStamped msg;
  msg.header.frame_id = "map";
  msg.pose.pose = toMsg(pose);
  msg.pose.covariance[0] = msg.pose.covariance[7] = std_m * std_m;
  msg.pose.covariance[35] = 0.01;
  return msg;
}

uav_mdp_nav::ControllerStatus statusMsg(const ScriptedDrone& drone)
{
  uav_mdp_nav::ControllerStatus msg;
  msg.mode = drone.arrived() ? uav_mdp_nav::ControllerStatus::ARRIVED : uav_mdp_nav::ControllerStatus::DFL;
  msg.target.x = drone.target().x;
  msg.target.y = drone.target().y;
  msg.target.theta = drone.target().theta;
  return msg;
}

/// Flies the script as mission_executive does: messages into the glue, then its step.
std::vector<EventRecord> flyThroughTheExecutiveGlue(const MissionSupervisorParams& params, const Script& script,
                                                    long max_steps = 1200)
{
  ExecutiveSupervision glue(params, "map");
  FlightPlan plan = linePlan();
  glue.setPlan(plan);
  ScriptedDrone drone(script);
  std::vector<EventRecord> events;
  glue.onBelief(beliefMsg(drone.pose(), drone.positionStd(0.0)), 0.0);
  const SupervisorStep first = glue.start(3, 0.0, 0.0);
  record(0, first, glue.follower(), &events);
  drone.apply(first);
  bool flying = first.end == MissionEnd::None;
  for (long k = 1; k <= max_steps && flying; ++k)
  {
    const double t = k * kDt;
    drone.advance(t);
    glue.onBelief(beliefMsg(drone.pose(), drone.positionStd(t)), t);
    glue.onControllerStatus(statusMsg(drone), t);
    if (drone.collided(t))
    {
      glue.onCollision();
    }
    const SupervisorStep s = glue.step(t, true);
    record(k, s, glue.follower(), &events);
    drone.apply(s);
    flying = s.end == MissionEnd::None;
  }
  return events;
}

void expectSameDecisions(const MissionSupervisorParams& params, const Script& script, MissionEnd expected_end)
{
  const std::vector<EventRecord> in_process = flyInProcess(params, script);
  const std::vector<EventRecord> executive = flyThroughTheExecutiveGlue(params, script);
  ASSERT_FALSE(in_process.empty());
  EXPECT_EQ(in_process.back().end, expected_end) << describe(in_process);
  EXPECT_TRUE(in_process == executive) << "in process: " << describe(in_process)
                                       << "\nexecutive:  " << describe(executive);
}

bool has(const std::vector<EventRecord>& events, SupervisorEvent event)
{
  for (const EventRecord& e : events)
  {
    if (e.event == event)
    {
      return true;
    }
  }
  return false;
}
}  // namespace

TEST(SupervisorDrivers, ACleanFlight)
{
  expectSameDecisions(MissionSupervisorParams{}, Script{}, MissionEnd::Succeeded);
}

TEST(SupervisorDrivers, LostMarkersMidHop)
{
  Script script;
  script.lost_from_s = 5.0;
  script.lost_until_s = 9.0;
  expectSameDecisions(MissionSupervisorParams{}, script, MissionEnd::Succeeded);
  EXPECT_TRUE(has(flyThroughTheExecutiveGlue(MissionSupervisorParams{}, script), SupervisorEvent::Holding));
  EXPECT_TRUE(has(flyThroughTheExecutiveGlue(MissionSupervisorParams{}, script), SupervisorEvent::Resumed));
}

TEST(SupervisorDrivers, LostLocalizationForGood)
{
  Script script;
  script.lost_from_s = 5.0;
  expectSameDecisions(MissionSupervisorParams{}, script, MissionEnd::LostLocalization);
}

TEST(SupervisorDrivers, AMissedHopReattaches)
{
  MissionSupervisorParams params;
  params.follower.min_hop_timeout_s = 10.0;
  Script script;
  script.stuck_from_s = 0.0;
  script.stuck_until_s = 30.0;
  expectSameDecisions(params, script, MissionEnd::Succeeded);
  EXPECT_TRUE(has(flyInProcess(params, script), SupervisorEvent::Reattached));
  params.follower.max_reattachments = 0;
  expectSameDecisions(params, script, MissionEnd::MissedHops);
}

TEST(SupervisorDrivers, ACorrectionRightAfterArrivalIsFlownBeforeSuccess)
{
  Script script;
  script.goal_correction_m = 0.1;
  expectSameDecisions(MissionSupervisorParams{}, script, MissionEnd::Succeeded);
  // The correction is flown out within the settle window, so the success comes when the window ends with ARRIVED
  // again; with no window the mission would have ended at the first arrival, before the correction.
  const std::vector<EventRecord> corrected = flyInProcess(MissionSupervisorParams{}, script);
  const std::vector<EventRecord> clean = flyInProcess(MissionSupervisorParams{}, Script{});
  EXPECT_GE(corrected.back().step, clean.back().step) << describe(corrected) << "\n" << describe(clean);
  MissionSupervisorParams no_window;
  no_window.final_settle_s = 0.0;
  const std::vector<EventRecord> unsettled = flyInProcess(no_window, script);
  EXPECT_LT(unsettled.back().step + 9, corrected.back().step) << describe(unsettled) << "\n" << describe(corrected);
}

TEST(SupervisorDrivers, ACollisionEndsBoth)
{
  Script script;
  script.collision_at_s = 3.0;
  expectSameDecisions(MissionSupervisorParams{}, script, MissionEnd::Collision);
}

TEST(SupervisorDrivers, EveryPlannerStatusIsDecidedAlikeFromTheServiceReply)
{
  const std::vector<std::pair<std::uint8_t, core::PlannerStatus>> statuses = {
      {uav_mdp_nav::Plan::Response::OK, core::PlannerStatus::Ok},
      {uav_mdp_nav::Plan::Response::NOT_READY, core::PlannerStatus::NotReady},
      {uav_mdp_nav::Plan::Response::BAD_ALGORITHM, core::PlannerStatus::BadAlgorithm},
      {uav_mdp_nav::Plan::Response::BAD_START, core::PlannerStatus::BadStart},
      {uav_mdp_nav::Plan::Response::BAD_GOAL, core::PlannerStatus::BadGoal},
      {uav_mdp_nav::Plan::Response::UNREACHABLE, core::PlannerStatus::Unreachable},
      {uav_mdp_nav::Plan::Response::NOT_WORTH_FLYING, core::PlannerStatus::NotWorthFlying},
      {uav_mdp_nav::Plan::Response::ESTIMATE_MISMATCH, core::PlannerStatus::EstimateMismatch},
      {uav_mdp_nav::Plan::Response::BAD_OVERRIDE, core::PlannerStatus::BadOverride}};
  for (const auto& [number, status] : statuses)
  {
    uav_mdp_nav::Plan::Response response;
    setFailure(status, "a message the decision must not read: not ready, goal_state", &response);
    if (status == core::PlannerStatus::Ok)
    {
      response.success = true;
    }
    EXPECT_EQ(response.status, number);
    const core::PlanReply reply = fromMsg(response);
    EXPECT_EQ(reply.status, status);
    const core::PlanReplyDecision from_msg = core::decidePlanReply(reply.status);
    const core::PlanReplyDecision in_process = core::decidePlanReply(status);
    EXPECT_EQ(from_msg.fly, in_process.fly);
    EXPECT_EQ(from_msg.retry, in_process.retry);
    EXPECT_EQ(from_msg.end, in_process.end) << core::toString(status);
  }
}

TEST(SupervisorDrivers, StatusesFromAControllerNotListeningToTargetsDoNotKeepItAlive)
{
  // From 3 s the controller's statuses come from one not (yet) subscribed to the target topic: the executive holds
  // on it at 4 s (the last counted status at 2.9 s) and resumes, sending the target again, once it listens at 6 s.
  ExecutiveSupervision glue(MissionSupervisorParams{}, "map");
  glue.setPlan(linePlan());
  ScriptedDrone drone(Script{});
  glue.onBelief(beliefMsg(drone.pose(), 0.05), 0.0);
  glue.onControllerStatus(statusMsg(drone), 0.0, true);
  drone.apply(glue.start(3, 0.0, 0.0));
  double hold_s = -1.0, resume_s = -1.0;
  std::string reason;
  bool target_on_resume = false;
  for (long k = 1; k <= 1200; ++k)
  {
    const double t = k * kDt;
    drone.advance(t);
    glue.onBelief(beliefMsg(drone.pose(), 0.05), t);
    glue.onControllerStatus(statusMsg(drone), t, t < 3.0 || t >= 6.0);
    const SupervisorStep s = glue.step(t, true);
    if (s.event == SupervisorEvent::Holding && hold_s < 0.0)
    {
      hold_s = t;
      reason = s.reason;
    }
    if (s.event == SupervisorEvent::Resumed && resume_s < 0.0)
    {
      resume_s = t;
      target_on_resume = s.command == SupervisorCommand::SetTarget;
    }
    drone.apply(s);
    if (s.end != MissionEnd::None)
    {
      EXPECT_EQ(s.end, MissionEnd::Succeeded) << s.reason;
      break;
    }
  }
  EXPECT_NEAR(hold_s, 4.0, 0.15);
  EXPECT_NE(reason.find("switching_controller"), std::string::npos) << reason;
  EXPECT_NEAR(resume_s, 6.0, 0.15);
  EXPECT_TRUE(target_on_resume);
  EXPECT_TRUE(glue.follower().phase == FollowerPhase::Succeeded);
}
