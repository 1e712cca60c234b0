#pragma once

// The hop start of the EKF rollouts measured by the estimator itself (EkfRolloutParams::hop_start = Measured): in
// the closed loop a hop starts where the previous one arrived, so the true pose is off s by that hop's arrival
// error and the belief is off the truth by the filter's error there. A seeded pilot pass of EKF rollouts on a
// subset of the hops measures both at the rollouts' own arrivals; since the arrival error depends a little on the
// start, the pass is repeated from its own result (a fixed point) until it settles.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/common/parallel.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
namespace core
{
/// Per-axis RMS errors at the hops' arrivals (x and y pooled for the position), measured on successful rollouts.
struct HopStartMeasurement
{
  double offset_position_std_m = 0.0;         ///< truth - s' per axis (reported)
  double belief_offset_position_std_m = 0.0;  ///< belief - s' per axis: the next hop's start offset (anchored on
                                              ///< the belief, EkfRolloutParams::belief_anchored_start)
  double offset_heading_std_rad = 0.0;  ///< true heading - the hop's target heading at arrival (reported; the turn in
                                        ///< place re-aims, so the next hop starts aimed by the belief)
  double belief_position_std_m = 0.0;   ///< belief - truth per axis: the next hop's initial belief error
  double belief_heading_std_rad = 0.0;
  int rounds = 0;          ///< pilot rounds flown
  bool converged = false;  ///< the last round measured what it started from, within relative_tolerance
  int hops = 0;            ///< hops of the pilot subset (per round)
  long rollouts = 0;       ///< rollouts flown, all rounds
  long arrivals = 0;       ///< successful rollouts of the last round (the sample of the values above)
  double time_s = 0.0;     ///< wall time of the pilot
  /// The same per arrival state (roadmap id), for states with at least hop_start_pilot.min_state_arrivals of the
  /// last round's arrivals; the others start their hops from the pooled values above.
  struct AtState
  {
    double offset_position_std_m = 0.0;
    double belief_offset_position_std_m = 0.0;
    double offset_heading_std_rad = 0.0;
    double belief_position_std_m = 0.0;
    double belief_heading_std_rad = 0.0;
    long arrivals = 0;
  };
  std::map<int, AtState> by_state;
};

/// The measurement as JSON (the tools' reports and the transition cache): the four stds and the pilot's counts.
nlohmann::json hopStartToJson(const HopStartMeasurement& measured);
/// Throws std::runtime_error naming the missing or mistyped field.
HopStartMeasurement hopStartFromJson(const nlohmann::json& json);

/// The longest turn in place the pilot flies (half a turn takes ~7.5 s at the default heading gain).
constexpr double kPilotTurnTimeS = 30.0;

/// Sums of one hop's successful pilot rollouts.
struct HopArrivalSums
{
  long rollouts = 0;
  long arrivals = 0;
  double offset_sq_m2 = 0.0;         ///< dx^2 + dy^2 of the truth from s'
  double belief_offset_sq_m2 = 0.0;  ///< the same for the belief
  double offset_sq_rad2 = 0.0;
  double belief_sq_m2 = 0.0;
  double belief_sq_rad2 = 0.0;
};

/// The pilot's hops: all when at most max_hops, else max_hops of them evenly spaced in (from, to) order, so the
/// subset does not depend on the order of `hops`.
std::vector<Hop> hopStartPilotHops(const std::vector<Hop>& hops, int max_hops);

/// Seed of the pilot's rollouts: a stream of its own, so they are not the estimate's first rollouts.
std::uint64_t hopStartPilotSeed(std::uint64_t seed);

/// One round's measurement from the per-hop sums (summed in hop order: the same for any thread count); by_state
/// from the sums of the hops into each state with at least min_state_arrivals arrivals (hops[i] is sums[i]'s).
HopStartMeasurement hopStartFromSums(const std::vector<Hop>& hops, const std::vector<HopArrivalSums>& sums,
                                     long min_state_arrivals);

/// `ekf` with the measured hop start: anchored on the belief (belief_anchored_start), start offset = the belief's
/// measured offset from s', initial stds = the measured belief errors floored at hop_start_pilot's min_*_std
/// (P0 > 0), per state where measured (hop_start_by_state); the heading aimed by the belief. hop_start is left as
/// it is.
EkfRolloutParams withHopStart(const EkfRolloutParams& ekf, const HopStartMeasurement& measured);

/// Throws std::invalid_argument unless params are valid and the belief model is Ekf.
void requireHopStartParams(const TransitionEstimatorParams& params);

/// Rollouts `rollouts` of one hop with params' EKF settings, summed over the successful ones (as estimateHop
/// counts success: no collision and ending within margin_m of s'). The walls are params.ekf_rollout.line_of_sight's
/// (estimateRoadmap sets it from the map; empty: none hide markers).
/// next_headings: the headings of the hops out of hop.to; after each arrival the drone turns in place to face one
/// of them (rollout i: next_headings[i % size], as the executive does before the next hop) and the sums are taken
/// after that turn, where the next hop starts. Empty: taken at the arrival.
template <typename FootprintChecker>
HopArrivalSums flyHopStartPilot(const FootprintChecker& checker, const Hop& hop,
                                const TransitionEstimatorParams& params, std::uint64_t seed, int rollouts,
                                const std::vector<double>& next_headings = {})
{
  HopArrivalSums sums;
  const Pose2D start = hopStartPose(hop);
  const Pose2D target = hopTargetPose(hop);
  const double nominal_time_s = nominalTraverseTime(hop, params);
  if (!std::isfinite(nominal_time_s) || !checker.isFree(start.x, start.y))
  {
    return sums;  // cannot succeed: nothing to measure
  }
  NoisyUnicycle motion(params.noise);
  EkfRollout ekf(params.ekf_rollout.atState(hop.from));
  const double max_time_s = params.time_limit_factor * nominal_time_s;
  for (int i = 0; i < rollouts; ++i)
  {
    RandomSource rng(rolloutSeed(seed, hop.from, hop.to, i));
    motion.startRollout(rng);
    const EkfRolloutResult r = ekf.fly(start, target, params.controller, params.dt_s, max_time_s, motion, rng,
                                       [&checker](double, const Pose2D& pose, const ControlOutput&)
                                       { return checker.isFree(pose.x, pose.y); });
    ++sums.rollouts;
    const Pose2D& arrival = r.flight.final_pose;
    if (r.flight.stopped_by_visitor || std::hypot(arrival.x - target.x, arrival.y - target.y) >= params.margin_m)
    {
      continue;  // a failed hop: the mission does not go on from there
    }
    Pose2D truth = arrival;
    Pose2D e = r.final_belief_error;
    Pose2D facing = target;
    if (!next_headings.empty())
    {
      // The turn in place at s' (the belief turns; the truth drifts; markers in view, or not, at s').
      facing.theta = next_headings[static_cast<std::size_t>(i) % next_headings.size()];
      const EkfRolloutResult turn = ekf.flyOn(arrival, facing, params.controller, params.dt_s, kPilotTurnTimeS, motion,
                                              rng, [](double, const Pose2D&, const ControlOutput&) { return true; });
      truth = turn.flight.final_pose;
      e = turn.final_belief_error;
    }
    const double dx = truth.x - target.x;
    const double dy = truth.y - target.y;
    const double dtheta = wrapAngle(truth.theta - facing.theta);
    ++sums.arrivals;
    sums.offset_sq_m2 += dx * dx + dy * dy;
    sums.belief_offset_sq_m2 += (dx + e.x) * (dx + e.x) + (dy + e.y) * (dy + e.y);
    sums.offset_sq_rad2 += dtheta * dtheta;
    sums.belief_sq_m2 += e.x * e.x + e.y * e.y;
    sums.belief_sq_rad2 += e.theta * e.theta;
  }
  return sums;
}

/// Measures the hop start (see the top of this file) with params (belief_model Ekf; ekf_rollout.line_of_sight set,
/// as estimateRoadmap does; ekf_rollout.hop_start_pilot the pilot's size). The first round starts from
/// params.ekf_rollout's fixed start_offset_* / initial_*_std, each next round from the previous round's result.
/// Deterministic: seeded per hop and rollout, summed in hop order, whatever params.threads. Throws
/// std::invalid_argument when params are invalid or the belief model is not Ekf.
template <typename FootprintChecker>
HopStartMeasurement measureHopStart(const FootprintChecker& checker, const std::vector<Hop>& hops,
                                    const TransitionEstimatorParams& params)
{
  requireHopStartParams(params);
  const auto wall_start = std::chrono::steady_clock::now();
  const HopStartPilotParams& pilot = params.ekf_rollout.hop_start_pilot;
  const std::vector<Hop> pilot_hops = hopStartPilotHops(hops, pilot.max_hops);
  std::map<int, std::vector<double>> next_headings;  // per state: the headings of the hops out of it
  for (const Hop& hop : hopStartPilotHops(hops, 0))  // sorted: the same order whatever the order of `hops`
  {
    next_headings[hop.from].push_back(hopStartPose(hop).theta);
  }
  const std::uint64_t seed = hopStartPilotSeed(params.seed);
  ParallelLoop parallel(params.threads);

  TransitionEstimatorParams round_params = params;
  round_params.ekf_rollout.hop_start = HopStartMode::Fixed;
  HopStartMeasurement measured;
  long rollouts = 0;
  for (int round = 1; round <= pilot.max_rounds; ++round)
  {
    std::vector<HopArrivalSums> sums(pilot_hops.size());
    parallel.run(pilot_hops.size(),
                 [&](std::size_t i)
                 {
                   const auto next = next_headings.find(pilot_hops[i].to);
                   sums[i] = flyHopStartPilot(checker, pilot_hops[i], round_params, seed, pilot.rollouts_per_hop,
                                              next == next_headings.end() ? std::vector<double>{} : next->second);
                 });
    const EkfRolloutParams& used = round_params.ekf_rollout;
    measured = hopStartFromSums(pilot_hops, sums, pilot.min_state_arrivals);
    for (const HopArrivalSums& s : sums)
    {
      rollouts += s.rollouts;
    }
    measured.rounds = round;
    if (measured.arrivals == 0)
    {
      // Nothing arrived: nothing to measure; keep what this round flew with.
      measured.offset_position_std_m = used.start_offset_position_std_m;
      measured.belief_offset_position_std_m = used.start_offset_position_std_m;
      measured.offset_heading_std_rad = used.start_offset_heading_std_rad;
      measured.belief_position_std_m = used.initial_position_std_m;
      measured.belief_heading_std_rad = used.initial_heading_std_rad;
      break;
    }
    // A fixed point: what the round measured is what it started from.
    const auto same = [&](double before, double now)
    { return std::abs(now - before) <= pilot.relative_tolerance * std::max(std::abs(before), 1e-12); };
    // The arrival's heading offset is reported, not flown (the turn in place re-aims: withHopStart).
    measured.converged = same(used.start_offset_position_std_m, measured.belief_offset_position_std_m) &&
                         same(used.initial_position_std_m, measured.belief_position_std_m) &&
                         same(used.initial_heading_std_rad, measured.belief_heading_std_rad);
    if (measured.converged || round == pilot.max_rounds)
    {
      break;
    }
    round_params.ekf_rollout = withHopStart(round_params.ekf_rollout, measured);
  }
  measured.rollouts = rollouts;
  measured.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return measured;
}

}  // namespace core
}  // namespace uav_mdp_nav
