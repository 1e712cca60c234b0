#pragma once

// The mission's supervision, ROS-free and shared by the executive node and the in-process simulation (evaluate):
// the PolicyFollower (turn in place, hop, re-attach), the LocalizationHold (stop while the belief is missing,
// stale, jumping or too uncertain; reset the localizer; resume or give up), the settle at the goal, hop timeouts
// from the plan, the mission time limit, collisions and the planner's answers. Time and observations are passed
// in (docs/style.md 2); commands and events come out. docs/mission_supervisor.md lists every rule.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>

#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/mission/flight_plan.h"
#include "uav_mdp_nav/core/mission/hop_evidence.h"
#include "uav_mdp_nav/core/mission/localization_hold.h"
#include "uav_mdp_nav/core/mission/node_liveness.h"
#include "uav_mdp_nav/core/mission/planner_reply.h"
#include "uav_mdp_nav/core/mission/policy_follower.h"
#include "uav_mdp_nav/core/roadmap/goal_approach.h"

namespace uav_mdp_nav
{
namespace core
{
/// Every supervision setting (declared in visitFields below); config/mission_executive.yaml repeats these defaults
/// (test_mission_supervisor).
struct MissionSupervisorParams
{
  PolicyFollowerParams follower;
  double belief_timeout_s = 1.0;
  double max_position_std_m = 0.5;
  double max_belief_jump_m = 1.0;
  double localization_recovery_timeout_s = 30.0;
  bool reinitialize_localization = true;
  double reinit_position_std_m = 0.2;
  double reinit_heading_std_rad = 0.1;
  double final_settle_s = 2.0;
  double max_mission_time_s = 0.0;
  double node_loss_timeout_s = 1.0;
  double node_loss_abort_s = 15.0;
  /// A plan predicted to succeed below this is not flown (minSuccessRefusal); 0: every plan flies.
  double min_success_probability = 0.0;
  /// A hop failed in flight: ask the planner to re-solve with the hops' posteriors (replanRequest()).
  bool replan_on_failure = true;
  /// The Monte Carlo estimate's worth in flown attempts (the Beta prior's equivalent sample size).
  double replan_prior_strength = 5.0;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
  /// The hold's settings: a reset is confirmed by a belief within 3 reinit_position_std_m of it.
  LocalizationHoldParams holdParams() const;
};

/// The supervisor's declared fields (docs/parameters.md): mission_executive's flat keys, the follower's among them
/// (a group without prefix); evaluate's --max-position-std and --recovery-timeout.
template <typename Visitor>
void visitFields(MissionSupervisorParams& p, Visitor& v)
{
  v.field(param("belief_timeout_s", "s", "a belief older than this (by receipt) stops the drone: HOLDING").positive(),
          p.belief_timeout_s);
  v.field(param("max_position_std_m", "m", "a belief position std above this stops the drone: HOLDING")
              .positive()
              .cli("--max-position-std"),
          p.max_position_std_m);
  v.field(param("max_belief_jump_m", "m",
                "a belief jumping farther between two messages means the localizer restarted: HOLDING and a reset")
              .positive(),
          p.max_belief_jump_m);
  v.field(param("localization_recovery_timeout_s", "s",
                "a hold longer than this aborts LOST_LOCALIZATION, whatever it waits for")
              .positive()
              .cli("--recovery-timeout"),
          p.localization_recovery_timeout_s);
  v.field(param("reinitialize_localization", "",
                "after a stale or jumping belief, publish initialpose = the last good belief"),
          p.reinitialize_localization);
  v.field(param("reinit_position_std_m", "m",
                "std added to the reset's position variances; a belief within 3x it confirms the reset")
              .positive(),
          p.reinit_position_std_m);
  v.field(param("reinit_heading_std_rad", "rad", "std added to the reset's heading variance").positive(),
          p.reinit_heading_std_rad);
  v.field(param("final_settle_s", "s", "settle window at the goal: ARRIVED at its start and at its end before SUCCESS")
              .nonNegative(),
          p.final_settle_s);
  v.field(param("max_mission_time_s", "s", "abort TIMEOUT beyond this flight time; 0 = no limit").nonNegative(),
          p.max_mission_time_s);
  v.field(param("node_loss_timeout_s", "s",
                "a controller silent for longer than this is lost: the drone is stopped, HOLDING naming it")
              .positive(),
          p.node_loss_timeout_s);
  v.field(param("node_loss_abort_s", "s", "a lost node not back within this aborts NODE_LOST naming it").positive(),
          p.node_loss_abort_s);
  v.field(param("min_success_probability", "",
                "refuse (NO_PLAN) a plan whose predicted success is below this; 0 = fly every plan")
              .inRange(0.0, 1.0)
              .cli("--min-success"),
          p.min_success_probability);
  v.field(param("replan_on_failure", "",
                "a hop that fails in flight (missed, or held mid-hop) re-solves the plan with the flown hops' "
                "posteriors, from the state re-attached to")
              .cli("--replan"),
          p.replan_on_failure);
  v.field(param("replan_prior_strength", "",
                "the Monte Carlo estimate's worth in flown attempts: the Beta prior's equivalent sample size")
              .positive()
              .cli("--replan-prior-strength"),
          p.replan_prior_strength);
  v.group("", p.follower);
}

/// What the driver must do after a step.
enum class SupervisorCommand
{
  None,       ///< keep doing what the last command said
  SetTarget,  ///< send `target` to the controller
  Stop,       ///< stop the drone (hover) until the next SetTarget
  SendReset,  ///< reset the localizer to `reset_pose` (plus the reinit stds), the drone still stopped
};

/// What happened at a step (None on most).
enum class SupervisorEvent
{
  None,
  Started,     ///< the flight began at `follower().current_state`
  Turning,     ///< turning in place at current_state to face next_state
  Hopping,     ///< flying current_state -> next_state
  FinalAlign,  ///< at the goal, turning to its heading
  Approach,    ///< at the goal state: turning to face the requested pose, then flying to it
  Reattached,  ///< a turn or hop timed out: going on from the nearest state (reason says which)
  Holding,     ///< localization or a node lost: stopped (reason says why)
  Resumed,     ///< localization or the node back: re-attached at current_state
  Ended,       ///< the mission is over: end() says how
  Replanned,   ///< a re-solved plan replaced the policy: heading on from current_state (reason says why)
};
const char* toString(SupervisorEvent event);

/// How a mission ended.
enum class MissionEnd
{
  None,              ///< not ended
  Succeeded,         ///< at the goal state and heading, settled
  Canceled,          ///< cancel()
  InvalidGoal,       ///< the goal is not a state (the planner or the follower says so)
  InvalidStart,      ///< the start is off the roadmap, or the planner rejected it
  NoPlan,            ///< no policy action to follow, or the planner found no plan worth flying
  NotReady,          ///< the planner stayed not ready (the driver's wait ran out)
  OffRoadmap,        ///< re-attaching in flight found no state within attach_radius_m
  MissedHops,        ///< more missed hops than max_reattachments
  LostLocalization,  ///< held longer than localization_recovery_timeout_s
  NodeLost,          ///< a node the flight depends on stayed silent for node_loss_abort_s (reason names it)
  Collision,         ///< onCollision()
  Timeout,           ///< longer than max_mission_time_s
};
const char* toString(MissionEnd end);

/// The outcome of one step (valid until the next call).
struct SupervisorStep
{
  SupervisorCommand command = SupervisorCommand::None;
  Pose2D target;      ///< SetTarget
  Pose2D reset_pose;  ///< SendReset
  SupervisorEvent event = SupervisorEvent::None;
  MissionEnd end = MissionEnd::None;
  std::string reason;  ///< Reattached, Holding, Ended (not Succeeded): why
  /// A hop failed (replan_on_failure): ask the planner for replanRequest() and give its plan to replan(); the
  /// flight goes on with the current policy meanwhile.
  bool replan = false;
};

/// What a re-plan asks the planner for: from the state re-attached to, with the flown hops' posteriors.
struct ReplanRequest
{
  int start_state = -1;
  int goal_state = -1;
  double time_s = 0.0;  ///< when the failure was decided
  HopAttempts failed;   ///< the hop whose failure asked for it
  std::vector<HopOverride> overrides;
  std::string summary;  ///< "hop 12->15 failed 2 of 2: p 0.93 -> 0.66"
};

/// What the driver does with a planner reply.
struct PlanReplyDecision
{
  bool fly = false;                   ///< Ok: setPlan(reply.plan) and start()
  bool retry = false;                 ///< NotReady: ask again (the driver bounds the wait; then NotReady)
  MissionEnd end = MissionEnd::None;  ///< otherwise: the mission ends so
};
/// Decides on the status alone, never on the message.
PlanReplyDecision decidePlanReply(PlannerStatus status);
/// The minimum-success rule for a plan the planner answered: empty when it may fly, otherwise why not, naming
/// min_success_probability and both numbers. Every driver (the executive, evaluate) applies it.
std::string minSuccessRefusal(double predicted_success_probability, double min_success_probability);

class MissionSupervisor
{
public:
  /// Throws std::invalid_argument naming the field on invalid params.
  explicit MissionSupervisor(const MissionSupervisorParams& params = {});

