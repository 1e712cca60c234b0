#pragma once

// Monte Carlo estimate of each roadmap hop's success probability: the paper's Algorithm 1, flying the same closed
// loop the drone flies (SwitchingController + NoisyUnicycle, closed_loop.h).
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/parallel.h"
#include "uav_mdp_nav/core/common/statistics.h"
#include "uav_mdp_nav/core/motion/closed_loop.h"
#include "uav_mdp_nav/core/roadmap/hop.h"
#include "uav_mdp_nav/core/estimation/ekf_rollout.h"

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
}

/// The Markov manoeuvre of a hop (docs/errata.md E14): the executive turns the drone in place to face s', then flies
/// the switching controller to s', arriving with that heading. So a rollout starts at s facing s', whatever came
/// before, and the hop's success depends only on (s, s').
Pose2D hopStartPose(const Hop& hop);
Pose2D hopTargetPose(const Hop& hop);

/// Noise-free closed-loop traverse time of a hop (Algorithm 1's "timeStep"); +inf if it does not arrive.
double nominalTraverseTime(const Hop& hop, const TransitionEstimatorParams& params);

/// Seed of rollout `rollout` of the hop from -> to: the same for any thread count, order or list of hops.
inline std::uint64_t rolloutSeed(std::uint64_t seed, int from, int to, int rollout)
{
  const std::uint64_t hop_key =
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
  return RandomSource::streamSeed(RandomSource::streamSeed(seed, hop_key), static_cast<std::uint64_t>(rollout));
}

namespace detail
{
/// Algorithm 1's sampling loop (in batches in adaptive mode), one template for every belief model so that each
/// compiles it with its own rollout inlined: rollout i of the hop draws from a fresh RandomSource seeded by
/// rolloutSeed, restarts `motion` with it and flies `flyRollout(rng)` (a ClosedLoopResult on the true pose); one that
/// the visitor stopped collided, one that ends r = margin_m or farther from the target missed, the others succeeded.
template <typename FlyRollout>
[[gnu::always_inline]] inline void sampleRollouts(const Hop& hop, const TransitionEstimatorParams& params,
                                                  const Pose2D& target, NoisyUnicycle* motion,
                                                  const FlyRollout& flyRollout, HopEstimate* estimate)
{
  double time_sum_s = 0.0;
  const int batch = params.adaptive ? params.adaptive_batch : params.samples;
  while (estimate->samples < params.samples)
  {
    const int batch_end = std::min(params.samples, estimate->samples + batch);
    for (int i = estimate->samples; i < batch_end; ++i)
    {
      RandomSource rng(rolloutSeed(params.seed, hop.from, hop.to, i));
      motion->startRollout(rng);
      const ClosedLoopResult flight = flyRollout(rng);
      if (flight.stopped_by_visitor)
      {
        ++estimate->collisions;
      }
      else if (std::hypot(flight.final_pose.x - target.x, flight.final_pose.y - target.y) >= params.margin_m)
      {
        ++estimate->misses;
      }
      else
      {
        ++estimate->successes;
        time_sum_s += flight.time_s;
      }
    }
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
    estimate->mean_time_s = time_sum_s / estimate->successes;
  }
}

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

  [[gnu::always_inline]] ClosedLoopResult operator()(RandomSource& rng) const
  {
    const FootprintChecker& footprint = checker;
    return flyClosedLoop(start, target, controller, loop, motion, &rng,
                         [&footprint](double, const Pose2D& pose, const ControlOutput&)
                         {
                           return footprint.isFree(pose.x, pose.y);  // stop at the first collision
                         });
  }
};

/// The sampling loop for BeliefModel::Ekf: one EkfRollout (filter and buffers) flies every rollout of the hop.
template <typename FootprintChecker>
[[gnu::noinline]] void sampleEkfRollouts(const FootprintChecker& checker, const Hop& hop,
                                         const TransitionEstimatorParams& params, const Pose2D& start,
                                         const Pose2D& target, const ClosedLoopConfig& loop, NoisyUnicycle* motion,
                                         HopEstimate* estimate)
{
  EkfRollout ekf(params.ekf_rollout.atState(hop.from));  // the hop starts as hops into its start arrive
  sampleRollouts(
      hop, params, target, motion,
      [&](RandomSource& rng)
      {
        return ekf
            .fly(start, target, params.controller, loop.dt_s, loop.max_time_s, *motion, rng,
                 [&checker](double, const Pose2D& pose, const ControlOutput&)
                 {
                   return checker.isFree(pose.x, pose.y);  // stop at the first collision
                 })
            .flight;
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
  loop.max_time_s = params.time_limit_factor * estimate.nominal_time_s;
  NoisyUnicycle motion(params.noise);
  if (params.belief_model == BeliefModel::Ekf)
  {
    // Out of line, so that the EKF rollout does not take the inliner's budget from the loop below.
    detail::sampleEkfRollouts(checker, hop, params, start, target, loop, &motion, &estimate);
    return estimate;
  }
  // Unconditionally (Exact was dispatched above): a condition here made GCC stop inlining flyClosedLoop into
  // this loop, ~6% fewer rollouts/s.
  loop.estimation_error = params.estimation_error;
  const detail::ClosedLoopRollout<FootprintChecker> rollout{checker, start, target, params.controller, loop, &motion};
  detail::sampleRollouts(hop, params, target, &motion, rollout, &estimate);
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
  parallelFor(hops.size(), params.threads,
              [&](std::size_t i)
              {
                estimates[i] = estimateHop(checker, hops[i], params);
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
