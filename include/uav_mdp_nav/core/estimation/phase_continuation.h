#pragma once

// The phases a mission flies after a hop, estimated on from the hop rollouts' own arrivals: a drone that arrives at
// s' by the hop s -> s' is where that hop left it (its offset along the hop, its belief error, its filter), so the
// turn in place there and the final alignment start from it, not from a drawn start. Each successful EKF hop
// rollout flies on into both (the final alignment from a copy of the rollout) under the supervisor's rules
// (flySupervised); the tallies of every hop into s' make the phase-risk tables of s' (phaseRisksFromHops), one cell
// per bin of |turn| as roadmap/phase_risk.h prices them. The cost is the hops' rollouts' own plus the two phases,
// not states x bins x samples.
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "uav_mdp_nav/core/estimation/supervised_rollout.h"
#include "uav_mdp_nav/core/roadmap/hop.h"
#include "uav_mdp_nav/core/roadmap/phase_risk.h"

namespace uav_mdp_nav
{
namespace core
{
/// The follower's limit for a turn in place or a final alignment: each try has min_hop_timeout_s, then it
/// re-attaches to the same state and starts again, at most max_reattachments times.
double phaseTimeLimit(const MissionSupervisorParams& supervisor);

/// Counts one phase rollout into `cell` (its mean time over the successes).
void addPhaseEnd(PhaseEnd end, double time_s, PhaseRiskCell* cell);

/// The headings of the hops out of each state, in the order of `hops`.
std::map<int, std::vector<double>> outgoingHeadings(const std::vector<Hop>& hops);

/// What the phases flown on need besides the rollout.
struct PhaseContinuation
{
  const ControllerParams* controller = nullptr;
  const MissionSupervisorParams* supervisor = nullptr;
  double dt_s = 0.05;
  int bins = 6;
  const std::vector<double>* next_headings_rad = nullptr;  ///< of the hops out of s' (none: only final alignments)
};

/// The turn in place flown on from successful hop rollout `rollout` of `hop` (`ekf` as the hop left it, `truth` the
/// true pose there) to face hop `rollout` mod n out of s' (the follower's Turning target), counted into
/// estimate->turn_after (sized to `bins` here) in the bin of |its heading - the hop's|. Nothing without hops out of
/// s'.
void flyTurnAfterArrival(EkfRollout& ekf, const Pose2D& truth, const Hop& hop, int rollout,
                         const PhaseContinuation& continuation, const NoisyUnicycle& motion, RandomSource& rng,
                         const EkfRollout::StepVisitor& is_free, HopEstimate* estimate);

/// The final alignment at s' as the goal, with its settle window, flown on from the same arrival (a copy of the
/// rollout) into estimate->final_align_after: even rollouts in bin 0, holding the heading the drone arrived with (a
/// goal without a heading, PolicyFollower::alignAtGoal, the usual case); odd ones in bin 1 + (rollout / 2) mod
/// (bins - 1), turning to the hop's heading +- the bin's centre (the sign alternating).
void flyFinalAlignAfterArrival(EkfRollout& ekf, const Pose2D& truth, const Hop& hop, int rollout,
                               const PhaseContinuation& continuation, const NoisyUnicycle& motion, RandomSource& rng,
                               const EkfRollout::StepVisitor& is_free, HopEstimate* estimate);

/// The seed of the final alignment flown on from rollout `rollout` of a hop whose own seed is `hop_rollout_seed`:
/// a stream apart from the hop's and its turn's.
std::uint64_t finalAlignSeed(std::uint64_t hop_rollout_seed);

/// The phase-risk tables from the hops' tallies: per state, the sum over the hops into it. A bin no arrival flew
/// takes the cells of the state's nearest bin that has some (the larger turn on a tie), so every query of a state
/// with arrivals is priced by what was flown there; a state no hop arrived at has no cells (no risk priced). The
/// by-origin tables hold each hop's own flown cells (PhaseRisks::turnSuccess prefers them).
PhaseRisks phaseRisksFromHops(const std::vector<HopEstimate>& estimates, int bins);

}  // namespace core
}  // namespace uav_mdp_nav
