#pragma once

// Statistics over many simulated missions (the evaluate tool): success proportions with Wilson intervals,
// differences of proportions with Newcombe's interval, mean differences with Welch's normal interval, and the
// calibration of Algorithm 1's predictions against what the missions measured, per hop and per plan.
#include <map>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/evaluation/mission_simulation.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
namespace core
{
/// successes out of n with the 95% Wilson score interval (n = 0: rate 0, interval [0, 1]).
struct Proportion
{
  int successes = 0;
  int n = 0;
  double rate = 0.0;
  double ci95_low = 0.0;
  double ci95_high = 1.0;
  bool contains(double p) const { return p >= ci95_low && p <= ci95_high; }
};
Proportion proportion(int successes, int n);

/// A difference a - b with its 95% interval.
struct Difference
{
  double value = 0.0;
  double ci95_low = 0.0;
  double ci95_high = 0.0;
};

/// a.rate - b.rate with Newcombe's hybrid score interval (Newcombe 1998, "Interval estimation for the difference
/// between independent proportions", method 10), built from the two Wilson intervals. For missions flown with the
/// same seeds (common random numbers) the samples are positively correlated and the interval is conservative.
Difference newcombeDifference(const Proportion& a, const Proportion& b);

/// Summary of a sample (e.g. mission times).
struct SampleStats
{
  int n = 0;
  double mean = 0.0;
  double std = 0.0;  ///< sample standard deviation (n - 1)
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};
SampleStats sampleStats(const std::vector<double>& values);

/// a.mean - b.mean with Welch's normal-approximation interval (1.96 sqrt(s_a^2 / n_a + s_b^2 / n_b)); zero width
/// when either sample is empty.
Difference meanDifference(const SampleStats& a, const SampleStats& b);

/// What a set of missions of one plan measured.
struct MissionSummary
{
  int runs = 0;
  Proportion success;         ///< outcome Succeeded
  Proportion strict_success;  ///< MissionResult::strictSuccess: exactly the planned hops, each within the margin
  std::map<MissionOutcome, int> outcomes;         ///< every outcome, zeros included
  std::map<std::string, int> failures_by_reason;  ///< "<outcome> during <where>" (the follower's reason when aborted)
  std::map<std::string, int> failures_by_phase;   ///< failurePhase of each failed mission, every phase (zeros too)
  SampleStats time_s;                             ///< flight time of the successful missions
  SampleStats final_position_error_m;             ///< of the successful missions, ground truth
  SampleStats final_heading_error_rad;
  double mean_reattachments = 0.0;
  double mean_replans = 0.0;  ///< live re-planning's requests per mission (MissionResult::replans)
  long hop_attempts = 0;
  long hops_within_margin = 0;
  /// RMS over the hop attempts of the true start's offset from Algorithm 1's start (per axis x, y: the position
  /// RMS / sqrt(2); heading) and of the belief's error at the start: what the EKF rollouts' initial stds stand for.
  double hop_start_offset_rms_m = 0.0;
  double hop_start_offset_rms_rad = 0.0;
  double hop_start_belief_error_rms_m = 0.0;
  double hop_start_belief_error_rms_rad = 0.0;

  double rate(MissionOutcome outcome) const;
};
MissionSummary summarizeMissions(const std::vector<MissionResult>& results, const std::vector<int>& planned_path);

/// The phase a failed mission failed in: "turn", "hop" or "final_align" (a collision or an abort, by the follower's
/// last flight phase), "lost_localization", "timeout", or "other" (a fault, invalid input, an abort before flying);
/// empty for a success.
std::string failurePhase(const MissionResult& result);
/// Every value failurePhase gives a failure, in that order.
const std::vector<std::string>& failurePhases();

/// The grouping key of a failure: outcome and where it happened, without coordinates, so alike failures add up.
std::string failureKey(const MissionResult& result);

/// One directed hop: Algorithm 1's prediction against the fraction of flown attempts that ended within the margin
/// without a collision.
struct HopCalibration
{
  int from = -1;
  int to = -1;
  double predicted = 0.0;  ///< the estimate's p
  double predicted_ci95_low = 0.0;
  double predicted_ci95_high = 1.0;
  Proportion measured;
  bool prediction_inside = false;  ///< predicted lies inside measured's 95% interval
};

/// Every hop attempted in `results` (in order of first attempt), matched to its estimate (predicted NaN when the
/// estimates lack it).
std::vector<HopCalibration> calibrateHops(const std::vector<const MissionResult*>& results,
                                          const std::vector<HopEstimate>& estimates);

}  // namespace core
}  // namespace uav_mdp_nav
