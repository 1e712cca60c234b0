#include "uav_mdp_nav/core/estimation/phase_continuation.h"

#include <cmath>
#include <algorithm>
#include <cstdlib>

#include "uav_mdp_nav/core/common/angles.h"

namespace uav_mdp_nav
{
namespace core
{
double phaseTimeLimit(const MissionSupervisorParams& supervisor)
{
  return supervisor.follower.min_hop_timeout_s * (supervisor.follower.max_reattachments + 1);
}

void addPhaseEnd(PhaseEnd end, double time_s, PhaseRiskCell* cell)
{
  ++cell->samples;
  switch (end)
  {
    case PhaseEnd::Arrived:
      ++cell->successes;
      cell->mean_time_s =
          cell->successes == 1 ? time_s : cell->mean_time_s + (time_s - cell->mean_time_s) / cell->successes;
      break;
    case PhaseEnd::Collision:
      ++cell->collisions;
      break;
    case PhaseEnd::LostLocalization:
      ++cell->lost_localization;
      break;
    case PhaseEnd::Timeout:
      ++cell->timeouts;
      break;
  }
}

std::map<int, std::vector<double>> outgoingHeadings(const std::vector<Hop>& hops)
{
  std::map<int, std::vector<double>> headings;
  for (const Hop& hop : hops)
  {
    headings[hop.from].push_back(std::atan2(hop.to_y - hop.from_y, hop.to_x - hop.from_x));
  }
  return headings;
}

namespace
{
/// The phase's target at s' with `heading`, flown on from `truth`; its end counted into row[bin].
void flyPhaseOn(EkfRollout& ekf, const Pose2D& truth, const Hop& hop, double heading, double settle_s, int bin,
                const PhaseContinuation& continuation, const NoisyUnicycle& motion, RandomSource& rng,
                const EkfRollout::StepVisitor& is_free, std::vector<PhaseRiskCell>* row)
{
  row->resize(continuation.bins);
  SupervisedPhase phase;
  phase.first = false;
  phase.start = truth;
  phase.target = {hop.to_x, hop.to_y, heading};
  phase.time_limit_s = phaseTimeLimit(*continuation.supervisor);
  phase.settle_s = settle_s;
  const SupervisedFlight flight = flySupervised(ekf, phase, *continuation.controller, continuation.dt_s,
                                                *continuation.supervisor, motion, rng, is_free);
  addPhaseEnd(flight.end, flight.time_s, &(*row)[bin]);
}

double hopHeading(const Hop& hop)
{
  return std::atan2(hop.to_y - hop.from_y, hop.to_x - hop.from_x);
}
}  // namespace

void flyTurnAfterArrival(EkfRollout& ekf, const Pose2D& truth, const Hop& hop, int rollout,
                         const PhaseContinuation& continuation, const NoisyUnicycle& motion, RandomSource& rng,
                         const EkfRollout::StepVisitor& is_free, HopEstimate* estimate)
{
  const std::vector<double>* next = continuation.next_headings_rad;
  if (next == nullptr || next->empty())
  {
    return;
  }
  const double heading = (*next)[static_cast<std::size_t>(rollout) % next->size()];
  const int bin = PhaseRiskTable(continuation.bins).binOf(heading - hopHeading(hop));
  flyPhaseOn(ekf, truth, hop, heading, 0.0, bin, continuation, motion, rng, is_free, &estimate->turn_after);
}

void flyFinalAlignAfterArrival(EkfRollout& ekf, const Pose2D& truth, const Hop& hop, int rollout,
                               const PhaseContinuation& continuation, const NoisyUnicycle& motion, RandomSource& rng,
                               const EkfRollout::StepVisitor& is_free, HopEstimate* estimate)
{
  const int bins = continuation.bins;
  const int k = rollout / 2;
  const int bin = rollout % 2 == 0 || bins == 1 ? 0 : 1 + k % (bins - 1);
  const double sign = (k / std::max(1, bins - 1)) % 2 == 0 ? 1.0 : -1.0;
  const double heading =
      bin == 0 ? ekf.belief().theta : wrapAngle(hopHeading(hop) + sign * PhaseRiskTable(bins).binCentre(bin));
  flyPhaseOn(ekf, truth, hop, heading, continuation.supervisor->final_settle_s, bin, continuation, motion, rng, is_free,
             &estimate->final_align_after);
}

std::uint64_t finalAlignSeed(std::uint64_t hop_rollout_seed)
{
  return RandomSource::streamSeed(hop_rollout_seed, 0x66696e616cULL);  // "final"
}

namespace
{
void addCell(const PhaseRiskCell& from, PhaseRiskCell* into)
{
  const int successes = into->successes + from.successes;
  if (from.successes > 0)
  {
    into->mean_time_s = into->successes == 0
                            ? from.mean_time_s
                            : (into->mean_time_s * into->successes + from.mean_time_s * from.successes) / successes;
  }
  into->samples += from.samples;
  into->successes = successes;
  into->collisions += from.collisions;
  into->lost_localization += from.lost_localization;
  into->timeouts += from.timeouts;
}

/// Sums the hops' cells per arrival state, then fills the bins nobody flew from the nearest flown one.
PhaseRiskTable tableFrom(const std::vector<HopEstimate>& estimates, int bins,
                         const std::vector<PhaseRiskCell> HopEstimate::*cells)
{
  std::map<int, std::vector<PhaseRiskCell>> sums;
  for (const HopEstimate& estimate : estimates)
  {
    const std::vector<PhaseRiskCell>& hop_cells = estimate.*cells;
    if (static_cast<int>(hop_cells.size()) != bins)
    {
      continue;
    }
    std::vector<PhaseRiskCell>& row = sums[estimate.to];
    row.resize(bins);
    for (int bin = 0; bin < bins; ++bin)
    {
      addCell(hop_cells[bin], &row[bin]);
    }
  }
  PhaseRiskTable table(bins);
  for (const auto& [state, row] : sums)
  {
    for (int bin = 0; bin < bins; ++bin)
    {
      int source = -1;
      for (int distance = 0; distance < bins && source < 0; ++distance)
      {
        for (int candidate : {bin + distance, bin - distance})  // the larger turn first
        {
          if (source < 0 && candidate >= 0 && candidate < bins && row[candidate].samples > 0)
          {
            source = candidate;
          }
        }
      }
      if (source >= 0)
      {
        table.set(state, bin, row[source]);
      }
    }
  }
  return table;
}
}  // namespace

PhaseRisks phaseRisksFromHops(const std::vector<HopEstimate>& estimates, int bins)
{
  PhaseRisks risks;
  risks.turn = tableFrom(estimates, bins, &HopEstimate::turn_after);
  risks.final_align = tableFrom(estimates, bins, &HopEstimate::final_align_after);
  for (const HopEstimate& e : estimates)
  {
    for (const auto& [cells, by_origin] : {std::pair{&e.turn_after, &risks.turn_by_origin},
                                           std::pair{&e.final_align_after, &risks.final_align_by_origin}})
    {
      for (int bin = 0; bin < static_cast<int>(cells->size()) && bin < bins; ++bin)
      {
        if ((*cells)[bin].samples > 0)
        {
          by_origin->try_emplace(e.from, bins).first->second.set(e.to, bin, (*cells)[bin]);
        }
      }
    }
  }
  return risks;
}

}  // namespace core
}  // namespace uav_mdp_nav
