#include "uav_mdp_nav/core/estimation/phase_continuation.h"

#include <cmath>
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

void flyOnAfterArrival(EkfRollout& ekf, const Pose2D& truth, const Hop& hop, int rollout,
                       const PhaseContinuation& continuation, const NoisyUnicycle& motion, RandomSource& rng,
                       const EkfRollout::StepVisitor& is_free, HopEstimate* estimate)
{
  const int bins = continuation.bins;
  estimate->turn_after.resize(bins);
  estimate->final_align_after.resize(bins);
  const PhaseRiskTable binning(bins);
  const double hop_heading = std::atan2(hop.to_y - hop.from_y, hop.to_x - hop.from_x);
  const std::vector<double>* next = continuation.next_headings_rad;
  const int k = rollout / 2;
  SupervisedPhase phase;
  phase.first = false;
  phase.start = truth;
  phase.time_limit_s = phaseTimeLimit(*continuation.supervisor);
  phase.target = {hop.to_x, hop.to_y, 0.0};
  int bin = 0;
  const bool turn = rollout % 2 == 0 && next != nullptr && !next->empty();
  if (turn)
  {
    phase.target.theta = (*next)[static_cast<std::size_t>(k) % next->size()];
    bin = binning.binOf(phase.target.theta - hop_heading);
  }
  else
  {
    bin = k % bins;
    const double sign = (k / bins) % 2 == 0 ? 1.0 : -1.0;
    phase.target.theta = bin == 0 ? ekf.belief().theta : wrapAngle(hop_heading + sign * binning.binCentre(bin));
    phase.settle_s = continuation.supervisor->final_settle_s;
  }
  const SupervisedFlight flight = flySupervised(ekf, phase, *continuation.controller, continuation.dt_s,
                                                *continuation.supervisor, motion, rng, is_free);
  addPhaseEnd(flight.end, flight.time_s, turn ? &estimate->turn_after[bin] : &estimate->final_align_after[bin]);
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
  return {tableFrom(estimates, bins, &HopEstimate::turn_after),
          tableFrom(estimates, bins, &HopEstimate::final_align_after)};
}

}  // namespace core
}  // namespace uav_mdp_nav
