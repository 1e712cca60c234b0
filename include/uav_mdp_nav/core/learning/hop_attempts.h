#pragma once

// Hop attempts flown in missions and what they say about each hop's success probability: the executive's status
// sequence (mission/status) cut into attempts s -> s', counted per directed hop, and a Beta posterior around the
// Monte Carlo estimate (Algorithm 1) written back as a transitions file (estimation/roadmap_transitions_file.h).
#include <string>
#include <vector>

#include "uav_mdp_nav/core/roadmap/hop.h"
#include "uav_mdp_nav/core/roadmap/phase_risk.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace core
{
/// The executive's phases, numbered as uav_mdp_nav/MissionStatus's constants.
enum class StatusPhase
{
  Idle = 0,
  Planning = 1,
  Turning = 2,
  Hopping = 3,
  FinalAlign = 4,
  Holding = 5,
  Succeeded = 6,
  Aborted = 7,
  Canceled = 8,
};

/// One mission/status message, as far as hop attempts need it.
struct StatusRecord
{
  double time_s = 0.0;
  StatusPhase phase = StatusPhase::Idle;
  int current_state = -1;
  int next_state = -1;
  int reattachments = 0;
};

/// One hop flown from `from` towards `to`.
struct HopAttempt
{
  int from = -1;
  int to = -1;
  double start_s = 0.0;
  double end_s = 0.0;
  bool succeeded = false;
  int ended_at_state = -1;  ///< the state the executive went on from (-1: none, the mission ended off the roadmap)
};

/// What the records held besides completed attempts.
struct HopAttemptCounts
{
  int completed = 0;
  int canceled = 0;    ///< ended by a cancel or preemption: no outcome of the hop, not counted
  int unfinished = 0;  ///< still hopping at the last record
};

/// Cuts a time-ordered status sequence into hop attempts. An attempt starts with HOPPING (current s, next s') and
/// lasts while the status stays HOPPING or HOLDING with the same (s, s') and re-attachment count. It succeeded when
/// the first status after it stands at s' with no new re-attachment; a re-attachment elsewhere, an abort (collision,
/// lost localization, off the roadmap) or a change of plan before s' is a failure; a cancel is not counted.
std::vector<HopAttempt> extractHopAttempts(const std::vector<StatusRecord>& records,
                                           HopAttemptCounts* counts = nullptr);

/// Flown successes and failures of one directed hop.
struct HopTally
{
  int from = -1;
  int to = -1;
  int successes = 0;
  int failures = 0;
};

/// Attempts summed per directed hop, in order of (from, to).
std::vector<HopTally> tallyHopAttempts(const std::vector<HopAttempt>& attempts);

/// Empty when every attempt is a directed hop of the roadmap; otherwise a message naming the first one that is not
/// (a status from a mission on another roadmap).
std::string checkAttemptsOnRoadmap(const std::vector<HopAttempt>& attempts, const Roadmap& roadmap);

/// Empty when `recorded` has the states of `expected` (ids, positions within tolerance_m) and its edges; otherwise
/// the first difference (a bag recorded on another roadmap).
std::string roadmapMismatch(const Roadmap& expected, const Roadmap& recorded, double tolerance_m = 1e-3);

/// A Beta posterior of a success probability.
struct BetaPosterior
{
  double mean = 0.0;
  double ci95_low = 0.0;  ///< equal-tailed 95 % credible interval
  double ci95_high = 1.0;
  double alpha = 1.0;
  double beta = 1.0;
};

/// Beta(n0 * p0, n0 * (1 - p0)) prior (the Monte Carlo estimate p0 weighted as n0 flights, with p0 clamped to
/// [0.5/n0, 1 - 0.5/n0] so neither parameter is zero) updated by `successes` of `attempts` flights.
BetaPosterior betaPosterior(double prior_probability, double prior_sample_size, int successes, int attempts);

/// The prior estimates with each flown hop's posterior: probability and ci95 from betaPosterior, and the outcome
/// counts of a file of prior_sample_size + attempts samples (the prior's kinds scaled to prior_sample_size, the
/// flown failures counted as misses). Hops never flown keep their estimate. Throws std::invalid_argument naming a
/// flown hop the prior has no estimate for.
std::vector<HopEstimate> posteriorEstimates(const std::vector<HopEstimate>& prior, const std::vector<HopTally>& flown,
                                            int prior_sample_size);

/// saveRoadmapWithTransitions with `provenance` appended as comment lines (what the posterior was learnt from).
void savePosteriorTransitions(const std::string& path, const Roadmap& roadmap,
                              const std::vector<HopEstimate>& estimates, const PhaseRisks& phase_risks,
                              const std::vector<std::string>& provenance);

}  // namespace core
}  // namespace uav_mdp_nav