  /// Takes the plan to fly (states alone are enough for nearestState()). Allocates what the steps need.
  void setPlan(FlightPlan plan);
  /// The state nearest to (x, y) within attach_radius_m, -1 if none (needs setPlan).
  int nearestState(double x, double y) const;

  /// Starts flying to goal_state (goal_heading_rad NaN: keep the last hop's heading) from the latest belief.
  /// approach: a pose goal's final approach from goal_state (flown when approach->fly), null: none.
  const SupervisorStep& start(int goal_state, double goal_heading_rad, double time_s,
                              const GoalApproach* approach = nullptr);
  /// One supervision step. arrived: the controller reports ARRIVED at the last target sent, in a status newer
  /// than that target. reset_listener: a reset sent now would be received (the localizer subscribes it).
  /// Allocates nothing on a step without an event.
  const SupervisorStep& step(double time_s, bool arrived, bool reset_listener);
  /// Ends the mission (Canceled).
  const SupervisorStep& cancel();
  /// After step().replan: the re-solved plan (same states) replaces the policy from the current state on
  /// (Replanned, reason: the request's summary and the route). Re-attachments so far are kept.
  const SupervisorStep& replan(FlightPlan plan, double time_s);
  /// The latest re-plan request (valid after a step with replan).
  const ReplanRequest& replanRequest() const { return replan_request_; }
  const HopEvidence& hopEvidence() const { return evidence_; }

