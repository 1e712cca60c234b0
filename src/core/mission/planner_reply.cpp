#include "uav_mdp_nav/core/mission/planner_reply.h"

namespace uav_mdp_nav
{
namespace core
{
const char* toString(PlannerStatus status)
{
  switch (status)
  {
    case PlannerStatus::Ok:
      return "OK";
    case PlannerStatus::NotReady:
      return "NOT_READY";
    case PlannerStatus::BadAlgorithm:
      return "BAD_ALGORITHM";
    case PlannerStatus::BadStart:
      return "BAD_START";
    case PlannerStatus::BadGoal:
      return "BAD_GOAL";
    case PlannerStatus::Unreachable:
      return "UNREACHABLE";
    case PlannerStatus::NotWorthFlying:
      return "NOT_WORTH_FLYING";
    case PlannerStatus::EstimateMismatch:
      return "ESTIMATE_MISMATCH";
    case PlannerStatus::BadOverride:
      return "BAD_OVERRIDE";
  }
  return "UNKNOWN";
}

bool plannerStatusFromNumber(int number, PlannerStatus* status)
{
  if (number < static_cast<int>(PlannerStatus::Ok) || number > static_cast<int>(PlannerStatus::BadOverride))
  {
    return false;
  }
  *status = static_cast<PlannerStatus>(number);
  return true;
}

}  // namespace core
}  // namespace uav_mdp_nav
