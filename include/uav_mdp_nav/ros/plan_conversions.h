#pragma once

// The planner's answers as ROS messages: the Plan service response, the Policy message, the path and the rviz
// markers of the transition estimate.
#include <string>
#include <vector>

#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include "uav_mdp_nav/Plan.h"
#include "uav_mdp_nav/Policy.h"
#include "uav_mdp_nav/core/mission/planner_reply.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
/// Fills a successful response (status OK, success = true) from a plan that is worth flying.
void toResponse(const core::PlanResult& result, uav_mdp_nav::Plan::Response* response);

/// The request's hop overrides (live re-planning); false with *error naming the field when override_from,
/// override_to and override_p differ in length or a probability is not in [0, 1].
bool hopOverridesFromMsg(const uav_mdp_nav::Plan::Request& request, std::vector<core::HopOverride>* overrides,
                         std::string* error);

/// Marks a response as failed: status (not Ok), success false, message.
void setFailure(core::PlannerStatus status, const std::string& message, uav_mdp_nav::Plan::Response* response);

/// The reply as the mission supervisor takes it: the typed status, and for OK the policy with each policy hop's
/// nominal and turn times (the plan's states are left to the caller: the reply carries ids only). Throws
/// std::invalid_argument naming the field for an unknown status number, or OK with policy arrays of unequal
/// lengths.
core::PlanReply fromMsg(const uav_mdp_nav::Plan::Response& response);

uav_mdp_nav::Policy toPolicyMsg(const core::PlanResult& result, const std::string& frame_id);

/// The path's states as poses, each facing the next state (the heading the hop manoeuvre arrives with); the last
/// keeps the heading of the last hop.
nav_msgs::Path toPathMsg(const core::PlanResult& result, const core::Roadmap& roadmap, const std::string& frame_id);

/// Namespace "hops": a line per directed hop, shifted `offset_m` to its right so both directions show, coloured
/// by its success probability from red (0) to green (1). Namespace "path" (only with a path): the path as a wide
/// line strip. Hops between unknown states are skipped.
visualization_msgs::MarkerArray transitionMarkers(const core::Roadmap& roadmap,
                                                  const std::vector<core::HopEstimate>& estimates,
                                                  const std::vector<int>& path, const std::string& frame_id,
                                                  double offset_m = 0.04);

}  // namespace uav_mdp_nav
