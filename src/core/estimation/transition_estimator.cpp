#include "uav_mdp_nav/core/estimation/transition_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace uav_mdp_nav
{
namespace core
{
std::string TransitionEstimatorParams::validate() const
{
  // The nested structs are checked only where they are used: the EKF's only with belief_model ekf, the
  // belief-error model's only with gauss_markov.
  const std::string ekf_error = belief_model == BeliefModel::Ekf ? ekf_rollout.validate() : std::string();
  return FieldCheck("transition estimator")
      .include(checkOwnFields("transition estimator", *this).error())
      .require(!adaptive || adaptive_ci_width < 1.0, "'adaptive_ci_width' must be in (0, 1)")
      .include(controller.validate())
      .include(noise.validate())
      .include(ekf_error.empty() ? ekf_error : "transition estimator (belief_model ekf): " + ekf_error)
      .include(belief_model == BeliefModel::GaussMarkov ? estimation_error.validate() : std::string())
      .include(supervision.validate())
      .error();
}

double hopTimeLimit(const TransitionEstimatorParams& params, double nominal_time_s)
{
  if (params.supervision.hop_timeout_rule == HopTimeoutRule::TimeLimitFactor)
  {
    return params.time_limit_factor * nominal_time_s;
  }
  const PolicyFollowerParams& follower = params.supervision.supervisor.follower;
  return std::max(follower.min_hop_timeout_s, follower.hop_time_factor * nominal_time_s);
}

HopRolloutOutcome judgeHopFlight(const ClosedLoopResult& flight, const Pose2D& final_belief, const Pose2D& target,
                                 const TransitionEstimatorParams& params, const PolicyFollower& attach)
{
  HopRolloutOutcome outcome;
  const bool within_margin =
      std::hypot(flight.final_pose.x - target.x, flight.final_pose.y - target.y) < params.margin_m;
  if (flight.stopped_by_visitor)
  {
    outcome.end = HopRolloutOutcome::End::Collision;
  }
  else if (!within_margin && !flight.arrived && params.supervision.hop_timeout_rule == HopTimeoutRule::Supervisor)
  {
    outcome.end = HopRolloutOutcome::End::Timeout;  // the follower's deadline passed away from s'
  }
  else if (!within_margin)
  {
    outcome.end = HopRolloutOutcome::End::Miss;
    outcome.reattached = attach.nearestState(final_belief.x, final_belief.y);  // the supervisor's attach rule
  }
  else
  {
    // Arrived within r, or still short of ARRIVED at the deadline but within r: the supervisor re-attaches to the
    // nearest state, s' itself, as good as arrived.
    outcome.time_s = flight.time_s;
  }
  return outcome;
}

const char* toString(BeliefModel model)
{
  switch (model)
  {
    case BeliefModel::GaussMarkov:
      return "gauss_markov";
    case BeliefModel::Exact:
      return "exact";
    case BeliefModel::Ekf:
      return "ekf";
  }
  return "unknown";
}

bool parseBeliefModel(const std::string& text, BeliefModel* model)
{
  for (BeliefModel candidate : {BeliefModel::GaussMarkov, BeliefModel::Exact, BeliefModel::Ekf})
  {
    if (text == toString(candidate))
    {
      *model = candidate;
      return true;
    }
  }
  return false;
}

Pose2D hopStartPose(const Hop& hop)
{
  return {hop.from_x, hop.from_y, std::atan2(hop.to_y - hop.from_y, hop.to_x - hop.from_x)};
}

Pose2D hopTargetPose(const Hop& hop)
{
  return {hop.to_x, hop.to_y, std::atan2(hop.to_y - hop.from_y, hop.to_x - hop.from_x)};
}

double nominalTraverseTime(const Hop& hop, const TransitionEstimatorParams& params)
{
  ClosedLoopConfig loop;
  loop.dt_s = params.dt_s;
  // Generous: a hop at full speed takes length / V_max, plus the DFL's approach.
  loop.max_time_s =
      60.0 + 4.0 * std::hypot(hop.to_x - hop.from_x, hop.to_y - hop.from_y) / params.controller.max_linear_speed_mps;
  const ClosedLoopResult flight = flyClosedLoop(hopStartPose(hop), hopTargetPose(hop), params.controller, loop);
  // A hop shorter than the approach radius "arrives" before the first step; it still costs a control step (and
  // a zero time would break the time-based planners: TransitionGraph requires times > 0).
  return flight.arrived ? std::max(flight.time_s, params.dt_s) : std::numeric_limits<double>::infinity();
}

}  // namespace core
}  // namespace uav_mdp_nav
