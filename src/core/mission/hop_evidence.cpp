#include "uav_mdp_nav/core/mission/hop_evidence.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace uav_mdp_nav
{
namespace core
{
double betaPosteriorMean(double prior_p, double prior_strength, int successes, int failures)
{
  const double p = std::clamp(prior_p, 0.0, 1.0);
  const double n = prior_strength + successes + failures;
  if (!(n > 0.0))
  {
    return p;
  }
  return (p * prior_strength + successes) / n;
}

void HopEvidence::record(int from, int to, double prior_p, bool arrived)
{
  const std::uint64_t key = hopKey(from, to);
  auto [found, inserted] = hops_.try_emplace(key);
  HopAttempts& hop = found->second;
  if (inserted)
  {
    hop.from = from;
    hop.to = to;
    hop.prior_p = prior_p;
    order_.push_back(key);
  }
  ++(arrived ? hop.successes : hop.failures);
}

const HopAttempts* HopEvidence::attempts(int from, int to) const
{
  const auto found = hops_.find(hopKey(from, to));
  return found == hops_.end() ? nullptr : &found->second;
}

std::vector<HopOverride> HopEvidence::overrides(double prior_strength) const
{
  std::vector<HopOverride> result;
  for (std::uint64_t key : order_)
  {
    const HopAttempts& hop = hops_.at(key);
    if (hop.failures > 0)
    {
      result.push_back({hop.from, hop.to, betaPosteriorMean(hop.prior_p, prior_strength, hop.successes, hop.failures)});
    }
  }
  return result;
}

void HopEvidence::clear()
{
  hops_.clear();
  order_.clear();
}

std::string describeHopEvidence(const HopAttempts& attempts, double prior_strength)
{
  std::ostringstream text;
  text << std::fixed << std::setprecision(2) << "hop " << attempts.from << "->" << attempts.to << " failed "
       << attempts.failures << " of " << attempts.successes + attempts.failures << ": p " << attempts.prior_p << " -> "
       << betaPosteriorMean(attempts.prior_p, prior_strength, attempts.successes, attempts.failures);
  return text.str();
}

}  // namespace core
}  // namespace uav_mdp_nav
