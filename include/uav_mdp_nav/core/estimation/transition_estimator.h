#pragma once

// Monte Carlo estimate of each roadmap hop's success probability: the paper's Algorithm 1, flying the same closed
// loop the drone flies (SwitchingController + NoisyUnicycle, closed_loop.h).
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/parallel.h"
#include "uav_mdp_nav/core/common/statistics.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/motion/closed_loop.h"
#include "uav_mdp_nav/core/roadmap/hop.h"
#include "uav_mdp_nav/core/estimation/ekf_rollout.h"
#include "uav_mdp_nav/core/estimation/phase_continuation.h"
#include "uav_mdp_nav/core/estimation/rollout_lanes.h"
#include "uav_mdp_nav/core/estimation/supervised_rollout.h"

namespace uav_mdp_nav
{
namespace core
{
/// What the controller acts on in a rollout.
enum class BeliefModel
{
  GaussMarkov,  ///< true pose + the Gauss-Markov error of `estimation_error` (default; all its stds 0 = Exact)
  Exact,        ///< the true pose (`estimation_error` is ignored)
  Ekf,          ///< the EKF's belief, fed by velocity readings and ideal marker observations (`ekf_rollout`)
};
const char* toString(BeliefModel model);  ///< "gauss_markov", "exact", "ekf"
/// Parses "gauss_markov" / "exact" / "ekf"; false on anything else.
bool parseBeliefModel(const std::string& text, BeliefModel* model);

/// Settings of the estimator; defaults are the shipped ones.
struct TransitionEstimatorParams
{
  int samples = 200;               ///< m of Algorithm 1 (the maximum, in adaptive mode)
  double margin_m = 0.2;           ///< r of Algorithm 1: a rollout that ends >= r from s' failed
  double time_limit_factor = 2.0;  ///< a rollout may fly this many times the noise-free traverse time
  /// Adaptive mode: sample in batches and stop once the 95% Wilson interval is narrower than adaptive_ci_width.
  bool adaptive = false;
  double adaptive_ci_width = 0.05;
  int adaptive_batch = 25;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: every core
  /// The true-pose and belief-error rollouts on the distance field fly in SIMD lanes (rollout_lanes.h); false: the
  /// scalar closed loop, one rollout after another. The EKF rollouts are scalar either way.
  bool simd_lanes = true;

