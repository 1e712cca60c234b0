#pragma once

// The phases a mission flies after a hop, estimated on from the hop rollouts' own arrivals: a drone that arrives at
// s' by the hop s -> s' is where that hop left it (its offset along the hop, its belief error, its filter), so the
// turn in place there and the final alignment start from it, not from a drawn start. Each successful EKF hop
// rollout flies on into one of them under the supervisor's rules (flySupervised); the tallies of every hop into s'
// make the phase-risk tables of s' (phaseRisksFromHops), one cell per bin of |turn| as roadmap/phase_risk.h prices
// them. The cost is the hops' rollouts' own, not states x bins x samples.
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

/// What flyOnAfterArrival needs besides the rollout.
struct PhaseContinuation
{
  const ControllerParams* controller = nullptr;
  const MissionSupervisorParams* supervisor = nullptr;
  double dt_s = 0.05;
  int bins = 6;
  const std::vector<double>* next_headings_rad = nullptr;  ///< of the hops out of s' (none: only final alignments)
};

/// Flies on from successful hop rollout `rollout` of `hop` (`ekf` as the hop left it, `truth` the true pose there)
/// and counts the phase into estimate->turn_after or final_align_after (sized to `bins` here):
/// * even rollouts: the turn in place at s' to face hop (rollout / 2) mod n out of s' (the follower's Turning
///   target), counted in the bin of |its heading - the hop's|;
/// * odd rollouts: the final alignment at s' as the goal, with its settle window: bin k = (rollout / 2) mod bins;
///   bin 0 holds the heading the drone arrived with (a goal without a heading, PolicyFollower::alignAtGoal), bin
///   k > 0 turns to the hop's heading +- the bin's centre (the sign alternating).
/// Every state a hop arrives at gets final alignments, a state with hops out of it turns.
void flyOnAfterArrival(EkfRollout& ekf, const Pose2D& truth, const Hop& hop, int rollout,
                       const PhaseContinuation& continuation, const NoisyUnicycle& motion, RandomSource& rng,
                       const EkfRollout::StepVisitor& is_free, HopEstimate* estimate);

/// The phase-risk tables from the hops' tallies: per state, the sum over the hops into it. A bin no arrival flew
/// takes the cells of the state's nearest bin that has some (the larger turn on a tie), so every query of a state
/// with arrivals is priced by what was flown there; a state no hop arrived at has no cells (no risk priced).
PhaseRisks phaseRisksFromHops(const std::vector<HopEstimate>& estimates, int bins);

}  // namespace core
}  // namespace uav_mdp_nav
