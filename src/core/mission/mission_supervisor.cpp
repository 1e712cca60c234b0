#include "uav_mdp_nav/core/mission/mission_supervisor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace uav_mdp_nav
{
namespace core
{
std::string MissionSupervisorParams::validate() const
{
  return checkFields("mission supervisor parameter", *this).error();
}

LocalizationHoldParams MissionSupervisorParams::holdParams() const
{
  LocalizationHoldParams hold;
  hold.recovery_timeout_s = localization_recovery_timeout_s;
  hold.reinitialize = reinitialize_localization;
  hold.reset_confirm_radius_m = 3.0 * reinit_position_std_m;
  return hold;
}

const char* toString(SupervisorEvent event)
{
  switch (event)
  {
    case SupervisorEvent::None:
      return "none";
    case SupervisorEvent::Started:
      return "started";
    case SupervisorEvent::Turning:
      return "turning";
    case SupervisorEvent::Hopping:
      return "hopping";
    case SupervisorEvent::FinalAlign:
      return "final_align";
    case SupervisorEvent::Approach:
      return "approach";
    case SupervisorEvent::Reattached:
      return "reattached";
    case SupervisorEvent::Holding:
      return "holding";
    case SupervisorEvent::Resumed:
      return "resumed";
    case SupervisorEvent::Ended:
      return "ended";
    case SupervisorEvent::Replanned:
      return "replanned";
  }
  return "unknown";
}

const char* toString(MissionEnd end)
{
  switch (end)
  {
    case MissionEnd::None:
      return "none";
    case MissionEnd::Succeeded:
      return "succeeded";
    case MissionEnd::Canceled:
      return "canceled";
    case MissionEnd::InvalidGoal:
      return "invalid_goal";
    case MissionEnd::InvalidStart:
      return "invalid_start";
    case MissionEnd::NoPlan:
      return "no_plan";
    case MissionEnd::NotReady:
      return "not_ready";
    case MissionEnd::OffRoadmap:
      return "off_roadmap";
    case MissionEnd::MissedHops:
      return "missed_hops";
    case MissionEnd::LostLocalization:
      return "lost_localization";
    case MissionEnd::Collision:
      return "collision";
    case MissionEnd::Timeout:
      return "timeout";
    case MissionEnd::NodeLost:
      return "node_lost";
  }
  return "unknown";
}

PlanReplyDecision decidePlanReply(PlannerStatus status)
{
  PlanReplyDecision decision;
  switch (status)
  {
    case PlannerStatus::Ok:
      decision.fly = true;
      break;
    case PlannerStatus::NotReady:
      decision.retry = true;
      break;
    case PlannerStatus::BadGoal:
      decision.end = MissionEnd::InvalidGoal;
      break;
    case PlannerStatus::BadStart:
      decision.end = MissionEnd::InvalidStart;
      break;
    case PlannerStatus::BadAlgorithm:
    case PlannerStatus::Unreachable:
    case PlannerStatus::NotWorthFlying:
    case PlannerStatus::EstimateMismatch:
    case PlannerStatus::BadOverride:
      decision.end = MissionEnd::NoPlan;
      break;
  }
  return decision;
}

std::string minSuccessRefusal(double predicted_success_probability, double min_success_probability)
{
  if (!(predicted_success_probability < min_success_probability))
  {
    return "";
  }
  std::ostringstream why;
  why << "the plan's predicted success " << predicted_success_probability << " is below min_success_probability "
      << min_success_probability << ": not flown";
  return why.str();
}

namespace
{
const MissionSupervisorParams& validated(const MissionSupervisorParams& params)
{
  const std::string error = params.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  return params;
}
}  // namespace

MissionSupervisor::MissionSupervisor(const MissionSupervisorParams& params)
  : params_(validated(params)), hold_(params_.holdParams())
{
  follower_ = std::make_unique<PolicyFollower>(std::unordered_map<int, StatePosition>{}, params_.follower);
  step_.reason.reserve(256);
  sample_.problem.reserve(256);
  before_.reason.reserve(256);
}

void MissionSupervisor::setPlan(FlightPlan plan)
{
  plan_ = std::move(plan);
  follower_ = std::make_unique<PolicyFollower>(plan_.states, params_.follower);
  setNominalHopTimes();
  flying_ = false;
}

void MissionSupervisor::setNominalHopTimes()
{
  for (const auto& [key, nominal_s] : plan_.hop_nominal_time_s)
  {
    // One hop timeout rule for every driver: the hop's noise-free time plus the turn in place before it.
    const auto turn = plan_.hop_turn_time_s.find(key);
    const double turn_s = turn != plan_.hop_turn_time_s.end() && std::isfinite(turn->second) ? turn->second : 0.0;
    if (std::isfinite(nominal_s))
    {
      follower_->setNominalHopTime(static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffULL),
                                   nominal_s + turn_s);
    }
  }
}

int MissionSupervisor::nearestState(double x, double y) const
{
  return follower_->nearestState(x, y);
}

int MissionSupervisor::reattachments() const
{
  return reattach_base_ + follower_->output().reattachments;
}

bool MissionSupervisor::onBelief(const Pose2D& pose, double position_std_m, double time_s)
{
  const double jump_m = std::hypot(pose.x - belief_.x, pose.y - belief_.y);
  if (has_belief_ && jump_m > params_.max_belief_jump_m && !freeze_good_)
  {
    jump_m_ = jump_m;  // the localizer restarted (or was reset): the next step decides
    freeze_good_ = true;
  }
  belief_ = pose;
  belief_std_m_ = position_std_m;
  belief_time_s_ = time_s;
  has_belief_ = true;
  belief_rejected_.clear();
  // While frozen (holding, or after a jump) a respawned localizer's beliefs are not good: a reset must go back to
  // where the drone was, not to the localizer's initial pose.
  const bool good = position_std_m <= params_.max_position_std_m && !freeze_good_;
  if (good)
  {
    good_belief_ = pose;
    has_good_belief_ = true;
  }
  return good;
}

void MissionSupervisor::onBeliefRejected(const std::string& why)
{
  belief_rejected_ = why;
}

std::string MissionSupervisor::localizationProblem(double now_s, bool* needs_reset) const
{
  bool stale = true;
  std::string problem;
  if (!has_belief_)
  {
    problem = "no belief received";
  }
  else if (now_s - belief_time_s_ > params_.belief_timeout_s)
  {
    std::ostringstream why;
    why << "belief stale (" << now_s - belief_time_s_ << " s old, belief_timeout_s " << params_.belief_timeout_s << ")";
    problem = why.str();
  }
  else if (!belief_rejected_.empty())
  {
    problem = belief_rejected_;
  }
  else
  {
    stale = false;
    if (!(belief_std_m_ <= params_.max_position_std_m))
    {
      std::ostringstream why;
      why << "belief too uncertain (position std " << belief_std_m_ << " m > max_position_std_m "
          << params_.max_position_std_m << ")";
      problem = why.str();
    }
  }
  if (needs_reset != nullptr)
  {
    *needs_reset = stale;
  }
  return problem;
}

bool MissionSupervisor::problemNow(double now_s, bool* needs_reset)
{
  const bool fresh = has_belief_ && now_s - belief_time_s_ <= params_.belief_timeout_s && belief_rejected_.empty();
  if (fresh && belief_std_m_ <= params_.max_position_std_m && jump_m_ == 0.0)
  {
    *needs_reset = false;
    sample_.problem.clear();
    return false;  // the steady case: nothing to build
  }
  sample_.problem = localizationProblem(now_s, needs_reset);
  if (jump_m_ > 0.0 && sample_.problem.empty())
  {
    std::ostringstream why;
    why << "belief jumped " << jump_m_ << " m (max_belief_jump_m " << params_.max_belief_jump_m
        << "): the localizer restarted?";
    sample_.problem = why.str();
    *needs_reset = true;
  }
  jump_m_ = 0.0;
  return !sample_.problem.empty();
}

const SupervisorStep& MissionSupervisor::end(MissionEnd end, const std::string& reason)
{
  flying_ = false;
  step_.command = SupervisorCommand::Stop;
  step_.event = SupervisorEvent::Ended;
  step_.end = end;
  step_.reason = reason;
  return step_;
}

const SupervisorStep& MissionSupervisor::endOnAbort(bool before_flight)
{
  const FollowerOutput& out = follower_->output();
  switch (out.abort_kind)
  {
    case FollowerAbort::GoalNotAState:
      return end(MissionEnd::InvalidGoal, out.reason);
    case FollowerAbort::OffRoadmap:
      return end(before_flight ? MissionEnd::InvalidStart : MissionEnd::OffRoadmap, out.reason);
    case FollowerAbort::NoAction:
      return end(MissionEnd::NoPlan, out.reason);
    case FollowerAbort::MissedHops:
      return end(MissionEnd::MissedHops, out.reason);
    case FollowerAbort::None:
      break;
  }
  return end(MissionEnd::NoPlan, out.reason);
}

void MissionSupervisor::setTargetCommand(const Pose2D& target)
{
  step_.command = SupervisorCommand::SetTarget;
  step_.target = target;
  settle_open_ = false;  // ARRIVED must be reported for the new target
}

const SupervisorStep& MissionSupervisor::start(int goal_state, double goal_heading_rad, double time_s,
                                               const GoalApproach* approach)
{
  step_ = SupervisorStep{};
  goal_state_ = goal_state;
  goal_heading_rad_ = goal_heading_rad;
  collided_ = false;
  reattach_base_ = 0;
  jump_m_ = 0.0;
  freeze_good_ = false;
  hold_ = LocalizationHold(params_.holdParams());
  node_hold_ = false;
  flight_start_s_ = time_s;
  if (approach != nullptr && approach->fly && approach->from_state == goal_state)
  {
    follower_->setApproach(approach->x, approach->y);
  }
  else
  {
    follower_->clearApproach();
  }
  evidence_.clear();
  pending_failure_ = nullptr;
  hold_failure_recorded_ = false;
  const FollowerOutput& out = follower_->start(plan_.next_state, goal_state, goal_heading_rad, belief_, time_s);
  if (out.phase == FollowerPhase::Aborted)
  {
    return endOnAbort(true);
  }
  flying_ = true;
  setTargetCommand(out.target);
  step_.event = SupervisorEvent::Started;
  return step_;
}

const SupervisorStep& MissionSupervisor::cancel()
{
  follower_->cancel();
  return end(MissionEnd::Canceled, "canceled");
}

const SupervisorStep& MissionSupervisor::followed(const FollowerOutput& before)
{
  const FollowerOutput& out = follower_->output();
  if (out.phase == FollowerPhase::Aborted)
  {
    return endOnAbort(false);
  }
  if (out.phase == FollowerPhase::Succeeded)
  {
    flying_ = false;
    step_.event = SupervisorEvent::Ended;
    step_.end = MissionEnd::Succeeded;
    return step_;  // the controller keeps holding the goal
  }
  const bool same_target = before.phase == out.phase && before.has_target == out.has_target &&
                           before.target.x == out.target.x && before.target.y == out.target.y &&
                           before.target.theta == out.target.theta;
  if (!same_target && out.has_target)
  {
    setTargetCommand(out.target);
  }
  if (!out.reason.empty())
  {
    step_.event = SupervisorEvent::Reattached;
    step_.reason = out.reason;
  }
  else if (out.phase != before.phase || out.current_state != before.current_state ||
           out.next_state != before.next_state)
  {
    step_.event = out.phase == FollowerPhase::Turning    ? SupervisorEvent::Turning
                  : out.phase == FollowerPhase::Hopping  ? SupervisorEvent::Hopping
                  : out.phase == FollowerPhase::Approach ? SupervisorEvent::Approach
                                                         : SupervisorEvent::FinalAlign;
  }
  return step_;
}

const SupervisorStep& MissionSupervisor::step(double time_s, bool arrived, bool reset_listener)
{
  step_.command = SupervisorCommand::None;
  step_.event = SupervisorEvent::None;
  step_.end = MissionEnd::None;
  step_.reason.clear();
  step_.replan = false;
  if (!flying_)
  {
    return step_;
  }
  if (collided_)
  {
    return end(MissionEnd::Collision, "collision reported");
  }
  if (params_.max_mission_time_s > 0.0 && time_s - flight_start_s_ > params_.max_mission_time_s)
  {
    std::ostringstream why;
    why << "flight longer than max_mission_time_s (" << params_.max_mission_time_s << " s)";
    return end(MissionEnd::Timeout, why.str());
  }

  if (nodeLossStep(time_s))
  {
    return step_;
  }
  bool needs_reset = false;
  if (problemNow(time_s, &needs_reset) || hold_.holding())
  {
    sample_.needs_reset = needs_reset;
    sample_.reset_listener = reset_listener;
    sample_.belief = belief_;
    sample_.belief_time_s = belief_time_s_;
    const HoldAction action = hold_.update(sample_, time_s);
    sample_.problem.clear();
    switch (action)
    {
      case HoldAction::Fly:
        break;
      case HoldAction::StartHold:
        recordInterruptedHop();
        freeze_good_ = true;
        step_.command = SupervisorCommand::Stop;
        step_.event = SupervisorEvent::Holding;
        step_.reason = hold_.reason();
        return step_;
      case HoldAction::Wait:
        return step_;
      case HoldAction::SendReset:
        if (has_good_belief_)
        {
          step_.command = SupervisorCommand::SendReset;
          step_.reset_pose = good_belief_;
          hold_.resetSent(good_belief_, time_s);
        }
        return step_;
      case HoldAction::Abort:
        return end(MissionEnd::LostLocalization, hold_.reason());
      case HoldAction::Resume:
        jump_m_ = 0.0;  // a reset moved the belief too
        freeze_good_ = false;
        return resumeFlight(time_s);
    }
  }

  // At the goal, a settle window of final_settle_s opens at the first ARRIVED and succeeds if ARRIVED holds at its
  // end: a marker correction right after arrival moves the belief and is flown out within the window, while a
  // hover that drifts in and out of the controller's tolerance does not restart it. A window that ends without
  // ARRIVED opens again at the next one.
  const FollowerPhase phase = follower_->output().phase;
  bool settled = arrived;
  if (phase == FollowerPhase::FinalAlign)
  {
    const bool window_over = settle_open_ && time_s - settle_start_s_ >= params_.final_settle_s;
    settled = window_over && arrived;
    if (!settle_open_ && arrived)
    {
      settle_open_ = true;
      settle_start_s_ = time_s;
      settled = params_.final_settle_s <= 0.0;
    }
    else if (window_over && !arrived)
    {
      settle_open_ = false;
    }
  }
  else
  {
    settle_open_ = false;
  }
  before_ = follower_->output();
  const FollowerOutput& out = follower_->update(belief_, settled, time_s);
  // A hop is left by arriving (heading on from its end) or, not arrived, by missing it (its timeout re-attached or
  // aborted).
  recordHopOutcome(before_, out, !settled);
  followed(before_);
  if (step_.event == SupervisorEvent::Reattached)
  {
    requestReplanIfFailed(time_s);
  }
  return step_;
}

void MissionSupervisor::recordHopOutcome(const FollowerOutput& before, const FollowerOutput& out, bool failed)
{
  if (before.phase != FollowerPhase::Hopping ||
      (out.phase == FollowerPhase::Hopping && out.current_state == before.current_state))
  {
    return;
  }
  const auto planned = plan_.hop_success_probability.find(hopKey(before.current_state, before.next_state));
  const double prior_p = planned != plan_.hop_success_probability.end() ? planned->second : 1.0;
  evidence_.record(before.current_state, before.next_state, prior_p, !failed);
  if (failed)
  {
    pending_failure_ = evidence_.attempts(before.current_state, before.next_state);
  }
}

void MissionSupervisor::recordInterruptedHop()
{
  if (!hold_failure_recorded_)  // one failure per interruption, whichever hold (node, localization) began it
  {
    recordHopOutcome(follower_->output(), FollowerOutput{}, true);
    hold_failure_recorded_ = true;
  }
}

void MissionSupervisor::requestReplanIfFailed(double time_s)
{
  if (!params_.replan_on_failure || pending_failure_ == nullptr || !flying_)
  {
    return;
  }
  replan_request_.start_state = follower_->output().current_state;
  replan_request_.goal_state = goal_state_;
  replan_request_.time_s = time_s;
  replan_request_.failed = *pending_failure_;
  replan_request_.overrides = evidence_.overrides(params_.replan_prior_strength);
  replan_request_.summary = describeHopEvidence(*pending_failure_, params_.replan_prior_strength);
  pending_failure_ = nullptr;
  step_.replan = true;
}

const SupervisorStep& MissionSupervisor::replan(FlightPlan plan, double time_s)
{
  step_ = SupervisorStep{};
  if (!flying_)
  {
    return step_;
  }
  if (!plan.states.empty())
  {
    plan_.states = std::move(plan.states);
  }
  plan_.next_state = std::move(plan.next_state);
  plan_.hop_nominal_time_s = std::move(plan.hop_nominal_time_s);
  plan_.hop_turn_time_s = std::move(plan.hop_turn_time_s);
  plan_.hop_success_probability = std::move(plan.hop_success_probability);
  setNominalHopTimes();
  const FollowerOutput& out = follower_->replacePolicy(plan_.next_state, belief_, time_s);
  if (out.phase == FollowerPhase::Aborted)
  {
    return endOnAbort(false);
  }
  if (out.has_target)
  {
    setTargetCommand(out.target);
  }
  std::ostringstream why;
  why << replan_request_.summary << "; route now " << out.current_state;
  const std::size_t max_hops = plan_.states.size();
  int state = out.current_state;
  for (std::size_t hops = 0; state != goal_state_ && hops < max_hops; ++hops)
  {
    const auto next = plan_.next_state.find(state);
    if (next == plan_.next_state.end() || next->second < 0)
    {
      why << " (no action)";
      break;
    }
    state = next->second;
    why << " -> " << state;
  }
  step_.event = SupervisorEvent::Replanned;
  step_.reason = why.str();
  return step_;
}

bool MissionSupervisor::nodeLossStep(double time_s)
{
  const bool lost = controller_.lost(time_s, params_.node_loss_timeout_s);
  if (!node_hold_)
  {
    if (!lost)
    {
      return false;
    }
    // A controller that died flies nothing; a respawned one must not fly what it was last told: stop, then
    // re-attach with a fresh target once it is heard again.
    recordInterruptedHop();
    node_hold_ = true;
    node_hold_start_s_ = time_s;
    step_.command = SupervisorCommand::Stop;
    step_.event = SupervisorEvent::Holding;
    step_.reason = controller_.lossReason(time_s);
    return true;
  }
  if (lost)
  {
    if (time_s - node_hold_start_s_ > params_.node_loss_abort_s)
    {
      node_hold_ = false;
      std::ostringstream why;
      why << controller_.lossReason(time_s) << ": not back within node_loss_abort_s (" << params_.node_loss_abort_s
          << " s)";
      end(MissionEnd::NodeLost, why.str());
      return true;
    }
    return true;  // keep holding
  }
  node_hold_ = false;
  if (hold_.holding() || !localizationProblem(time_s).empty())
  {
    return false;  // the localization hold decides when to re-attach
  }
  resumeFlight(time_s);
  return true;
}

const SupervisorStep& MissionSupervisor::resumeFlight(double time_s)
{
  reattach_base_ += follower_->output().reattachments + 1;  // the follower restarts and counts from 0
  hold_failure_recorded_ = false;
  // Mid-hop the nearest state may be beyond attach_radius_m: then the nearer end of the interrupted hop.
  const int fallback = follower_->nearerEndOfCurrentHop(belief_);
  const FollowerOutput& out =
      follower_->start(plan_.next_state, goal_state_, goal_heading_rad_, belief_, time_s, fallback);
  if (out.phase == FollowerPhase::Aborted)
  {
    return endOnAbort(false);
  }
  setTargetCommand(out.target);
  step_.event = SupervisorEvent::Resumed;
  requestReplanIfFailed(time_s);
  return step_;
}

const SupervisorStep& superviseInProcess(MissionSupervisor& supervisor, const Pose2D& belief, double position_std_m,
                                         bool arrived, double time_s)
{
  supervisor.onBelief(belief, position_std_m, time_s);
  return supervisor.step(time_s, arrived, true);
}

}  // namespace core
}  // namespace uav_mdp_nav
