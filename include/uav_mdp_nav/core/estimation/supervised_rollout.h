#pragma once

// What the mission supervisor makes of a Monte Carlo rollout: the outcomes a mission's phase can have (arrived,
// collision, lost localization, timeout), the supervisor's settings the rollouts fly by, and one phase (a turn in
// place, a hop, the final alignment and its settle window) of an EKF rollout flown under the supervisor's rules. The
// rules are the mission layer's own classes (LocalizationHold for a hold, PolicyFollower for the attach rule and the
// timeouts' settings, MissionSupervisorParams for the limits): see docs/planning_notes.md, "What a rollout flies".
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/estimation/ekf_rollout.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/core/mission/policy_follower.h"
#include "uav_mdp_nav/core/roadmap/hop.h"

namespace uav_mdp_nav
{
namespace core
{
/// How long a hop rollout may fly.
enum class HopTimeoutRule
{
  Supervisor,       ///< the follower's hop timeout: max(min_hop_timeout_s, hop_time_factor x nominal); not arrived
                    ///< by then is a timeout, arrived (by the belief) beyond r a miss
  TimeLimitFactor,  ///< Algorithm 1: time_limit_factor x nominal, then judged by the distance to s' alone
};
const char* toString(HopTimeoutRule rule);  ///< "supervisor", "time_limit_factor"

/// The rollouts' supervision: which phases are estimated, and the supervisor's settings they fly by.
struct RolloutSupervisionParams
{
  bool estimate_phases = true;  ///< estimate PhaseRisks (the turn in place and the final alignment)
  int phase_turn_bins = 6;      ///< bins of |turn| in [0, pi] (6: 30 degrees each)
  int phase_samples = 0;        ///< rollouts per (state, bin) cell flown from drawn starts; 0: samples
  HopTimeoutRule hop_timeout_rule = HopTimeoutRule::Supervisor;
  /// The mission executive's settings (config/mission_executive.yaml's defaults); not declared here, the caller
  /// sets them from the supervisor it flies (evaluate from its own). Used: max_position_std_m,
  /// localization_recovery_timeout_s, final_settle_s and the follower's attach_radius_m, hop_time_factor,
  /// min_hop_timeout_s (they enter the cache key).
  MissionSupervisorParams supervisor;
  /// The supervisor's attach rule over the roadmap's states (PolicyFollower::nearestState); estimateTransitions
  /// builds it from its hops when null.
  std::shared_ptr<const PolicyFollower> attach;
  /// The headings of the hops out of each state (outgoingHeadings). Set (estimateTransitions sets it when the
  /// phases are estimated with EKF rollouts under the supervisor's rule), each successful hop rollout flies on into
  /// the turn or the final alignment at s' (estimation/phase_continuation.h); null: the hops alone.
  std::shared_ptr<const std::map<int, std::vector<double>>> continue_with;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declared fields of RolloutSupervisionParams (flat keys of config/mdp_planner.yaml, flags of plan/evaluate).
template <typename Visitor>
void visitFields(RolloutSupervisionParams& p, Visitor& v)
{
  v.field(param("estimate_phases", "",
                "estimate the risk of the turn in place at each state and of the final "
                "alignment at the goal (PhaseRisks)")
              .estimate()
              .cli("--estimate-phases"),
          p.estimate_phases);
  v.field(param("phase_turn_bins", "", "bins of |turn| in [0, pi] of the phase-risk tables")
              .atLeast(1)
              .estimate()
              .cli("--phase-turn-bins"),
          p.phase_turn_bins);
  v.field(param("phase_samples", "",
                "rollouts per (state, turn bin) of the phase-risk tables flown from drawn starts (EKF rollouts "
                "under the supervisor fly them on from the hops' arrivals instead); 0: samples")
              .atLeast(0)
              .estimate()
              .cli("--phase-samples"),
          p.phase_samples);
  v.field(param("hop_timeout_rule", "",
                "how long a hop rollout flies: supervisor (the follower's hop timeout; timeouts and misses counted "
                "apart) or time_limit_factor (Algorithm 1: judged by the distance at time_limit_factor x nominal)")
              .oneOf("supervisor|time_limit_factor")
              .estimate()
              .cli("--hop-timeout-rule"),
          p.hop_timeout_rule);
}

/// The supervisor's attach rule over these states (built once, shared by every worker).
std::shared_ptr<const PolicyFollower> attachRule(std::unordered_map<int, StatePosition> states,
                                                 const MissionSupervisorParams& supervisor);
/// The states of a hop list (both ends of every hop), by id.
std::unordered_map<int, StatePosition> hopStates(const std::vector<Hop>& hops);

/// How a supervised phase ended.
enum class PhaseEnd
{
  Arrived,           ///< the controller reported ARRIVED (and, with a settle window, still at its end)
  Collision,         ///< the true footprint touched an obstacle
  LostLocalization,  ///< held for localization longer than localization_recovery_timeout_s
  Timeout,           ///< not arrived within the phase's limit
};

/// One phase of an EKF rollout.
struct SupervisedPhase
{
  Pose2D start;               ///< the true pose it starts from (with `first`: s, the belief drawn around it)
  bool first = true;          ///< the rollout's first phase: EkfRollout::fly (else flyOn, the filter going on)
  Pose2D target;              ///< what the follower sends the controller
  double time_limit_s = 0.0;  ///< the follower's deadline for the phase (flying time; a hold restarts it)
  double settle_s = 0.0;      ///< > 0: the supervisor's settle window at the goal after ARRIVED (0: none)
};

struct SupervisedFlight
{
  PhaseEnd end = PhaseEnd::Timeout;
  Pose2D truth;         ///< the true pose at the end
  Pose2D belief;        ///< the belief at the end (what the supervisor attaches from)
  double time_s = 0.0;  ///< the phase's duration, holds included
  bool held = false;    ///< the supervisor held for localization at least once
};

/// Flies one phase with the controller acting on the EKF's belief, under the supervisor's rules: a belief whose
/// position std exceeds max_position_std_m starts a LocalizationHold (the drone hovers, readings and frames going
/// on) that resumes the phase when the belief is certain again or gives up after localization_recovery_timeout_s;
/// `is_free(time, true_pose, output)` false is a collision.
SupervisedFlight flySupervised(EkfRollout& ekf, const SupervisedPhase& phase, const ControllerParams& controller,
                               double dt_s, const MissionSupervisorParams& supervisor, const NoisyUnicycle& motion,
                               RandomSource& rng, const EkfRollout::StepVisitor& is_free);

}  // namespace core
}  // namespace uav_mdp_nav
