#pragma once

// The planner's answer as the mission supervisor sees it: a typed status (never the message's text) and, when
// OK, the plan to fly.
#include <limits>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/mission/flight_plan.h"

namespace uav_mdp_nav
{
namespace core
{
/// Why the planner answered as it did (srv/Plan.srv's status constants, in the same order).
enum class PlannerStatus
{
  Ok = 0,
  NotReady,        ///< the transition estimate is still running: ask again
  BadAlgorithm,    ///< the request's algorithm is unknown
  BadStart,        ///< the start state is not a roadmap state
  BadGoal,         ///< the goal state is not a roadmap state
  Unreachable,     ///< no path of hops with p > 0 (A*: no hop path) leads to the goal
  NotWorthFlying,  ///< not sent by the planner (R2 answers every reachable goal); ends the mission as NoPlan
  /// a flown node's estimate parameters (gains, noise) differ from those of the estimate; ends the mission as NoPlan
  EstimateMismatch,
  BadOverride,  ///< the request's hop overrides are not usable (live re-planning)
};
const char* toString(PlannerStatus status);
/// The status of a number (srv/Plan.srv's constant); false when it is none of them.
bool plannerStatusFromNumber(int number, PlannerStatus* status);

struct PlanReply
{
  PlannerStatus status = PlannerStatus::NotReady;
  std::string message;  ///< for people: why, when not Ok
  std::vector<int> path;
  double path_success_probability = 0.0;
  double path_nominal_time_s = 0.0;
  double path_turn_time_s = 0.0;
  double predicted_success_probability = 0.0;  ///< PlanResult's: what the min_success_probability rule compares
  double predicted_time_s = 0.0;
  /// A pose goal's final approach priced as a hop (included in predicted_success_probability); NaN: none.
  double approach_success_probability = std::numeric_limits<double>::quiet_NaN();
  FlightPlan plan;  ///< states are the caller's (the reply carries ids only)
  /// Per state, following the policy: P(reach the goal) and the nominal time to it (reports).
  std::unordered_map<int, double> success_probability;
  std::unordered_map<int, double> time_to_goal_s;
};

}  // namespace core
}  // namespace uav_mdp_nav
