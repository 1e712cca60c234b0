// The mission executive's codes and parameters (no master): every outcome code has its own name, follower aborts
// and phases map to outcome codes and MissionStatus phases, the position std of a covariance, and parameter
// validation naming the field, and a pose goal's arrival against the goal tolerances.
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/ros/mission_conversions.h"
#include "uav_mdp_nav/ros/mission_executive_params.h"
#include "uav_mdp_nav/ros/mission_goal_resolution.h"

namespace
{
using namespace uav_mdp_nav;
using Result = uav_mdp_nav::NavigateToStateResult;
using Status = uav_mdp_nav::MissionStatus;

MissionRequest poseGoalAt(double x, double y)
{
  MissionRequest request;
  request.pose_goal = true;
  request.pose.pose.position.x = x;
  request.pose.pose.position.y = y;
  return request;
}

/// A pose goal taken to state 12, snap_distance_m from the request, with the requested yaw.
ResolvedGoal goalAtState12(double yaw_rad, double snap_distance_m)
{
  ResolvedGoal goal;
  goal.goal_state = 12;
  goal.goal_heading_rad = yaw_rad;
  goal.snap_distance_m = snap_distance_m;
  return goal;
}
}  // namespace

TEST(MissionConversions, EveryOutcomeHasItsOwnName)
{
  const std::uint32_t codes[] = {
      Result::SUCCESS,      Result::FAILURE,           Result::CANCELED,  Result::INVALID_START,
      Result::INVALID_GOAL, Result::NO_PLAN,           Result::NOT_READY, Result::INTERNAL_ERROR,
      Result::PREEMPTED,    Result::TIMEOUT,           Result::COLLISION, Result::MISSED_HOPS,
      Result::OFF_ROADMAP,  Result::LOST_LOCALIZATION, Result::SHUTDOWN,  Result::OUTSIDE_GOAL_TOLERANCE,
      Result::NODE_LOST};
  std::set<std::string> names;
  std::set<std::uint32_t> unique_codes;
  for (std::uint32_t code : codes)
  {
    names.insert(outcomeName(code));
    unique_codes.insert(code);
    EXPECT_NE(std::string(outcomeName(code)), "UNKNOWN") << code;
  }
  EXPECT_EQ(names.size(), sizeof(codes) / sizeof(codes[0]));
  EXPECT_EQ(unique_codes.size(), sizeof(codes) / sizeof(codes[0]));
  EXPECT_EQ(std::string(outcomeName(Result::COLLISION)), "COLLISION");
  EXPECT_EQ(std::string(outcomeName(12345)), "UNKNOWN");
}

TEST(MissionConversions, FollowerAbortsAndPhases)
{
  EXPECT_EQ(outcomeOf(core::FollowerAbort::GoalNotAState, true), Result::INVALID_GOAL);
  EXPECT_EQ(outcomeOf(core::FollowerAbort::OffRoadmap, true), Result::INVALID_START);
  EXPECT_EQ(outcomeOf(core::FollowerAbort::OffRoadmap, false), Result::OFF_ROADMAP);
  EXPECT_EQ(outcomeOf(core::FollowerAbort::NoAction, false), Result::NO_PLAN);
  EXPECT_EQ(outcomeOf(core::FollowerAbort::MissedHops, false), Result::MISSED_HOPS);
  EXPECT_EQ(outcomeOf(core::MissionEnd::NodeLost), Result::NODE_LOST);
  EXPECT_EQ(std::string(outcomeName(Result::NODE_LOST)), "NODE_LOST");
  EXPECT_EQ(statusPhase(core::FollowerPhase::Turning), Status::TURNING);
  EXPECT_EQ(statusPhase(core::FollowerPhase::Hopping), Status::HOPPING);
  EXPECT_EQ(statusPhase(core::FollowerPhase::FinalAlign), Status::FINAL_ALIGN);
  EXPECT_EQ(statusPhase(core::FollowerPhase::Succeeded), Status::SUCCEEDED);
  EXPECT_EQ(statusPhase(core::FollowerPhase::Aborted), Status::ABORTED);
  EXPECT_EQ(statusPhase(core::FollowerPhase::Idle), Status::IDLE);
  EXPECT_EQ(std::string(missionPhaseName(Status::HOLDING)), "HOLDING");
  EXPECT_EQ(std::string(missionPhaseName(Status::CANCELED)), "CANCELED");
  EXPECT_EQ(std::string(missionPhaseName(Status::PLANNING)), "PLANNING");
  EXPECT_EQ(statusPhase(core::FollowerPhase::Approach), Status::APPROACH);
  EXPECT_EQ(std::string(missionPhaseName(Status::APPROACH)), "APPROACH");
  EXPECT_EQ(std::string(core::toString(core::FollowerPhase::Approach)), "APPROACH");
  EXPECT_EQ(std::string(missionPhaseName(200)), "UNKNOWN");
}

TEST(MissionConversions, PositionStdIsTheLargerAxisOfTheXyBlock)
{
  boost::array<double, 36> c{};
  c[0] = 0.04;  // x: 0.2 m
  c[7] = 0.01;  // y: 0.1 m
  c[35] = 1.0;  // heading: not part of it
  EXPECT_NEAR(positionStd(c), 0.2, 1e-12);
  c[0] = c[7] = 0.02;
  c[1] = c[6] = 0.02;  // fully correlated: variance 0.04 along the diagonal
  EXPECT_NEAR(positionStd(c), 0.2, 1e-12);
  c[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isinf(positionStd(c)));
}

