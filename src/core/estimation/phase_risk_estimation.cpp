#include "uav_mdp_nav/core/estimation/phase_risk_estimation.h"

#include <map>

namespace uav_mdp_nav
{
namespace core
{
std::vector<PhaseState> phaseStates(const std::vector<Hop>& hops)
{
  std::map<int, PhaseState> by_id;  // ordered: the same cells in every run
  for (const Hop& hop : hops)
  {
    PhaseState& from = by_id[hop.from];
    from.id = hop.from;
    from.x = hop.from_x;
    from.y = hop.from_y;
    from.headings_rad.push_back(hopStartPose(hop).theta);
    PhaseState& to = by_id[hop.to];
    to.id = hop.to;
    to.x = hop.to_x;
    to.y = hop.to_y;
  }
  std::vector<PhaseState> states;
  states.reserve(by_id.size());
  for (auto& [id, state] : by_id)
  {
    states.push_back(std::move(state));
  }
  return states;
}

int phaseSamples(const TransitionEstimatorParams& params)
{
  return params.supervision.phase_samples > 0 ? params.supervision.phase_samples : params.samples;
}

}  // namespace core
}  // namespace uav_mdp_nav