  ControllerParams controller;
  MotionNoiseParams noise;
  double dt_s = 0.05;  ///< control and integration step of the rollouts
  /// The belief error the controller acts on in every rollout (estimation_error.h); on by default for planning,
  /// all stds 0 = the controller sees the true pose. Drawn from the rollout's own RNG, so still deterministic.
  EstimationErrorParams estimation_error = planningEstimationError();
  /// GaussMarkov (default) uses estimation_error; Ekf runs the localization chain in every rollout and needs
  /// ekf_rollout.markers (estimateRoadmap sets ekf_rollout.line_of_sight from its map).
  BeliefModel belief_model = BeliefModel::GaussMarkov;
  EkfRolloutParams ekf_rollout;  ///< used only with BeliefModel::Ekf
  /// The supervisor's rules the rollouts fly by (timeouts, holds, re-attachment) and the phase-risk tables.
  RolloutSupervisionParams supervision;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of TransitionEstimatorParams' fields (common/param_fields.h): the keys of config/mdp_planner.yaml,
/// the flags of plan and evaluate. The controller is the switching_controller's, read under "controller/"
/// (config/switching_controller.yaml); the belief-error model's keys start with "belief_".
template <typename Visitor>
void visitFields(TransitionEstimatorParams& p, Visitor& v)
{
  v.field(param("samples", "", "rollouts per directed hop (m of Algorithm 1; the maximum in adaptive mode)")
              .atLeast(1)
              .estimate()
              .cli("--samples"),
          p.samples);
  v.field(param("margin_m", "m", "r of Algorithm 1: a rollout ending >= r from s' failed")
              .positive()
              .estimate()
              .cli("--margin"),
          p.margin_m);
  v.field(param("seed", "", "base seed: same seed, map, roadmap and parameters give the same estimate")
              .estimate()
              .cli("--seed"),
          p.seed);
  v.field(param("threads", "", "worker threads, 0 = every core; the estimate does not depend on it")
              .atLeast(0)
              .cli("--threads"),
          p.threads);
  v.field(param("simd_lanes", "",
                "fly the gauss_markov and exact rollouts in SIMD lanes (false: the scalar path; the two agree in "
                "distribution, not rollout by rollout)")
              .estimate()
              .cli("--simd-lanes"),
          p.simd_lanes);
  v.field(param("dt_s", "s", "control and integration step of the rollouts").positive().estimate().cli("--dt"), p.dt_s);
  v.field(param("time_limit_factor", "", "a rollout may fly this many times the hop's noise-free time")
              .atLeast(1.0)
              .estimate()
              .cli("--time-limit-factor"),
          p.time_limit_factor);
  v.field(param("adaptive", "",
                "sample a hop in batches until its 95% Wilson interval is narrower than "
                "adaptive_ci_width")
              .estimate()
              .cli("--adaptive"),
          p.adaptive);
  v.field(param("adaptive_ci_width", "", "adaptive mode: target width of the 95% interval, below 1")
              .inRange(0.0, 1.0, true)
              .estimate()
              .cli("--ci-width"),
          p.adaptive_ci_width);
  v.field(param("adaptive_batch", "", "adaptive mode: rollouts per batch").atLeast(1).estimate(), p.adaptive_batch);
  v.group("controller/", p.controller);
  v.group("", p.noise);
  v.group("belief_", p.estimation_error);
  v.field(param("belief_model", "",
                "what the controller acts on in a rollout: gauss_markov (true pose + the "
                "belief_* error), exact (true pose) or ekf (the EKF's belief)")
              .oneOf("gauss_markov|exact|ekf")
              .estimate()
              .cli("--belief-model"),
          p.belief_model);
  v.group("", p.ekf_rollout);
  v.group("", p.supervision);
}

/// The Markov manoeuvre of a hop (docs/errata.md E14): the executive turns the drone in place to face s', then flies
/// the switching controller to s', arriving with that heading. So a rollout starts at s facing s', whatever came
/// before, and the hop's success depends only on (s, s').
Pose2D hopStartPose(const Hop& hop);
Pose2D hopTargetPose(const Hop& hop);

/// Noise-free closed-loop traverse time of a hop (Algorithm 1's "timeStep"); +inf if it does not arrive.
double nominalTraverseTime(const Hop& hop, const TransitionEstimatorParams& params);

/// How long a hop rollout may fly (supervision.hop_timeout_rule): the follower's hop timeout, max(min_hop_timeout_s,
/// hop_time_factor x nominal) (the turn before the hop is a phase of its own: its time is not added), or Algorithm
/// 1's time_limit_factor x nominal.
double hopTimeLimit(const TransitionEstimatorParams& params, double nominal_time_s);

/// The lanes' description of a hop's closed loop (rollout_lanes.h): the field's grid, the hop, params' controller,
/// noise and loop.estimation_error, loop's step and time limit; the rollouts' range and streams are left to set.
LaneHopFlight laneHopFlight(const DistanceFieldChecker& field, const Pose2D& start, const Pose2D& target,
                            const TransitionEstimatorParams& params, const ClosedLoopConfig& loop);

/// How one hop rollout ended, as the supervisor counts it.
struct HopRolloutOutcome
{
  enum class End
  {
    Success,
    Collision,
    Miss,  ///< arrived (or, under Algorithm 1's rule, stopped) r or farther from s'
    LostLocalization,
    Timeout,
  };
  End end = End::Success;
  double time_s = 0.0;  ///< Success: the flight's duration
  int reattached = -1;  ///< Miss: the state the supervisor attaches to from the belief at the end (-1: none)
};

/// The outcome of a closed-loop hop flight on the true pose (final_belief: what the supervisor attaches from): a
/// collision; within r of s' a success (arrived, or, at the follower's deadline, re-attached to s' itself); beyond r
/// a timeout when the controller had not arrived by the deadline (supervisor rule), otherwise a miss.
HopRolloutOutcome judgeHopFlight(const ClosedLoopResult& flight, const Pose2D& final_belief, const Pose2D& target,
                                 const TransitionEstimatorParams& params, const PolicyFollower& attach);

/// Seed of rollout `rollout` of the hop from -> to: the same for any thread count, order or list of hops.
inline std::uint64_t rolloutSeed(std::uint64_t seed, int from, int to, int rollout)
{
  const std::uint64_t hop_key =
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
  return RandomSource::streamSeed(RandomSource::streamSeed(seed, hop_key), static_cast<std::uint64_t>(rollout));
}

/// The lanes' streams of rollouts [first, end) of the hop (LaneHopFlight::rollout_states): each rollout's
/// Xoshiro256Plus seeded by rolloutSeed, as the scalar path seeds its RandomSource.
void laneRolloutStreams(std::uint64_t seed, const Hop& hop, int first, int end, std::vector<std::uint64_t>* states);

namespace detail
{
/// Counts one rollout's outcome into `estimate` (the mean time and the re-attachments kept aside until the end).
struct RolloutTally
{
  double time_sum_s = 0.0;
  std::map<int, int> reattached;