  /// A belief: its pose, position std (m) and receipt time. Returns whether it is a good one (certain enough and
  /// not after a jump or during a hold): the pose a later reset goes back to.
  bool onBelief(const Pose2D& pose, double position_std_m, double time_s);
  /// A belief that could not be used (non-finite, wrong frame): the reason holds until the next good one.
  void onBeliefRejected(const std::string& why);
  void onCollision() { collided_ = true; }
  /// A status from the controller, received at time_s, that can hear targets (connected). A controller never heard
  /// is not judged; once heard, silence beyond node_loss_timeout_s holds the flight (in-process drivers never call
  /// this).
  void onControllerStatus(double time_s) { controller_.heard(time_s); }

  /// Empty when the latest belief is fresh and certain enough at now_s, otherwise why not. *needs_reset: the
  /// belief is missing, stale, rejected or jumped (not merely uncertain).
  std::string localizationProblem(double now_s, bool* needs_reset = nullptr) const;

  bool flying() const { return flying_; }
  bool holding() const { return hold_.holding() || node_hold_; }
  const FollowerOutput& follower() const { return follower_->output(); }
  /// Whether the mission's approach was flown to the requested pose (the final alignment is there).
  bool approachFlown() const { return follower_->approachFlown(); }
  /// Re-attachments so far, resumptions after a hold included.
  int reattachments() const;
  const Pose2D& belief() const { return belief_; }
  double flightStartTime() const { return flight_start_s_; }
  const MissionSupervisorParams& params() const { return params_; }

private:
  const SupervisorStep& end(MissionEnd end, const std::string& reason);
  const SupervisorStep& endOnAbort(bool before_flight);
  const SupervisorStep& followed(const FollowerOutput& before);
  bool problemNow(double now_s, bool* needs_reset);
  /// The node-loss hold at this step: true when it decided the step (step_ says what).
  bool nodeLossStep(double time_s);
  /// Re-attaches from the belief after a hold (the follower restarts) and sends the target.
  const SupervisorStep& resumeFlight(double time_s);
  void setTargetCommand(const Pose2D& target);
  /// The flown hop's attempt, when `before` was hopping and `out` is no longer on that hop.
  void recordHopOutcome(const FollowerOutput& before, const FollowerOutput& out, bool failed);
  /// A hold began: the hop flown, if any, failed.
  void recordInterruptedHop();
  /// Marks the step a re-plan request when a hop failed since the last one and the flight goes on.
  void requestReplanIfFailed(double time_s);
  void setNominalHopTimes();

  MissionSupervisorParams params_;
  FlightPlan plan_;
  std::unique_ptr<PolicyFollower> follower_;
  LocalizationHold hold_;
  NodeLiveness controller_{"switching_controller", "status"};
  bool node_hold_ = false;
  double node_hold_start_s_ = 0.0;
  SupervisorStep step_;
  LocalizationSample sample_;
  FollowerOutput before_;

  int goal_state_ = -1;
  double goal_heading_rad_ = 0.0;
  bool flying_ = false;
  bool collided_ = false;
  double flight_start_s_ = 0.0;
  int reattach_base_ = 0;
  bool settle_open_ = false;
  double settle_start_s_ = 0.0;
  HopEvidence evidence_;
  const HopAttempts* pending_failure_ = nullptr;  ///< a failure not yet re-planned for
  bool hold_failure_recorded_ = false;
  ReplanRequest replan_request_;

  bool has_belief_ = false;
  Pose2D belief_;
  double belief_std_m_ = 0.0;
  double belief_time_s_ = -std::numeric_limits<double>::infinity();
  std::string belief_rejected_;
  bool has_good_belief_ = false;
  Pose2D good_belief_;
  double jump_m_ = 0.0;       ///< the last jump above max_belief_jump_m (0: none pending)
  bool freeze_good_ = false;  ///< a jump or a hold: beliefs are not good until the flight resumes
};

/// How an in-process driver (mission_simulation) feeds the supervisor at one control step: this step's belief,
/// received now, then the step; a reset always reaches the in-process localizer.
const SupervisorStep& superviseInProcess(MissionSupervisor& supervisor, const Pose2D& belief, double position_std_m,
                                         bool arrived, double time_s);

}  // namespace core
}  // namespace uav_mdp_nav
