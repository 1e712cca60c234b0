#include "uav_mdp_nav/core/mission/policy_follower.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "uav_mdp_nav/core/roadmap/goal_approach.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
// Without an estimate from the planner, assume half the speed limit: slow, so a hop is not called missed early.
constexpr double kFallbackSpeedMps = 0.2;
}  // namespace

std::string PolicyFollowerParams::validate() const
{
  return checkFields("policy follower parameter", *this).error();
}

const char* toString(FollowerPhase phase)
{
  switch (phase)
  {
    case FollowerPhase::Idle:
      return "IDLE";
    case FollowerPhase::Turning:
      return "TURNING";
    case FollowerPhase::Hopping:
      return "HOPPING";
    case FollowerPhase::FinalAlign:
      return "FINAL_ALIGN";
    case FollowerPhase::Approach:
      return "APPROACH";
    case FollowerPhase::Succeeded:
      return "SUCCEEDED";
    case FollowerPhase::Aborted:
      return "ABORTED";
  }
  return "UNKNOWN";
}

PolicyFollower::PolicyFollower(std::unordered_map<int, StatePosition> states, const PolicyFollowerParams& params)
  : states_(std::move(states)), params_(params)
{
  const std::string error = params_.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
}

void PolicyFollower::setNominalHopTime(int from, int to, double seconds)
{
  nominal_time_s_[hopKey(from, to)] = seconds;
}

void PolicyFollower::setApproach(double x, double y)
{
  has_approach_ = true;
  approach_ = {x, y};
  approach_turned_ = approach_flown_ = approach_missed_ = false;
}

void PolicyFollower::clearApproach()
{
  has_approach_ = false;
}

int PolicyFollower::nearestState(double x, double y) const
{
  int nearest = -1;
  double best = params_.attach_radius_m;
  for (const auto& [id, p] : states_)
  {
    const double d = std::hypot(p.x - x, p.y - y);
    if (d < best || (d == best && nearest >= 0 && id < nearest))
    {
      best = d;
      nearest = id;
    }
  }
  return nearest;
}

int PolicyFollower::nearerEndOfCurrentHop(const Pose2D& belief) const
{
  int nearer = -1;
  double nearer_m = std::numeric_limits<double>::infinity();
  for (int state : {out_.current_state, out_.next_state})
  {
    const auto found = states_.find(state);
    if (found != states_.end())
    {
      const double d = std::hypot(found->second.x - belief.x, found->second.y - belief.y);
      if (d < nearer_m)
      {
        nearer_m = d;
        nearer = state;
      }
    }
  }
  return nearer;
}

FollowerOutput PolicyFollower::start(const std::unordered_map<int, int>& next_state, int goal_state,
                                     double goal_heading_rad, const Pose2D& belief, double time_s, int fallback_state)
{
  out_ = FollowerOutput{};
  next_state_ = next_state;
  goal_state_ = goal_state;
  goal_heading_rad_ = goal_heading_rad;
  if (states_.count(goal_state) == 0)
  {
    return abort(FollowerAbort::GoalNotAState, "goal state " + std::to_string(goal_state) + " is not a roadmap state");
  }
  return attach(belief, time_s, fallback_state);
}

void PolicyFollower::cancel()
{
  out_ = FollowerOutput{};
}

FollowerOutput PolicyFollower::replacePolicy(const std::unordered_map<int, int>& next_state, const Pose2D& belief,
                                             double time_s)
{
  next_state_ = next_state;
  out_.reason.clear();
  if (states_.count(out_.current_state) == 0)
  {
    return attach(belief, time_s);
  }
  return out_.current_state == goal_state_ ? alignAtGoal(belief, time_s) : headFor(out_.current_state, time_s);
}

FollowerOutput PolicyFollower::abort(FollowerAbort kind, const std::string& reason)
{
  out_.phase = FollowerPhase::Aborted;
  out_.abort_kind = kind;
  out_.has_target = false;
  out_.reason = reason;
  return out_;
}

FollowerOutput PolicyFollower::attach(const Pose2D& belief, double time_s, int fallback_state)
{
  int state = nearestState(belief.x, belief.y);
  if (state < 0 && states_.count(fallback_state) != 0)
  {
    state = fallback_state;
  }
  if (state < 0)
  {
    std::ostringstream why;
    why << "the belief (" << belief.x << ", " << belief.y << ") is farther than attach_radius_m ("
        << params_.attach_radius_m << " m) from every roadmap state";
    return abort(FollowerAbort::OffRoadmap, why.str());
  }
  return state == goal_state_ ? arriveAtGoal(belief, time_s) : headFor(state, time_s);
}

FollowerOutput PolicyFollower::arriveAtGoal(const Pose2D& belief, double time_s)
{
  if (!has_approach_ || approach_missed_)
  {
    return alignAtGoal(belief, time_s);
  }
  // The approach's Markov manoeuvre, as a hop's: face the pose from the goal state, then fly to it.
  const StatePosition& from = states_.at(goal_state_);
  out_.current_state = goal_state_;
  out_.next_state = -1;
  approach_turned_ = approach_flown_ = false;
  setTarget(FollowerPhase::Approach, {from.x, from.y, std::atan2(approach_.y - from.y, approach_.x - from.x)}, time_s,
            params_.min_hop_timeout_s);
  return out_;
}

