#pragma once

// A pose goal's final approach (roadmap/goal_approach.h) in a plan: the one extra directed hop after the goal state,
// priced as the planner prices a hop, so that the plan sells the whole flight to the requested pose.
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/roadmap/hop.h"

namespace uav_mdp_nav
{
namespace core
{
/// Multiplies the approach's estimate (estimateApproachHop) into `result`: its probability into
/// predicted_success_probability and every policy state's policy_success_probability, its mean time (the noise-free
/// one when no rollout arrived) into predicted_time_s and every finite policy_time_to_goal_s. Returns that time, s.
double addApproach(const HopEstimate& approach, PlanResult* result);

}  // namespace core
}  // namespace uav_mdp_nav
