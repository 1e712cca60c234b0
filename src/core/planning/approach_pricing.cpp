#include "uav_mdp_nav/core/planning/approach_pricing.h"

#include <cmath>

namespace uav_mdp_nav
{
namespace core
{
double addApproach(const HopEstimate& approach, PlanResult* result)
{
  const double time_s = std::isfinite(approach.mean_time_s) ? approach.mean_time_s : approach.nominal_time_s;
  result->predicted_success_probability *= approach.probability;
  result->predicted_time_s += time_s;
  for (double& p : result->policy_success_probability)
  {
    p *= approach.probability;
  }
  for (double& t : result->policy_time_to_goal_s)
  {
    t += time_s;  // +inf (never reaches the goal) stays
  }
  return time_s;
}

}  // namespace core
}  // namespace uav_mdp_nav
