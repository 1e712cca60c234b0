#include "uav_mdp_nav/core/learning/hop_attempts.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

#include <boost/math/special_functions/beta.hpp>

#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
bool continuesAttempt(const StatusRecord& record, const HopAttempt& attempt, int reattachments)
{
  return (record.phase == StatusPhase::Hopping || record.phase == StatusPhase::Holding) &&
         record.current_state == attempt.from && record.next_state == attempt.to &&
         record.reattachments == reattachments;
}

/// Counts scaled to sum to `total` (largest remainder).
std::vector<int> scaleCounts(const std::vector<double>& counts, int total)
{
  double sum = 0.0;
  for (double c : counts)
  {
    sum += c;
  }
  std::vector<int> scaled(counts.size(), 0);
  std::vector<std::pair<double, std::size_t>> remainders;
  int assigned = 0;
  for (std::size_t i = 0; i < counts.size(); ++i)
  {
    const double exact = sum > 0.0 ? counts[i] * total / sum : 0.0;
    scaled[i] = static_cast<int>(std::floor(exact));
    assigned += scaled[i];
    remainders.push_back({exact - scaled[i], i});
  }
  std::sort(remainders.begin(), remainders.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t k = 0; assigned < total && k < remainders.size(); ++k, ++assigned)
  {
    ++scaled[remainders[k].second];
  }
  return scaled;
}
}  // namespace

std::vector<HopAttempt> extractHopAttempts(const std::vector<StatusRecord>& records, HopAttemptCounts* counts)
{
  HopAttemptCounts tally;
  std::vector<HopAttempt> attempts;
  std::size_t i = 0;
  while (i < records.size())
  {
    const StatusRecord& start = records[i];
    if (start.phase != StatusPhase::Hopping || start.current_state < 0 || start.next_state < 0)
    {
      ++i;
      continue;
    }
    HopAttempt attempt;
    attempt.from = start.current_state;
    attempt.to = start.next_state;
    attempt.start_s = start.time_s;
    std::size_t j = i + 1;
    while (j < records.size() && continuesAttempt(records[j], attempt, start.reattachments))
    {
      ++j;
    }
    if (j == records.size())
    {
      ++tally.unfinished;
      break;
    }
    const StatusRecord& end = records[j];
    if (end.phase == StatusPhase::Canceled)
    {
      ++tally.canceled;
    }
    else
    {
      attempt.end_s = end.time_s;
      attempt.ended_at_state = end.current_state;
      attempt.succeeded = end.current_state == attempt.to && end.reattachments == start.reattachments &&
                          end.phase != StatusPhase::Aborted;
      attempts.push_back(attempt);
      ++tally.completed;
    }
    i = j;
  }
  if (counts != nullptr)
  {
    *counts = tally;
  }
  return attempts;
}

std::vector<HopTally> tallyHopAttempts(const std::vector<HopAttempt>& attempts)
{
  std::map<std::pair<int, int>, HopTally> by_hop;
  for (const HopAttempt& a : attempts)
  {
    HopTally& t = by_hop[{a.from, a.to}];
    t.from = a.from;
    t.to = a.to;
    (a.succeeded ? t.successes : t.failures) += 1;
  }
  std::vector<HopTally> tallies;
  for (const auto& entry : by_hop)
  {
    tallies.push_back(entry.second);
  }
  return tallies;
}

std::string checkAttemptsOnRoadmap(const std::vector<HopAttempt>& attempts, const Roadmap& roadmap)
{
  for (const HopAttempt& a : attempts)
  {
    if (!roadmap.hasNode(a.from) || !roadmap.hasNode(a.to) || !roadmap.hasEdge(a.from, a.to))
    {
      return "hop " + std::to_string(a.from) + " -> " + std::to_string(a.to) +
             " flown at t = " + std::to_string(a.start_s) + " s is not an edge of the roadmap (" +
             std::to_string(roadmap.nodeCount()) + " states)";
    }
  }
  return "";
}

