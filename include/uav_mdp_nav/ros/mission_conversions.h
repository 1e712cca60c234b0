#pragma once

// The mission executive's codes and names: NavigateToState outcome names, the follower's abort reasons and phases
// as outcome codes and MissionStatus phases, and the position std of a ROS pose covariance.
#include <cstdint>

#include <boost/array.hpp>

#include "uav_mdp_nav/MissionStatus.h"
#include "uav_mdp_nav/NavigateToStateAction.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/core/mission/policy_follower.h"

namespace uav_mdp_nav
{
/// "SUCCESS", "COLLISION", ... for a NavigateToStateResult outcome; "UNKNOWN" for anything else.
const char* outcomeName(std::uint32_t outcome);

/// The outcome of a follower abort; OffRoadmap is INVALID_START before the flight, OFF_ROADMAP during it.
std::uint32_t outcomeOf(core::FollowerAbort kind, bool before_flight);

/// The outcome code of how the supervisor ended a mission (None: FAILURE).
std::uint32_t outcomeOf(core::MissionEnd end);

/// The MissionStatus phase of a follower phase (Idle: IDLE).
std::uint8_t statusPhase(core::FollowerPhase phase);

/// The name of a MissionStatus phase constant ("UNKNOWN" outside them).
const char* missionPhaseName(std::uint8_t phase);

/// Square root of the larger eigenvalue of the (x, y) block of a ROS 6x6 pose covariance; +inf when not finite.
double positionStd(const boost::array<double, 36>& covariance);

}  // namespace uav_mdp_nav
