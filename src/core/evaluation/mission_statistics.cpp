#include "uav_mdp_nav/core/evaluation/mission_statistics.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "uav_mdp_nav/core/localization/localization_flight.h"

namespace uav_mdp_nav
{
namespace core
{
Proportion proportion(int successes, int n)
{
  Proportion p;
  p.successes = successes;
  p.n = n;
  p.rate = n > 0 ? static_cast<double>(successes) / n : 0.0;
  wilsonInterval(successes, n, 1.96, &p.ci95_low, &p.ci95_high);
  // The score interval reaches 0 or 1 exactly at 0 or n successes; rounding left 1 - 1e-16 (so p = 1 "outside").
  if (successes == 0)
  {
    p.ci95_low = 0.0;
  }
  if (successes == n)
  {
    p.ci95_high = 1.0;
  }
  return p;
}

Difference newcombeDifference(const Proportion& a, const Proportion& b)
{
  Difference d;
  d.value = a.rate - b.rate;
  d.ci95_low = d.value - std::hypot(a.rate - a.ci95_low, b.ci95_high - b.rate);
  d.ci95_high = d.value + std::hypot(a.ci95_high - a.rate, b.rate - b.ci95_low);
  return d;
}

SampleStats sampleStats(const std::vector<double>& values)
{
  SampleStats s;
  s.n = static_cast<int>(values.size());
  if (values.empty())
  {
    return s;
  }
  double sum = 0.0;
  for (double v : values)
  {
    sum += v;
  }
  s.mean = sum / s.n;
  double sq = 0.0;
  for (double v : values)
  {
    sq += (v - s.mean) * (v - s.mean);
  }
  s.std = s.n > 1 ? std::sqrt(sq / (s.n - 1)) : 0.0;
  s.median = percentile(values, 50.0);
  s.p95 = percentile(values, 95.0);
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

Difference meanDifference(const SampleStats& a, const SampleStats& b)
{
  Difference d;
  d.value = a.mean - b.mean;
  if (a.n == 0 || b.n == 0)
  {
    d.ci95_low = d.ci95_high = d.value;
    return d;
  }
  const double half = 1.96 * std::sqrt(a.std * a.std / a.n + b.std * b.std / b.n);
  d.ci95_low = d.value - half;
  d.ci95_high = d.value + half;
  return d;
}

double MissionSummary::rate(MissionOutcome outcome) const
{
  const auto found = outcomes.find(outcome);
  return runs > 0 && found != outcomes.end() ? static_cast<double>(found->second) / runs : 0.0;
}

std::string failureKey(const MissionResult& result)
{
  switch (result.outcome)
  {
    case MissionOutcome::Succeeded:
      return {};
    case MissionOutcome::Aborted:
    case MissionOutcome::InvalidInput:
    case MissionOutcome::Fault:
      return std::string(toString(result.outcome)) + ": " + result.reason;
    default:
      return std::string(toString(result.outcome)) + (result.where.empty() ? "" : " during " + result.where);
  }
}

const std::vector<std::string>& failurePhases()
{
  static const std::vector<std::string> phases = {"turn",    "hop",  "final_align", "lost_localization",
                                                  "timeout", "other"};
  return phases;
}

std::string failurePhase(const MissionResult& result)
{
  switch (result.outcome)
  {
    case MissionOutcome::Succeeded:
      return {};
    case MissionOutcome::LostLocalization:
      return "lost_localization";
    case MissionOutcome::Timeout:
      return "timeout";
    case MissionOutcome::Collision:
    case MissionOutcome::Aborted:
      switch (result.last_flight_phase)
      {
        case FollowerPhase::Turning:
          return "turn";
        case FollowerPhase::Hopping:
          return "hop";
        case FollowerPhase::FinalAlign:
          return "final_align";
        default:
          return "other";
      }
    default:
      return "other";
  }
}

MissionSummary summarizeMissions(const std::vector<MissionResult>& results, const std::vector<int>& planned_path)
{
  MissionSummary s;
  s.runs = static_cast<int>(results.size());
  for (MissionOutcome o :
       {MissionOutcome::Succeeded, MissionOutcome::Collision, MissionOutcome::Timeout, MissionOutcome::LostLocalization,
        MissionOutcome::Aborted, MissionOutcome::InvalidInput, MissionOutcome::Fault})
  {
    s.outcomes[o] = 0;
  }
  for (const std::string& phase : failurePhases())
  {
    s.failures_by_phase[phase] = 0;
  }
  int strict = 0;
  long reattachments = 0;
  long replans = 0;
  double offset_sq_m = 0.0, offset_sq_rad = 0.0, belief_sq_m = 0.0, belief_sq_rad = 0.0;
  std::vector<double> times, position_errors, heading_errors;
  for (const MissionResult& r : results)
  {
    ++s.outcomes[r.outcome];
    reattachments += r.reattachments;
    replans += static_cast<long>(r.replans.size());
    for (const MissionHopRecord& hop : r.hops)
    {
      ++s.hop_attempts;
      s.hops_within_margin += hop.within_margin;
      offset_sq_m += 0.5 * (hop.start_offset.x * hop.start_offset.x + hop.start_offset.y * hop.start_offset.y);
      offset_sq_rad += hop.start_offset.theta * hop.start_offset.theta;
      const Pose2D& e = hop.start_belief_error;
      belief_sq_m += 0.5 * (e.x * e.x + e.y * e.y);
      belief_sq_rad += e.theta * e.theta;
    }
    if (r.outcome == MissionOutcome::Succeeded)
    {
      times.push_back(r.time_s);
      position_errors.push_back(r.final_position_error_m);
      heading_errors.push_back(r.final_heading_error_rad);
      strict += r.strictSuccess(planned_path);
    }
    else
    {
      ++s.failures_by_reason[failureKey(r)];
      ++s.failures_by_phase[failurePhase(r)];
    }
  }
  s.success = proportion(s.outcomes[MissionOutcome::Succeeded], s.runs);
  s.strict_success = proportion(strict, s.runs);
  s.time_s = sampleStats(times);
  s.final_position_error_m = sampleStats(position_errors);
  s.final_heading_error_rad = sampleStats(heading_errors);
  s.mean_reattachments = s.runs > 0 ? static_cast<double>(reattachments) / s.runs : 0.0;
  s.mean_replans = s.runs > 0 ? static_cast<double>(replans) / s.runs : 0.0;
  if (s.hop_attempts > 0)
  {
    s.hop_start_offset_rms_m = std::sqrt(offset_sq_m / s.hop_attempts);
    s.hop_start_offset_rms_rad = std::sqrt(offset_sq_rad / s.hop_attempts);
    s.hop_start_belief_error_rms_m = std::sqrt(belief_sq_m / s.hop_attempts);
    s.hop_start_belief_error_rms_rad = std::sqrt(belief_sq_rad / s.hop_attempts);
  }
  return s;
}

std::vector<HopCalibration> calibrateHops(const std::vector<const MissionResult*>& results,
                                          const std::vector<HopEstimate>& estimates)
{
  std::unordered_map<std::uint64_t, const HopEstimate*> estimate_of;
  for (const HopEstimate& e : estimates)
  {
    estimate_of[hopKey(e.from, e.to)] = &e;
  }
  std::vector<HopCalibration> hops;
  std::unordered_map<std::uint64_t, std::size_t> index_of;
  std::vector<int> within;
  for (const MissionResult* r : results)
  {
    for (const MissionHopRecord& record : r->hops)
    {
      const std::uint64_t key = hopKey(record.from, record.to);
      auto [it, inserted] = index_of.emplace(key, hops.size());
      if (inserted)
      {
        HopCalibration c;
        c.from = record.from;
        c.to = record.to;
        const auto e = estimate_of.find(key);
        c.predicted = e != estimate_of.end() ? e->second->probability : std::nan("");
        c.predicted_ci95_low = e != estimate_of.end() ? e->second->ci95_low : std::nan("");
        c.predicted_ci95_high = e != estimate_of.end() ? e->second->ci95_high : std::nan("");
        hops.push_back(c);
        within.push_back(0);
      }
      ++hops[it->second].measured.n;
      within[it->second] += record.within_margin;
    }
  }
  for (std::size_t i = 0; i < hops.size(); ++i)
  {
    hops[i].measured = proportion(within[i], hops[i].measured.n);
    hops[i].prediction_inside = hops[i].measured.contains(hops[i].predicted);
  }
  return hops;
}

}  // namespace core
}  // namespace uav_mdp_nav