TEST(MissionConversions, ParametersAreValidatedNamingTheField)
{
  ExecutiveParams params;
  EXPECT_EQ(params.validate(), "");
  params.default_algorithm = "dijkstra";
  EXPECT_NE(params.validate().find("'default_algorithm'"), std::string::npos) << params.validate();
  params = ExecutiveParams();
  params.supervisor.belief_timeout_s = 0.0;
  EXPECT_NE(params.validate().find("'belief_timeout_s'"), std::string::npos) << params.validate();
  params = ExecutiveParams();
  params.supervisor.follower.max_reattachments = -1;
  EXPECT_NE(params.validate().find("'max_reattachments'"), std::string::npos) << params.validate();
  params = ExecutiveParams();
  params.supervisor.final_settle_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(params.validate().find("'final_settle_s'"), std::string::npos) << params.validate();
  params = ExecutiveParams();
  params.xy_goal_tolerance_m = 0.0;
  EXPECT_NE(params.validate().find("'xy_goal_tolerance_m'"), std::string::npos) << params.validate();
}

TEST(MissionConversions, PoseGoalArrivalMeasuresTheBeliefAgainstTheRequestedPose)
{
  const MissionRequest request = poseGoalAt(1.0, 2.0);
  ResolvedGoal goal = goalAtState12(3.0, 0.41);
  // The belief at the state 0.41 m away, heading 0.02 rad across the +-pi seam from the requested yaw.
  PoseGoalArrival far = poseGoalArrival(request, goal, core::Pose2D{1.0, 2.41, 3.02 - 2.0 * M_PI}, 0.2, 0.1);
  EXPECT_NEAR(far.xy_error_m, 0.41, 1e-9);
  EXPECT_NEAR(far.yaw_error_rad, 0.02, 1e-9);
  EXPECT_FALSE(far.within_tolerance);
  EXPECT_NE(far.text.find("arrived at state 12 (0.41 m from the requested pose)"), std::string::npos) << far.text;
  EXPECT_NE(far.text.find("outside the xy tolerance"), std::string::npos) << far.text;

  goal.snap_distance_m = 0.1;
  PoseGoalArrival near = poseGoalArrival(request, goal, core::Pose2D{1.06, 2.08, 3.0}, 0.2, 0.1);
  EXPECT_NEAR(near.xy_error_m, 0.1, 1e-9);
  EXPECT_TRUE(near.within_tolerance) << near.text;
  EXPECT_EQ(near.text.find("outside"), std::string::npos) << near.text;
  // The position is judged on the state: a belief the controller left 0.15 m beyond it still succeeds.
  PoseGoalArrival belief_off = poseGoalArrival(request, goal, core::Pose2D{1.0, 2.25, 3.0}, 0.2, 0.1);
  EXPECT_NEAR(belief_off.xy_error_m, 0.25, 1e-9);
  EXPECT_TRUE(belief_off.within_tolerance) << belief_off.text;

  PoseGoalArrival turned = poseGoalArrival(request, goal, core::Pose2D{1.0, 2.0, 2.8}, 0.2, 0.1);
  EXPECT_FALSE(turned.within_tolerance);
  EXPECT_NE(turned.text.find("outside the yaw tolerance"), std::string::npos) << turned.text;

  goal.goal_heading_rad = std::numeric_limits<double>::quiet_NaN();  // a zero quaternion: no yaw to check
  PoseGoalArrival any_heading = poseGoalArrival(request, goal, core::Pose2D{1.0, 2.0, 2.8}, 0.2, 0.1);
  EXPECT_TRUE(std::isnan(any_heading.yaw_error_rad));
  EXPECT_TRUE(any_heading.within_tolerance) << any_heading.text;
  EXPECT_NE(any_heading.text.find("no yaw requested"), std::string::npos) << any_heading.text;
}

TEST(MissionConversions, AfterTheApproachTheBeliefIsJudgedAgainstTheRequest)
{
  const MissionRequest request = poseGoalAt(1.0, 2.0);
  const ResolvedGoal goal = goalAtState12(3.0, 0.41);  // beyond the tolerance: the approach flies to the request
  const PoseGoalArrival there = poseGoalArrival(request, goal, core::Pose2D{1.03, 2.04, 3.0}, 0.2, 0.1, true);
  EXPECT_NEAR(there.xy_error_m, 0.05, 1e-9);
  EXPECT_TRUE(there.within_tolerance) << there.text;
  EXPECT_NE(there.text.find("flew the approach to the requested pose from state 12 (0.41 m"), std::string::npos)
      << there.text;
  // Flown, but the belief ended beyond the tolerance of the request: outside it, whatever the state's distance.
  const PoseGoalArrival short_of = poseGoalArrival(request, goal, core::Pose2D{1.0, 2.25, 3.0}, 0.2, 0.1, true);
  EXPECT_FALSE(short_of.within_tolerance) << short_of.text;
  EXPECT_NE(short_of.text.find("outside the xy tolerance"), std::string::npos) << short_of.text;
  // Not flown (blocked): the state's distance decides, and the text says why there was no approach.
  const PoseGoalArrival blocked =
      poseGoalArrival(request, goal, core::Pose2D{1.0, 2.41, 3.0}, 0.2, 0.1, false, "the approach is blocked");
  EXPECT_FALSE(blocked.within_tolerance);
  EXPECT_NE(blocked.text.find("(no approach: the approach is blocked)"), std::string::npos) << blocked.text;
}
