#include "uav_mdp_nav/ros/mission_conversions.h"

#include <cmath>
#include <limits>

#include "uav_mdp_nav/ros/conversions.h"

namespace uav_mdp_nav
{
const char* outcomeName(std::uint32_t outcome)
{
  switch (outcome)
  {
    case uav_mdp_nav::NavigateToStateResult::SUCCESS:
      return "SUCCESS";
    case uav_mdp_nav::NavigateToStateResult::FAILURE:
      return "FAILURE";
    case uav_mdp_nav::NavigateToStateResult::CANCELED:
      return "CANCELED";
    case uav_mdp_nav::NavigateToStateResult::INVALID_START:
      return "INVALID_START";
    case uav_mdp_nav::NavigateToStateResult::INVALID_GOAL:
      return "INVALID_GOAL";
    case uav_mdp_nav::NavigateToStateResult::NO_PLAN:
      return "NO_PLAN";
    case uav_mdp_nav::NavigateToStateResult::NOT_READY:
      return "NOT_READY";
    case uav_mdp_nav::NavigateToStateResult::INTERNAL_ERROR:
      return "INTERNAL_ERROR";
    case uav_mdp_nav::NavigateToStateResult::PREEMPTED:
      return "PREEMPTED";
    case uav_mdp_nav::NavigateToStateResult::TIMEOUT:
      return "TIMEOUT";
    case uav_mdp_nav::NavigateToStateResult::COLLISION:
      return "COLLISION";
    case uav_mdp_nav::NavigateToStateResult::MISSED_HOPS:
      return "MISSED_HOPS";
    case uav_mdp_nav::NavigateToStateResult::OFF_ROADMAP:
      return "OFF_ROADMAP";
    case uav_mdp_nav::NavigateToStateResult::OUTSIDE_GOAL_TOLERANCE:
      return "OUTSIDE_GOAL_TOLERANCE";
    case uav_mdp_nav::NavigateToStateResult::LOST_LOCALIZATION:
      return "LOST_LOCALIZATION";
    case uav_mdp_nav::NavigateToStateResult::NODE_LOST:
      return "NODE_LOST";
    case uav_mdp_nav::NavigateToStateResult::SHUTDOWN:
      return "SHUTDOWN";
  }
  return "UNKNOWN";
}

std::uint32_t outcomeOf(core::FollowerAbort kind, bool before_flight)
{
  switch (kind)
  {
    case core::FollowerAbort::GoalNotAState:
      return uav_mdp_nav::NavigateToStateResult::INVALID_GOAL;
    case core::FollowerAbort::OffRoadmap:
      return before_flight ? uav_mdp_nav::NavigateToStateResult::INVALID_START
                           : uav_mdp_nav::NavigateToStateResult::OFF_ROADMAP;
    case core::FollowerAbort::NoAction:
      return uav_mdp_nav::NavigateToStateResult::NO_PLAN;
    case core::FollowerAbort::MissedHops:
      return uav_mdp_nav::NavigateToStateResult::MISSED_HOPS;
    case core::FollowerAbort::None:
      break;
  }
  return uav_mdp_nav::NavigateToStateResult::FAILURE;
}

std::uint32_t outcomeOf(core::MissionEnd end)
{
  using Result = uav_mdp_nav::NavigateToStateResult;
  switch (end)
  {
    case core::MissionEnd::Succeeded:
      return Result::SUCCESS;
    case core::MissionEnd::Canceled:
      return Result::CANCELED;
    case core::MissionEnd::InvalidGoal:
      return Result::INVALID_GOAL;
    case core::MissionEnd::InvalidStart:
      return Result::INVALID_START;
    case core::MissionEnd::NoPlan:
      return Result::NO_PLAN;
    case core::MissionEnd::NotReady:
      return Result::NOT_READY;
    case core::MissionEnd::OffRoadmap:
      return Result::OFF_ROADMAP;
    case core::MissionEnd::MissedHops:
      return Result::MISSED_HOPS;
    case core::MissionEnd::LostLocalization:
      return Result::LOST_LOCALIZATION;
    case core::MissionEnd::Collision:
      return Result::COLLISION;
    case core::MissionEnd::Timeout:
      return Result::TIMEOUT;
    case core::MissionEnd::NodeLost:
      return Result::NODE_LOST;
    case core::MissionEnd::None:
      break;
  }
  return Result::FAILURE;
}

std::uint8_t statusPhase(core::FollowerPhase phase)
{
  switch (phase)
  {
    case core::FollowerPhase::Turning:
      return uav_mdp_nav::MissionStatus::TURNING;
    case core::FollowerPhase::Hopping:
      return uav_mdp_nav::MissionStatus::HOPPING;
    case core::FollowerPhase::FinalAlign:
      return uav_mdp_nav::MissionStatus::FINAL_ALIGN;
    case core::FollowerPhase::Approach:
      return uav_mdp_nav::MissionStatus::APPROACH;
    case core::FollowerPhase::Succeeded:
      return uav_mdp_nav::MissionStatus::SUCCEEDED;
    case core::FollowerPhase::Aborted:
      return uav_mdp_nav::MissionStatus::ABORTED;
    case core::FollowerPhase::Idle:
      break;
  }
  return uav_mdp_nav::MissionStatus::IDLE;
}

const char* missionPhaseName(std::uint8_t phase)
{
  static const char* const kNames[] = {"IDLE",    "PLANNING",  "TURNING", "HOPPING",  "FINAL_ALIGN",
                                       "HOLDING", "SUCCEEDED", "ABORTED", "CANCELED", "APPROACH"};
  return phase < sizeof(kNames) / sizeof(kNames[0]) ? kNames[phase] : "UNKNOWN";
}

/// Square root of the larger eigenvalue of the (x, y) block of a ROS 6x6 pose covariance.
double positionStd(const boost::array<double, 36>& c)
{
  const double a = c[poseCovarianceIndex(0, 0)], b = c[poseCovarianceIndex(0, 1)], d = c[poseCovarianceIndex(1, 1)];
  const double largest = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  return std::isfinite(largest) && largest >= 0.0 ? std::sqrt(largest) : std::numeric_limits<double>::infinity();
}

}  // namespace uav_mdp_nav
