// The mission executive's codes and parameters (no master): every outcome code has its own name, follower aborts
// and phases map to outcome codes and MissionStatus phases, the position std of a covariance, and parameter
// validation naming the field.
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/ros/mission_conversions.h"
#include "uav_mdp_nav/ros/mission_executive_params.h"

namespace
{
using namespace uav_mdp_nav;
using Result = uav_mdp_nav::NavigateToStateResult;
using Status = uav_mdp_nav::MissionStatus;
}  // namespace

TEST(MissionConversions, EveryOutcomeHasItsOwnName)
{
  const std::uint32_t codes[] = {
      Result::SUCCESS,   Result::FAILURE,     Result::CANCELED,       Result::INVALID_START,     Result::INVALID_GOAL,
      Result::NO_PLAN,   Result::NOT_READY,   Result::INTERNAL_ERROR, Result::PREEMPTED,         Result::TIMEOUT,
      Result::COLLISION, Result::MISSED_HOPS, Result::OFF_ROADMAP,    Result::LOST_LOCALIZATION, Result::SHUTDOWN};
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
  EXPECT_EQ(statusPhase(core::FollowerPhase::Turning), Status::TURNING);
  EXPECT_EQ(statusPhase(core::FollowerPhase::Hopping), Status::HOPPING);
  EXPECT_EQ(statusPhase(core::FollowerPhase::FinalAlign), Status::FINAL_ALIGN);
  EXPECT_EQ(statusPhase(core::FollowerPhase::Succeeded), Status::SUCCEEDED);
  EXPECT_EQ(statusPhase(core::FollowerPhase::Aborted), Status::ABORTED);
  EXPECT_EQ(statusPhase(core::FollowerPhase::Idle), Status::IDLE);
  EXPECT_EQ(std::string(missionPhaseName(Status::HOLDING)), "HOLDING");
  EXPECT_EQ(std::string(missionPhaseName(Status::CANCELED)), "CANCELED");
  EXPECT_EQ(std::string(missionPhaseName(Status::PLANNING)), "PLANNING");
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
}