std::string roadmapMismatch(const Roadmap& expected, const Roadmap& recorded, double tolerance_m)
{
  if (expected.nodeCount() != recorded.nodeCount() || expected.edgeCount() != recorded.edgeCount())
  {
    return std::to_string(recorded.nodeCount()) + " states and " + std::to_string(recorded.edgeCount()) +
           " edges, the roadmap has " + std::to_string(expected.nodeCount()) + " and " +
           std::to_string(expected.edgeCount());
  }
  for (const RoadmapNode& n : expected.nodes())
  {
    if (!recorded.hasNode(n.id))
    {
      return "no state " + std::to_string(n.id);
    }
    const RoadmapNode& r = recorded.node(n.id);
    if (std::hypot(r.x - n.x, r.y - n.y) > tolerance_m)
    {
      return "state " + std::to_string(n.id) + " at (" + std::to_string(r.x) + ", " + std::to_string(r.y) +
             "), the roadmap has it at (" + std::to_string(n.x) + ", " + std::to_string(n.y) + ")";
    }
  }
  for (const RoadmapEdge& e : expected.edges())
  {
    if (!recorded.hasEdge(e.from, e.to))
    {
      return "no edge " + std::to_string(e.from) + " - " + std::to_string(e.to);
    }
  }
  return "";
}

BetaPosterior betaPosterior(double prior_probability, double prior_sample_size, int successes, int attempts)
{
  const double n0 = std::max(prior_sample_size, 1.0);
  const double p0 = std::clamp(prior_probability, 0.5 / n0, 1.0 - 0.5 / n0);
  BetaPosterior posterior;
  posterior.alpha = n0 * p0 + successes;
  posterior.beta = n0 * (1.0 - p0) + (attempts - successes);
  posterior.mean = posterior.alpha / (posterior.alpha + posterior.beta);
  posterior.ci95_low = boost::math::ibeta_inv(posterior.alpha, posterior.beta, 0.025);
  posterior.ci95_high = boost::math::ibeta_inv(posterior.alpha, posterior.beta, 0.975);
  return posterior;
}

std::vector<HopEstimate> posteriorEstimates(const std::vector<HopEstimate>& prior, const std::vector<HopTally>& flown,
                                            int prior_sample_size)
{
  if (prior_sample_size < 1)
  {
    throw std::invalid_argument("prior sample size must be >= 1, got " + std::to_string(prior_sample_size));
  }
  std::vector<HopEstimate> estimates = prior;
  for (const HopTally& t : flown)
  {
    auto it = std::find_if(estimates.begin(), estimates.end(),
                           [&t](const HopEstimate& e) { return e.from == t.from && e.to == t.to; });
    if (it == estimates.end())
    {
      throw std::invalid_argument("hop " + std::to_string(t.from) + " -> " + std::to_string(t.to) +
                                  " was flown but the prior transitions have no estimate for it");
    }
    HopEstimate& e = *it;
    const int attempts = t.successes + t.failures;
    const BetaPosterior posterior = betaPosterior(e.probability, prior_sample_size, t.successes, attempts);
    const std::vector<double> kinds =
        e.samples > 0 ? std::vector<double>{double(e.successes), double(e.collisions), double(e.misses),
                                            double(e.lost_localization), double(e.timeouts)}
                      : std::vector<double>{e.probability, 0.0, 1.0 - e.probability, 0.0, 0.0};
    const std::vector<int> scaled = scaleCounts(kinds, prior_sample_size);
    const double scale = e.samples > 0 ? double(prior_sample_size) / e.samples : 0.0;
    for (ReattachCount& r : e.reattached)
    {
      r.count = static_cast<int>(std::floor(r.count * scale));
    }
    e.successes = scaled[0] + t.successes;
    e.collisions = scaled[1];
    e.misses = scaled[2] + t.failures;
    e.lost_localization = scaled[3];
    e.timeouts = scaled[4];
    e.samples = prior_sample_size + attempts;
    e.probability = posterior.mean;
    e.ci95_low = posterior.ci95_low;
    e.ci95_high = posterior.ci95_high;
  }
  return estimates;
}

void savePosteriorTransitions(const std::string& path, const Roadmap& roadmap,
                              const std::vector<HopEstimate>& estimates, const PhaseRisks& phase_risks,
                              const std::vector<std::string>& provenance)
{
  saveRoadmapWithTransitions(path, roadmap, estimates, phase_risks);
  std::ofstream file(path, std::ios::app);
  for (const std::string& line : provenance)
  {
    file << "# " << line << "\n";
  }
  if (!file)
  {
    throw RoadmapError("roadmap '" + path + "': cannot be written");
  }
}

}  // namespace core
}  // namespace uav_mdp_nav
