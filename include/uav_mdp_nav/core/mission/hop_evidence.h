#pragma once

// What the flights of one mission say about its hops: per directed hop the attempts flown (arrived or failed), and
// the Beta posterior of the hop's success probability with the Monte Carlo estimate as prior
// (docs/mission_supervisor.md, "Re-planning"). The supervisor's overrides for the planner's re-solve.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "uav_mdp_nav/core/roadmap/hop.h"

namespace uav_mdp_nav
{
namespace core
{
/// The posterior mean of a hop's success probability: prior Beta(alpha, beta) with alpha = prior_p * prior_strength,
/// beta = (1 - prior_p) * prior_strength (prior_strength: the estimate's worth in flown attempts, an equivalent
/// sample size), and the flown attempts as Bernoulli evidence: (alpha + successes) / (prior_strength + successes +
/// failures). prior_p is clamped to [0, 1]; prior_strength 0 with no attempt gives prior_p.
double betaPosteriorMean(double prior_p, double prior_strength, int successes, int failures);

/// The flown attempts of one directed hop, and the estimate they are weighed against.
struct HopAttempts
{
  int from = -1;
  int to = -1;
  double prior_p = 0.0;  ///< the estimate's probability when the hop was first flown
  int successes = 0;
  int failures = 0;
};

class HopEvidence
{
public:
  /// Records one attempt of from -> to; prior_p is kept from the hop's first attempt (a re-solved plan carries the
  /// overridden probability, not the estimate).
  void record(int from, int to, double prior_p, bool arrived);
  /// The attempts of from -> to (null: never flown).
  const HopAttempts* attempts(int from, int to) const;
  /// The posterior mean of every hop with a failure, in the order first flown (the hops flown without a failure
  /// keep their estimate).
  std::vector<HopOverride> overrides(double prior_strength) const;
  void clear();

private:
  std::unordered_map<std::uint64_t, HopAttempts> hops_;
  std::vector<std::uint64_t> order_;
};

/// "hop 12->15 failed 2 of 2: p 0.93 -> 0.66", the posterior at prior_strength.
std::string describeHopEvidence(const HopAttempts& attempts, double prior_strength);

}  // namespace core
}  // namespace uav_mdp_nav
