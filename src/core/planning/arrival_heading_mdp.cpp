#include "uav_mdp_nav/core/planning/arrival_heading_mdp.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace uav_mdp_nav
{
namespace core
{
namespace
{
double hopHeading(const std::vector<PlanarPoint>& positions, int from, int to)
{
  return std::atan2(positions[to].y - positions[from].y, positions[to].x - positions[from].x);
}
}  // namespace

double turnTimeAt(const std::vector<PlanarPoint>& positions, int from, int via, int to, const TurnTimeTable& turns)
{
  return turns.seconds(hopHeading(positions, from, via), hopHeading(positions, via, to));
}

ArrivalHeadingGraph buildArrivalHeadingGraph(const TransitionGraph& graph, const std::vector<PlanarPoint>& positions,
                                             int start, double start_heading_rad, int goal, const TurnTimeTable& turns,
                                             const PhasePricing& pricing)
{
  graph.throwIfInvalid();
  const int n = graph.num_states;
  std::ostringstream error;
  if (static_cast<int>(positions.size()) != n)
  {
    error << "arrival-heading graph: " << positions.size() << " positions for " << n << " states";
  }
  else if (start < 0 || start >= n || goal < 0 || goal >= n)
  {
    error << "arrival-heading graph: start " << start << " or goal " << goal << " is not in [0, " << n << ")";
  }
  else if (start == goal)
  {
    error << "arrival-heading graph: start and goal are the same state " << start;
  }
  if (!error.str().empty())
  {
    throw std::invalid_argument(error.str());
  }

  // Derived ids: one per hop u -> s with s != goal, in adjacency order; then the start, the goal, and the
  // re-attachment states in roadmap-graph order.
  ArrivalHeadingGraph derived;
  std::vector<std::vector<int>> id_of_hop(n);
  std::vector<char> reattached(n, 0);
  for (int u = 0; u < n; ++u)
  {
    for (const TransitionEdge& edge : graph.out_edges[u])
    {
      id_of_hop[u].push_back(edge.to == goal ? -1 : static_cast<int>(derived.state.size()));
      if (edge.to != goal)
      {
        derived.state.push_back(edge.to);
        derived.arrived_from.push_back(u);
      }
      for (const MissOutcome& miss : edge.misses)
      {
        reattached[miss.state] = miss.probability > 0.0 ? 1 : reattached[miss.state];
      }
    }
  }
  derived.start = static_cast<int>(derived.state.size());
  derived.state.push_back(start);
  derived.arrived_from.push_back(-1);
  derived.goal = static_cast<int>(derived.state.size());
  derived.state.push_back(goal);
  derived.arrived_from.push_back(-1);
  std::vector<int> id_of_reattached(n, -1);
  for (int k = 0; k < n; ++k)
  {
    if (reattached[k])
    {
      id_of_reattached[k] = static_cast<int>(derived.state.size());
      derived.state.push_back(k);
      derived.arrived_from.push_back(ArrivalHeadingGraph::kReattached);
    }
  }

  auto turnSuccess = [&pricing](int from, int s, double turn_rad)
  { return pricing.turn_success ? pricing.turn_success(from, s, turn_rad) : 1.0; };
  auto alignSuccess = [&pricing, goal](int from, double turn_rad)
  { return pricing.final_align_success ? pricing.final_align_success(from, goal, turn_rad) : 1.0; };
  const double half_turn_s = turns.seconds(0.0, M_PI);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  derived.graph = TransitionGraph(static_cast<int>(derived.state.size()));
  for (int d = 0; d < static_cast<int>(derived.state.size()); ++d)
  {
    const int s = derived.state[d];
    const int u = derived.arrived_from[d];
    if (d == derived.goal)
    {
      continue;
    }
    if (s == goal)  // (g, heading unknown): the final alignment
    {
      derived.graph.addEdge(d, derived.goal, alignSuccess(-1, nan), half_turn_s);
      continue;
    }
    const bool unknown = u == ArrivalHeadingGraph::kReattached;
    const double arrival_heading = u < 0 ? start_heading_rad : hopHeading(positions, u, s);
    for (std::size_t k = 0; k < graph.out_edges[s].size(); ++k)
    {
      const TransitionEdge& edge = graph.out_edges[s][k];
      const double hop_heading = hopHeading(positions, s, edge.to);
      const double turn_rad = unknown ? nan : std::remainder(hop_heading - arrival_heading, 2.0 * M_PI);
      const double turn_p = turnSuccess(u >= 0 ? u : -1, s, turn_rad);
      double time_s = (unknown ? half_turn_s : turns.seconds(arrival_heading, hop_heading)) + edge.nominal_time_s;
      double p = turn_p * edge.success_probability;
      int to = id_of_hop[s][k];
      if (edge.to == goal)
      {
        const double goal_turn_rad = std::isnan(pricing.goal_heading_rad)
                                         ? 0.0
                                         : std::remainder(pricing.goal_heading_rad - hop_heading, 2.0 * M_PI);
        p *= alignSuccess(s, goal_turn_rad);
        time_s += turns.seconds(hop_heading, pricing.goal_heading_rad);  // 0 without a goal heading
        to = derived.goal;
      }
      std::vector<MissOutcome> misses;
      for (const MissOutcome& miss : edge.misses)
      {
        if (miss.probability > 0.0)
        {
          misses.push_back({id_of_reattached[miss.state], turn_p * miss.probability});
        }
      }
      derived.graph.addEdge(d, to, p, time_s, std::move(misses));
    }
  }
  return derived;
}

Policy inducedPolicy(const ArrivalHeadingGraph& derived, const Policy& next)
{
  Policy policy(derived.state.size(), -1);
  for (int d = 0; d < static_cast<int>(derived.state.size()); ++d)
  {
    const int s = derived.state[d];
    for (const TransitionEdge& edge : d == derived.goal ? std::vector<TransitionEdge>{} : derived.graph.out_edges[d])
    {
      const bool to_goal = edge.to == derived.goal;
      const bool is_next = to_goal ? next[s] == derived.state[derived.goal] || s == derived.state[derived.goal]
                                   : derived.state[edge.to] == next[s] && derived.arrived_from[edge.to] == s;
      if (next[s] >= 0 || s == derived.state[derived.goal])
      {
        policy[d] = is_next ? edge.to : policy[d];
      }
    }
  }
  return policy;
}

std::vector<int> arrivalHeadingRoute(const ArrivalHeadingGraph& derived, const Policy& policy)
{
  std::vector<int> route;
  std::vector<char> visited(*std::max_element(derived.state.begin(), derived.state.end()) + 1, 0);
  for (int d = derived.start; d >= 0 && d < static_cast<int>(policy.size()); d = policy[d])
  {
    const int s = derived.state[d];
    if (visited[s])
    {
      return {};
    }
    visited[s] = 1;
    route.push_back(s);
    if (d == derived.goal)
    {
      return route;
    }
  }
  return {};
}

}  // namespace core
}  // namespace uav_mdp_nav
