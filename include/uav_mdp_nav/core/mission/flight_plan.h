#pragma once

// What the mission supervisor flies: the roadmap's state positions, the policy, and per policy hop its noise-free
// time and the turn in place before it (both from the planner), which set the hop's timeout, and its success
// probability (what live re-planning weighs the flown attempts against).
#include <cstdint>
#include <unordered_map>

#include "uav_mdp_nav/core/mission/policy_follower.h"

namespace uav_mdp_nav
{
namespace core
{
struct FlightPlan
{
  std::unordered_map<int, StatePosition> states;
  std::unordered_map<int, int> next_state;  ///< the policy: next state per state (-1: none)
  /// Per hop (hopKey): the noise-free time of the hop (the estimate's nominal_time_s) ...
  std::unordered_map<std::uint64_t, double> hop_nominal_time_s;
  /// ... and of the turn in place at its start (turn_time.h), s. Missing: 0.
  std::unordered_map<std::uint64_t, double> hop_turn_time_s;
  /// Per hop (hopKey): the success probability the plan was solved with, the prior of live re-planning
  /// (mission/hop_evidence.h). Missing: 1.
  std::unordered_map<std::uint64_t, double> hop_success_probability;
};

}  // namespace core
}  // namespace uav_mdp_nav