FollowerOutput PolicyFollower::alignAtGoal(const Pose2D& belief, double time_s)
{
  const StatePosition& goal = approachFlown() ? approach_ : states_.at(goal_state_);
  out_.current_state = goal_state_;
  out_.next_state = -1;
  const double heading = std::isnan(goal_heading_rad_) ? belief.theta : goal_heading_rad_;
  setTarget(FollowerPhase::FinalAlign, {goal.x, goal.y, heading}, time_s, params_.min_hop_timeout_s);
  return out_;
}

FollowerOutput PolicyFollower::headFor(int state, double time_s)
{
  const auto action = next_state_.find(state);
  if (action == next_state_.end() || action->second < 0)
  {
    return abort(FollowerAbort::NoAction,
                 "the policy has no action at state " + std::to_string(state) + " (the goal is unreachable from it)");
  }
  const int next = action->second;
  if (states_.count(next) == 0)
  {
    return abort(FollowerAbort::NoAction,
                 "the policy sends state " + std::to_string(state) + " to unknown state " + std::to_string(next));
  }
  const StatePosition& from = states_.at(state);
  const StatePosition& to = states_.at(next);
  out_.current_state = state;
  out_.next_state = next;
  // The Markov manoeuvre: face s' from s first, so the hop starts as its rollouts did.
  setTarget(FollowerPhase::Turning, {from.x, from.y, std::atan2(to.y - from.y, to.x - from.x)}, time_s,
            params_.min_hop_timeout_s);
  return out_;
}

void PolicyFollower::setTarget(FollowerPhase phase, const Pose2D& target, double time_s, double timeout_s)
{
  out_.phase = phase;
  out_.has_target = true;
  out_.target = target;
  phase_deadline_s_ = time_s + timeout_s;
}

double PolicyFollower::hopTimeout(int from, int to) const
{
  const StatePosition& a = states_.at(from);
  const StatePosition& b = states_.at(to);
  return hopTimeout(hopKey(from, to), std::hypot(b.x - a.x, b.y - a.y));
}

double PolicyFollower::hopTimeout(std::uint64_t key, double distance_m) const
{
  const auto known = nominal_time_s_.find(key);
  const double nominal_s = known != nominal_time_s_.end() ? known->second : distance_m / kFallbackSpeedMps;
  return std::max(params_.min_hop_timeout_s, params_.hop_time_factor * nominal_s);
}

FollowerOutput PolicyFollower::update(const Pose2D& belief, bool arrived, double time_s)
{
  out_.reason.clear();
  const bool active = out_.phase == FollowerPhase::Turning || out_.phase == FollowerPhase::Hopping ||
                      out_.phase == FollowerPhase::FinalAlign || out_.phase == FollowerPhase::Approach;
  if (!active)
  {
    return out_;
  }
  if (arrived)
  {
    switch (out_.phase)
    {
      case FollowerPhase::Turning:
      {
        const StatePosition& from = states_.at(out_.current_state);
        const StatePosition& to = states_.at(out_.next_state);
        setTarget(FollowerPhase::Hopping, {to.x, to.y, std::atan2(to.y - from.y, to.x - from.x)}, time_s,
                  hopTimeout(out_.current_state, out_.next_state));
        return out_;
      }
      case FollowerPhase::Hopping:
        return out_.next_state == goal_state_ ? arriveAtGoal(belief, time_s) : headFor(out_.next_state, time_s);
      case FollowerPhase::Approach:
      {
        if (approach_turned_)
        {
          approach_flown_ = true;
          return alignAtGoal(belief, time_s);
        }
        approach_turned_ = true;
        const StatePosition& from = states_.at(goal_state_);
        setTarget(
            FollowerPhase::Approach, {approach_.x, approach_.y, out_.target.theta}, time_s,
            hopTimeout(hopKey(goal_state_, kApproachTarget), std::hypot(approach_.x - from.x, approach_.y - from.y)));
        return out_;
      }
      case FollowerPhase::FinalAlign:
        out_.phase = FollowerPhase::Succeeded;  // keeps the target: the controller holds the drone there
        return out_;
      default:
        break;
    }
  }
  if (time_s > phase_deadline_s_)
  {
    // Missed without a collision (the executive learns of those elsewhere): go on from the nearest state.
    if (++out_.reattachments > params_.max_reattachments)
    {
      return abort(FollowerAbort::MissedHops, "missed " + std::to_string(out_.reattachments) +
                                                  " hops (max_reattachments " +
                                                  std::to_string(params_.max_reattachments) + ")");
    }
    // A missed approach leaves the drone near the goal state: the mission finishes there (the result reports the
    // distance to the request), the approach is not flown again.
    const bool approach_missed = out_.phase == FollowerPhase::Approach;
    approach_missed_ = approach_missed_ || approach_missed;
    const std::string missed =
        approach_missed
            ? std::string("APPROACH from state ") + std::to_string(goal_state_) +
                  " to the requested pose timed out: re-attaching to the nearest state, no approach"
            : std::string(toString(out_.phase)) + " towards state " +
                  std::to_string(out_.phase == FollowerPhase::Turning || out_.next_state < 0 ? out_.current_state
                                                                                             : out_.next_state) +
                  " timed out: re-attaching to the nearest state";
    attach(belief, time_s);
    if (out_.phase != FollowerPhase::Aborted)
    {
      out_.reason = missed;
    }
  }
  return out_;
}

}  // namespace core
}  // namespace uav_mdp_nav