  void count(const HopRolloutOutcome& outcome, HopEstimate* estimate)
  {
    switch (outcome.end)
    {
      case HopRolloutOutcome::End::Success:
        ++estimate->successes;
        time_sum_s += outcome.time_s;
        break;
      case HopRolloutOutcome::End::Collision:
        ++estimate->collisions;
        break;
      case HopRolloutOutcome::End::Miss:
        ++estimate->misses;
        if (outcome.reattached >= 0)
        {
          ++reattached[outcome.reattached];
        }
        break;
      case HopRolloutOutcome::End::LostLocalization:
        ++estimate->lost_localization;
        break;
      case HopRolloutOutcome::End::Timeout:
        ++estimate->timeouts;
        break;
    }
  }
};

/// Algorithm 1's sampling loop (in batches in adaptive mode): `flyBatch(first, end, count)` flies rollouts [first,
/// end) of the hop and calls count(outcome) for each, in any order; the estimate is counted from them.
template <typename FlyBatch>
[[gnu::always_inline]] inline void sampleRolloutBatches(const TransitionEstimatorParams& params,
                                                        const FlyBatch& flyBatch, HopEstimate* estimate)
{
  RolloutTally tally;
  const auto count = [&tally, estimate](const HopRolloutOutcome& outcome) { tally.count(outcome, estimate); };
  const int batch = params.adaptive ? params.adaptive_batch : params.samples;
  while (estimate->samples < params.samples)
  {
    const int batch_end = std::min(params.samples, estimate->samples + batch);
    flyBatch(estimate->samples, batch_end, count);
    estimate->samples = batch_end;
    wilsonInterval(estimate->successes, estimate->samples, 1.96, &estimate->ci95_low, &estimate->ci95_high);
    if (params.adaptive && estimate->ci95_high - estimate->ci95_low < params.adaptive_ci_width)
    {
      break;
    }
  }
  estimate->probability = static_cast<double>(estimate->successes) / estimate->samples;
  if (estimate->successes > 0)
  {
    estimate->mean_time_s = tally.time_sum_s / estimate->successes;
  }
  for (const auto& [state, visits] : tally.reattached)
  {
    estimate->reattached.push_back({state, visits});
  }
}

/// The scalar sampling loop, one template for every belief model so that each compiles it with its own rollout
/// inlined: rollout i of the hop draws from a fresh RandomSource seeded by rolloutSeed, restarts `motion` with it
/// and flies `flyRollout(rng)`, a HopRolloutOutcome counted into `estimate`. The rollouts fly in order.
template <typename FlyRollout>
[[gnu::always_inline]] inline void sampleRollouts(const Hop& hop, const TransitionEstimatorParams& params,
                                                  NoisyUnicycle* motion, const FlyRollout& flyRollout,
                                                  HopEstimate* estimate)
{
  sampleRolloutBatches(
      params,
      [&](int first, int end, const auto& count)
      {
        for (int i = first; i < end; ++i)
        {
          RandomSource rng(rolloutSeed(params.seed, hop.from, hop.to, i));
          motion->startRollout(rng);
          count(flyRollout(rng));
        }
      },
      estimate);
}

/// The true-pose / belief-error rollouts of a hop in SIMD lanes (rollout_lanes.h) on the distance field, judged as
/// ClosedLoopRollout judges the scalar ones.
void sampleLaneRollouts(const DistanceFieldChecker& field, const Hop& hop, const TransitionEstimatorParams& params,
                        const Pose2D& start, const Pose2D& target, const ClosedLoopConfig& loop,
                        const PolicyFollower& attach, HopEstimate* estimate);

/// One rollout of the Gauss-Markov / true-pose belief models: the closed loop of closed_loop.h, stopped at the first
/// collision. Forced inline, with flyClosedLoop, so that the whole rollout compiles into the sampling loop (~8% fewer
/// instructions per rollout than with flyClosedLoop called).
template <typename FootprintChecker>
struct ClosedLoopRollout
{
  const FootprintChecker& checker;
  const Pose2D& start;
  const Pose2D& target;
  const ControllerParams& controller;
  const ClosedLoopConfig& loop;
  const NoisyUnicycle* motion;
  const TransitionEstimatorParams& params;
  const PolicyFollower& attach;

