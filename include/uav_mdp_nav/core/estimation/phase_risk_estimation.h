#pragma once

// Monte Carlo estimate of the phases a mission flies outside the hops (roadmap/phase_risk.h) from drawn starts: the
// follower's turn in place at a state before each hop, and at the goal the final alignment with the supervisor's
// settle window. Per roadmap state and bin of |turn|, rollouts start at the state as hops there end and fly the
// turn by the bin's centre, the controller acting on the belief, under the supervisor's rules
// (supervised_rollout.h). Used where the phases are not flown on from the hops' own arrivals (phasesFlownOn,
// phase_continuation.h): the Gauss-Markov and true-pose belief models and Algorithm 1's timeout rule.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <map>
#include <vector>

#include "uav_mdp_nav/core/common/parallel.h"
#include "uav_mdp_nav/core/estimation/phase_continuation.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/roadmap/phase_risk.h"

namespace uav_mdp_nav
{
namespace core
{
/// The phase a PhaseRiskTable prices.
enum class MissionPhase
{
  Turn = 0,        ///< PhaseRisks::turn: until the follower would start the hop (the controller's ARRIVED)
  FinalAlign = 1,  ///< PhaseRisks::final_align: ARRIVED, then the settle window until the supervisor's SUCCESS
};

/// Seed of rollout `rollout` of the cell (state, bin) of `phase`: the same for any thread count or order, and apart
/// from every hop rollout's (rolloutSeed of another stream).
inline std::uint64_t phaseRolloutSeed(std::uint64_t seed, MissionPhase phase, int state, int bin, int rollout)
{
  const std::uint64_t phase_stream = RandomSource::streamSeed(seed, 0x50484153450000ULL + static_cast<int>(phase));
  return rolloutSeed(phase_stream, state, bin, rollout);
}

/// A roadmap state and the headings of the hops out of it (the turns' targets).
struct PhaseState
{
  int id = 0;
  double x = 0.0, y = 0.0;
  std::vector<double> headings_rad;
};
/// The states of a hop list with their outgoing hops' headings, by id.
std::vector<PhaseState> phaseStates(const std::vector<Hop>& hops);

/// Rollouts per cell: supervision.phase_samples, or samples when 0.
int phaseSamples(const TransitionEstimatorParams& params);

/// The rollouts of one cell. Rollout i turns to the heading of the state's hop i/2 (cycling) from that heading
/// minus (i even) or plus (i odd) the bin's centre. EKF belief: the start drawn as a hop from the state starts
/// (ekf_rollout.atState: anchored on the belief when measured, redrawn out of walls), flown by flySupervised
/// (holds, the settle window; timeout (max_reattachments + 1) x min_hop_timeout_s: the follower's deadline and its
/// re-attachments to the same state). Gauss-Markov / exact: the closed loop from the state on
/// the belief-error model; the final alignment is the turn alone (no settle window: no filter to move the belief).
template <typename FootprintChecker>
PhaseRiskCell estimatePhaseCell(const FootprintChecker& checker, const PhaseState& state, MissionPhase phase,
                                double turn_rad, int bin, const TransitionEstimatorParams& params)
{
  PhaseRiskCell cell;
  const int samples = phaseSamples(params);
  if (!checker.isFree(state.x, state.y) || state.headings_rad.empty())
  {
    cell.samples = samples;
    cell.collisions = checker.isFree(state.x, state.y) ? 0 : cell.samples;
    cell.timeouts = cell.samples - cell.collisions;
    return cell;
  }
  const MissionSupervisorParams& supervisor = params.supervision.supervisor;
  // A turn (or the final alignment) not done by min_hop_timeout_s re-attaches to the nearest state, the same one
  // for a drone still turning at it, and starts again: it fails after max_reattachments such retries.
  const double limit_s = phaseTimeLimit(supervisor);
  NoisyUnicycle motion(params.noise);
  const bool ekf_belief = params.belief_model == BeliefModel::Ekf;
  std::unique_ptr<EkfRollout> ekf =
      ekf_belief ? std::make_unique<EkfRollout>(params.ekf_rollout.atState(state.id)) : nullptr;
  ClosedLoopConfig loop;
  loop.dt_s = params.dt_s;
  loop.max_time_s = limit_s;
  if (params.belief_model == BeliefModel::GaussMarkov)
  {
    loop.estimation_error = params.estimation_error;
  }
  const auto is_free = [&checker](double, const Pose2D& pose, const ControlOutput&)
  { return checker.isFree(pose.x, pose.y); };
  const int headings = static_cast<int>(state.headings_rad.size());
  for (int i = 0; i < samples; ++i)
  {
    RandomSource rng(phaseRolloutSeed(params.seed, phase, state.id, bin, i));
    motion.startRollout(rng);
    const double heading = state.headings_rad[(i / 2) % headings];
    const double sign = i % 2 == 0 ? 1.0 : -1.0;
    const Pose2D start{state.x, state.y, wrapAngle(heading - sign * turn_rad)};
    const Pose2D target{state.x, state.y, heading};
    PhaseEnd end = PhaseEnd::Timeout;
    double time_s = 0.0;
    if (ekf)
    {
      SupervisedPhase flown;
      flown.start = start;
      flown.target = target;
      flown.time_limit_s = limit_s;
      flown.settle_s = phase == MissionPhase::FinalAlign ? supervisor.final_settle_s : 0.0;
      const SupervisedFlight flight =
          flySupervised(*ekf, flown, params.controller, params.dt_s, supervisor, motion, rng, is_free);
      end = flight.end;
      time_s = flight.time_s;
    }
    else
    {
      const ClosedLoopResult flight = flyClosedLoop(start, target, params.controller, loop, &motion, &rng, is_free);
      end = flight.stopped_by_visitor ? PhaseEnd::Collision : flight.arrived ? PhaseEnd::Arrived : PhaseEnd::Timeout;
      time_s = flight.time_s;
    }
    addPhaseEnd(end, time_s, &cell);
  }
  return cell;
}

/// Both phase tables over the states of `hops` (supervision.phase_turn_bins bins), in parallel over the cells;
/// `progress(done, total)` after each cell, from worker threads. Needs the EKF's markers (and line of sight) set as
/// for estimateTransitions with belief model ekf.
template <typename FootprintChecker>
PhaseRisks estimatePhaseRisks(const FootprintChecker& checker, const std::vector<Hop>& hops,
                              const TransitionEstimatorParams& params,
                              const std::function<void(std::size_t, std::size_t)>& progress = {})
{
  const std::vector<PhaseState> states = phaseStates(hops);
  const int bins = params.supervision.phase_turn_bins;
  PhaseRisks risks;
  risks.turn = PhaseRiskTable(bins);
  risks.final_align = PhaseRiskTable(bins);
  const std::size_t per_phase = states.size() * static_cast<std::size_t>(bins);
  std::vector<PhaseRiskCell> cells(2 * per_phase);
  std::atomic<std::size_t> done{0};
  parallelFor(cells.size(), params.threads,
              [&](std::size_t i)
              {
                const MissionPhase phase = i < per_phase ? MissionPhase::Turn : MissionPhase::FinalAlign;
                const std::size_t in_phase = i % per_phase;
                const int bin = static_cast<int>(in_phase % bins);
                cells[i] =
                    estimatePhaseCell(checker, states[in_phase / bins], phase, risks.turn.binCentre(bin), bin, params);
                const std::size_t finished = ++done;
                if (progress)
                {
                  progress(finished, cells.size());
                }
              });
  for (std::size_t i = 0; i < cells.size(); ++i)
  {
    const std::size_t in_phase = i % per_phase;
    PhaseRiskTable& table = i < per_phase ? risks.turn : risks.final_align;
    table.set(states[in_phase / bins].id, static_cast<int>(in_phase % bins), cells[i]);
  }
  return risks;
}

}  // namespace core
}  // namespace uav_mdp_nav
