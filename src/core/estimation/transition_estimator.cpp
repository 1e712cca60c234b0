#include "uav_mdp_nav/core/estimation/transition_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "uav_mdp_nav/core/estimation/rollout_lanes.h"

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

LaneHopFlight laneHopFlight(const DistanceFieldChecker& field, const Pose2D& start, const Pose2D& target,
                            const TransitionEstimatorParams& params, const ClosedLoopConfig& loop)
{
  LaneHopFlight flight;
  flight.grid.clearance = field.clearanceGrid().data();
  flight.grid.cols = field.gridCols();
  flight.grid.rows = field.gridRows();
  flight.grid.origin_x_m = field.gridOriginX();
  flight.grid.origin_y_m = field.gridOriginY();
  flight.grid.cells_per_m = field.gridCellsPerMetre();
  flight.grid.radius_m = field.freeClearanceThreshold();
  flight.start_x = start.x;
  flight.start_y = start.y;
  flight.start_theta = start.theta;
  flight.target_x = target.x;
  flight.target_y = target.y;
  flight.target_theta = target.theta;
  flight.dt_s = loop.dt_s;
  flight.max_steps = static_cast<long>(loop.max_time_s / loop.dt_s + 0.5);  // as flyClosedLoop counts them
  const ControllerParams& c = params.controller;
  flight.kp1 = c.kp1;
  flight.kp2 = c.kp2;
  flight.kd1 = c.kd1;
  flight.kd2 = c.kd2;
  flight.min_compensator_speed_mps = c.min_compensator_speed_mps;
  flight.heading_gain_radps = c.heading_gain_radps;
  flight.heading_shape = c.heading_shape;
  flight.switch_radius_m = c.switch_radius_m;
  flight.approach_radius_m = c.approach_radius_m;
  flight.heading_tolerance_rad = c.heading_tolerance_rad;
  flight.max_linear_speed_mps = c.max_linear_speed_mps;
  flight.max_angular_speed_radps = c.max_angular_speed_radps;
  flight.eta_v = params.noise.eta_v;
  flight.eta_w = params.noise.eta_w;
  flight.sigma_v = params.noise.sigma_v;
  flight.sigma_w = params.noise.sigma_w;
  flight.noise_per_rollout = params.noise.mode == NoiseMode::PerRollout;
  if (loop.estimation_error.enabled())
  {
    flight.belief_position_std_m = loop.estimation_error.position_std_m;
    flight.belief_heading_std_rad = loop.estimation_error.heading_std_rad;
    flight.belief_correlation_time_s = loop.estimation_error.correlation_time_s;
  }
  return flight;
}

void laneRolloutStreams(std::uint64_t seed, const Hop& hop, int first, int end, std::vector<std::uint64_t>* states)
{
  states->resize(4 * static_cast<std::size_t>(end - first));
  for (int i = first; i < end; ++i)
  {
    const Xoshiro256Plus stream(rolloutSeed(seed, hop.from, hop.to, i));
    std::copy(stream.state(), stream.state() + 4, states->begin() + 4 * (i - first));
  }
}

void detail::sampleLaneRollouts(const DistanceFieldChecker& field, const Hop& hop,
                                const TransitionEstimatorParams& params, const Pose2D& start, const Pose2D& target,
                                const ClosedLoopConfig& loop, const PolicyFollower& attach, HopEstimate* estimate)
{
  LaneHopFlight flight = laneHopFlight(field, start, target, params, loop);
  std::vector<std::uint64_t> states;
  std::vector<LaneRolloutEnd> ends;
  sampleRolloutBatches(
      params,
      [&](int first, int end, const auto& count)
      {
        laneRolloutStreams(params.seed, hop, first, end, &states);
        ends.assign(static_cast<std::size_t>(end - first), LaneRolloutEnd{});
        flight.rollout_states = states.data();
        flight.first_rollout = first;
        flight.end_rollout = end;
        flyRolloutLanes(flight, ends.data());
        for (const LaneRolloutEnd& lane : ends)
        {
          ClosedLoopResult ended;
          ended.final_pose = {lane.x, lane.y, lane.theta};
          ended.steps = lane.steps;
          ended.time_s = static_cast<double>(lane.steps) * loop.dt_s;
          ended.arrived = lane.arrived;
          ended.stopped_by_visitor = lane.collided;
          count(judgeHopFlight(ended, ended.final_pose, target, params, attach));
        }
      },
      estimate);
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