  [[gnu::always_inline]] HopRolloutOutcome operator()(RandomSource& rng) const
  {
    const FootprintChecker& footprint = checker;
    const ClosedLoopResult flight =
        flyClosedLoop(start, target, controller, loop, motion, &rng,
                      [&footprint](double, const Pose2D& pose, const ControlOutput&)
                      {
                        return footprint.isFree(pose.x, pose.y);  // stop at the first collision
                      });
    // The belief's error is not kept: the supervisor attaches from the true end.
    return judgeHopFlight(flight, flight.final_pose, target, params, attach);
  }
};

/// The sampling loop for BeliefModel::Ekf: one EkfRollout (filter and buffers) flies every rollout of the hop, under
/// the supervisor's rules (flySupervised) with hop_timeout_rule supervisor, as Algorithm 1 flies it otherwise.
template <typename FootprintChecker>
[[gnu::noinline]] void sampleEkfRollouts(const FootprintChecker& checker, const Hop& hop,
                                         const TransitionEstimatorParams& params, const Pose2D& start,
                                         const Pose2D& target, const ClosedLoopConfig& loop, NoisyUnicycle* motion,
                                         const PolicyFollower& attach, HopEstimate* estimate)
{
  EkfRollout ekf(params.ekf_rollout.atState(hop.from));  // the hop starts as hops into its start arrive
  const auto is_free = [&checker](double, const Pose2D& pose, const ControlOutput&)
  {
    return checker.isFree(pose.x, pose.y);  // stop at the first collision
  };
  const bool supervised = params.supervision.hop_timeout_rule == HopTimeoutRule::Supervisor;
  // The phases at s' flown on from the hop's arrivals, when asked for.
  const auto* continue_with = supervised ? params.supervision.continue_with.get() : nullptr;
  PhaseContinuation continuation;
  continuation.controller = &params.controller;
  continuation.supervisor = &params.supervision.supervisor;
  continuation.dt_s = loop.dt_s;
  continuation.bins = params.supervision.phase_turn_bins;
  if (continue_with != nullptr)
  {
    const auto next = continue_with->find(hop.to);
    continuation.next_headings_rad = next == continue_with->end() ? nullptr : &next->second;
  }
  int rollout = -1;  // sampleRollouts flies the hop's rollouts in order, one thread per hop
  sampleRollouts(
      hop, params, motion,
      [&](RandomSource& rng)
      {
        ++rollout;
        if (!supervised)
        {
          const EkfRolloutResult result =
              ekf.fly(start, target, params.controller, loop.dt_s, loop.max_time_s, *motion, rng, is_free);
          return judgeHopFlight(result.flight, ekf.belief(), target, params, attach);
        }
        SupervisedPhase phase;
        phase.start = start;
        phase.target = target;
        phase.time_limit_s = loop.max_time_s;
        const SupervisedFlight flight = flySupervised(ekf, phase, params.controller, loop.dt_s,
                                                      params.supervision.supervisor, *motion, rng, is_free);
        HopRolloutOutcome outcome;
        switch (flight.end)
        {
          case PhaseEnd::Collision:
            outcome.end = HopRolloutOutcome::End::Collision;
            return outcome;
          case PhaseEnd::LostLocalization:
            outcome.end = HopRolloutOutcome::End::LostLocalization;
            return outcome;
          case PhaseEnd::Timeout:
          case PhaseEnd::Arrived:
            break;
        }
        ClosedLoopResult ended;
        ended.arrived = flight.end == PhaseEnd::Arrived;
        ended.final_pose = flight.truth;
        ended.time_s = flight.time_s;
        outcome = judgeHopFlight(ended, flight.belief, target, params, attach);
        if (continue_with != nullptr && outcome.end == HopRolloutOutcome::End::Success)
        {
          // Both phases from this arrival: the final alignment from a copy, on a stream of its own.
          EkfRollout aligning = ekf;
          RandomSource align_rng(finalAlignSeed(rolloutSeed(params.seed, hop.from, hop.to, rollout)));
          flyTurnAfterArrival(ekf, flight.truth, hop, rollout, continuation, *motion, rng, is_free, estimate);
          flyFinalAlignAfterArrival(aligning, flight.truth, hop, rollout, continuation, *motion, align_rng, is_free,
                                    estimate);
        }
        return outcome;
      },
      estimate);
}

/// BeliefModel::Exact is GaussMarkov with the error off: the same rollouts.
template <typename FootprintChecker>
[[gnu::noinline]] HopEstimate estimateHopExact(const FootprintChecker& checker, const Hop& hop,
                                               const TransitionEstimatorParams& params);
}  // namespace detail

/// Algorithm 1 for one hop. `checker.isFree(x, y)` tells whether the footprint centred at (x, y) is free.
template <typename FootprintChecker>
HopEstimate estimateHop(const FootprintChecker& checker, const Hop& hop, const TransitionEstimatorParams& params)
{
  if (params.belief_model == BeliefModel::Exact)
  {
    return detail::estimateHopExact(checker, hop, params);
  }
  HopEstimate estimate;
  estimate.from = hop.from;
  estimate.to = hop.to;
  estimate.nominal_time_s = nominalTraverseTime(hop, params);
  estimate.mean_time_s = std::nan("");
  const Pose2D start = hopStartPose(hop);
  const Pose2D target = hopTargetPose(hop);
  if (!std::isfinite(estimate.nominal_time_s) || !checker.isFree(start.x, start.y))
  {
    // Not even the noise-free flight arrives, or it starts inside an obstacle: the hop cannot succeed.
    estimate.samples = params.samples;
    estimate.collisions = checker.isFree(start.x, start.y) ? 0 : params.samples;
    estimate.misses = params.samples - estimate.collisions;
    wilsonInterval(0, estimate.samples, 1.96, &estimate.ci95_low, &estimate.ci95_high);
    return estimate;
  }

  ClosedLoopConfig loop;
  loop.dt_s = params.dt_s;
  loop.max_time_s = hopTimeLimit(params, estimate.nominal_time_s);
  NoisyUnicycle motion(params.noise);
  // The supervisor's attach rule over the roadmap's states, or the hop's own two without one.
  const std::shared_ptr<const PolicyFollower> own_attach =
      params.supervision.attach ? nullptr : attachRule(hopStates({hop}), params.supervision.supervisor);
  const PolicyFollower& attach = params.supervision.attach ? *params.supervision.attach : *own_attach;
  if (params.belief_model == BeliefModel::Ekf)
  {
    // Out of line, so that the EKF rollout does not take the inliner's budget from the loop below.
    detail::sampleEkfRollouts(checker, hop, params, start, target, loop, &motion, attach, &estimate);
    return estimate;
  }
  // Unconditionally (Exact was dispatched above): a condition here made GCC stop inlining flyClosedLoop into
  // this loop, ~6% fewer rollouts/s.
  loop.estimation_error = params.estimation_error;
  if constexpr (std::is_same_v<FootprintChecker, DistanceFieldChecker>)
  {
    if (params.simd_lanes)
    {
      detail::sampleLaneRollouts(checker, hop, params, start, target, loop, attach, &estimate);
      return estimate;
    }
  }
  const detail::ClosedLoopRollout<FootprintChecker> rollout{checker, start,   target, params.controller,
                                                            loop,    &motion, params, attach};
  detail::sampleRollouts(hop, params, &motion, rollout, &estimate);
  return estimate;
}

template <typename FootprintChecker>
HopEstimate detail::estimateHopExact(const FootprintChecker& checker, const Hop& hop,
                                     const TransitionEstimatorParams& params)
{
  TransitionEstimatorParams off = params;
  off.belief_model = BeliefModel::GaussMarkov;
  off.estimation_error = EstimationErrorParams{};
  return estimateHop(checker, hop, off);
}

/// Whether the phases outside the hops are flown on from the hop rollouts' arrivals (phase_continuation.h): EKF
/// rollouts under the supervisor's rule with the phases estimated. Otherwise estimatePhaseRisks flies them from
/// drawn starts, if they are estimated at all.
inline bool phasesFlownOn(const TransitionEstimatorParams& params)
{
  return params.supervision.estimate_phases && params.belief_model == BeliefModel::Ekf &&
         params.supervision.hop_timeout_rule == HopTimeoutRule::Supervisor;
}

/// Algorithm 1 for every hop, in parallel over hops (each hop's rollouts are seeded by rolloutSeed, so the result
/// does not depend on the thread count or the order of hops). `progress(done, total)` is called after each hop from
/// worker threads.
template <typename FootprintChecker>
std::vector<HopEstimate> estimateTransitions(const FootprintChecker& checker, const std::vector<Hop>& hops,
                                             const TransitionEstimatorParams& params,
                                             const std::function<void(std::size_t, std::size_t)>& progress = {})
{
  std::vector<HopEstimate> estimates(hops.size());
  std::atomic<std::size_t> done{0};
  TransitionEstimatorParams with_attach = params;
  if (!with_attach.supervision.attach)
  {
    with_attach.supervision.attach = attachRule(hopStates(hops), params.supervision.supervisor);
  }
  if (phasesFlownOn(params) && !with_attach.supervision.continue_with)
  {
    with_attach.supervision.continue_with =
        std::make_shared<const std::map<int, std::vector<double>>>(outgoingHeadings(hops));
  }
  parallelFor(hops.size(), params.threads,
              [&](std::size_t i)
              {
                estimates[i] = estimateHop(checker, hops[i], with_attach);
                const std::size_t finished = ++done;
                if (progress)
                {
                  progress(finished, hops.size());
                }
              });
  return estimates;
}

}  // namespace core
}  // namespace uav_mdp_nav
