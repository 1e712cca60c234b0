#include "uav_mdp_nav/core/planning/policy_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace uav_mdp_nav
{
namespace core
{
namespace
{
const TransitionEdge& requireEdge(const TransitionGraph& graph, int from, int to)
{
  const TransitionEdge* edge = graph.findEdge(from, to);
  if (edge == nullptr)
  {
    std::ostringstream error;
    error << "path hop (" << from << " -> " << to << ") is not an edge of the graph";
    throw std::invalid_argument(error.str());
  }
  return *edge;
}
}  // namespace

const char* toString(PathEnd end)
{
  switch (end)
  {
    case PathEnd::ReachedGoal:
      return "reached_goal";
    case PathEnd::NoAction:
      return "no_action";
    case PathEnd::RepeatedState:
      return "repeated_state";
  }
  return "unknown";
}

PolicyPath followPolicy(const Policy& policy, int start, int goal)
{
  const int n = static_cast<int>(policy.size());
  if (start < 0 || start >= n)
  {
    std::ostringstream error;
    error << "path 'start' state " << start << " is not in [0, " << n << ")";
    throw std::invalid_argument(error.str());
  }
  if (goal < 0 || goal >= n)
  {
    std::ostringstream error;
    error << "path 'goal' state " << goal << " is not in [0, " << n << ")";
    throw std::invalid_argument(error.str());
  }
  PolicyPath path;
  std::vector<char> visited(n, 0);
  int state = start;
  while (true)
  {
    path.states.push_back(state);
    visited[state] = 1;
    if (state == goal)
    {
      path.end = PathEnd::ReachedGoal;
      return path;
    }
    const int next = policy[state];
    if (next < 0 || next >= n)
    {
      path.end = PathEnd::NoAction;
      return path;
    }
    if (visited[next])
    {
      path.end = PathEnd::RepeatedState;
      return path;
    }
    state = next;
  }
}

double pathSuccessProbability(const TransitionGraph& graph, const std::vector<int>& path)
{
  double probability = 1.0;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    probability *= requireEdge(graph, path[k - 1], path[k]).success_probability;
  }
  return probability;
}

double pathNominalTime(const TransitionGraph& graph, const std::vector<int>& path)
{
  double time_s = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    time_s += requireEdge(graph, path[k - 1], path[k]).nominal_time_s;
  }
  return time_s;
}

double pathExpectedValue(const MdpModel& model, const std::vector<int>& path)
{
  double value = 0.0;
  double reach_probability = 1.0;  // P(the first k hops succeed)
  double discount = 1.0;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    const int index = model.actionIndex(path[k - 1], path[k]);
    if (index < 0)
    {
      std::ostringstream error;
      error << "path hop (" << path[k - 1] << " -> " << path[k] << ") is not an action of the MDP";
      throw std::invalid_argument(error.str());
    }
    const MdpModel::Action& action = model.actions(path[k - 1])[index];
    reach_probability *= action.success_probability;
    value += discount * reach_probability * action.success_reward;
    discount *= model.params().discount;
  }
  return value;
}

double pathExpectedSuccessfulTime(const TransitionGraph& graph, const std::vector<int>& path)
{
  double time_s = 0.0;
  double reach_probability = 1.0;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    const TransitionEdge& edge = requireEdge(graph, path[k - 1], path[k]);
    reach_probability *= edge.success_probability;
    time_s += reach_probability * edge.nominal_time_s;
  }
  return time_s;
}

PolicyOutcomes policyOutcomes(const TransitionGraph& graph, const Policy& policy, int goal,
                              const TurnTimeFn& turn_time_s)
{
  const int n = graph.num_states;
  if (static_cast<int>(policy.size()) != n)
  {
    std::ostringstream error;
    error << "policy outcomes: the policy has " << policy.size() << " states, the graph " << n;
    throw std::invalid_argument(error.str());
  }
  if (goal < 0 || goal >= n)
  {
    std::ostringstream error;
    error << "policy outcomes: 'goal' state " << goal << " is not in [0, " << n << ")";
    throw std::invalid_argument(error.str());
  }
  constexpr double kNever = std::numeric_limits<double>::infinity();
  // The policy's hop per state (nullptr: no action) and the turn flown at its target before the next hop.
  std::vector<const TransitionEdge*> hop(n, nullptr);
  std::vector<double> turn_after(n, 0.0);
  std::vector<std::vector<int>> predecessors(n);
  for (int s = 0; s < n; ++s)
  {
    const int to = policy[s];
    if (s == goal || to < 0 || to >= n)
    {
      continue;
    }
    hop[s] = &requireEdge(graph, s, to);
    predecessors[to].push_back(s);
    if (turn_time_s && to != goal && policy[to] >= 0)
    {
      turn_after[s] = turn_time_s(s, to, policy[to]);  // facing policy[to] at `to` before its hop
    }
  }
  // Successors first (back from the goal along the policy's hops), the rest after: without misses one sweep is
  // exact and the second confirms it; misses that lead back take more.
  std::vector<int> order{goal};
  std::vector<char> placed(n, 0);
  placed[goal] = 1;
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    for (int from : predecessors[order[k]])
    {
      if (!placed[from])
      {
        placed[from] = 1;
        order.push_back(from);
      }
    }
  }
  for (int s = 0; s < n; ++s)
  {
    if (!placed[s])
    {
      order.push_back(s);
    }
  }

  PolicyOutcomes out;
  out.success_probability.assign(n, 0.0);
  out.time_to_goal_s.assign(n, kNever);
  out.success_probability[goal] = 1.0;
  out.time_to_goal_s[goal] = 0.0;
  constexpr double kTolerance = 1e-13;
  constexpr int kMaxSweeps = 100000;
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep)
  {
    double largest_change = 0.0;
    for (int s : order)
    {
      const TransitionEdge* edge = hop[s];
      if (edge == nullptr)
      {
        continue;
      }
      // P(s) = p P(s') + sum p_m P(m); E[T | success] weighs each outcome's time by its share of P(s).
      double p = edge->success_probability * out.success_probability[edge->to];
      for (const MissOutcome& miss : edge->misses)
      {
        p += miss.probability * out.success_probability[miss.state];
      }
      double t = kNever;
      if (p > 0.0)
      {
        const double arrive_share = edge->success_probability * out.success_probability[edge->to] / p;
        t = arrive_share > 0.0 ? arrive_share * ((out.time_to_goal_s[edge->to] + edge->nominal_time_s) + turn_after[s])
                               : 0.0;
        for (const MissOutcome& miss : edge->misses)
        {
          const double share = miss.probability * out.success_probability[miss.state] / p;
          t += share > 0.0 ? share * (out.time_to_goal_s[miss.state] + edge->nominal_time_s) : 0.0;
        }
      }
      largest_change = std::max(largest_change, std::abs(p - out.success_probability[s]));
      if (std::isfinite(t) && std::isfinite(out.time_to_goal_s[s]))
      {
        largest_change = std::max(largest_change, std::abs(t - out.time_to_goal_s[s]) / (1.0 + std::abs(t)));
      }
      else if (std::isfinite(t) != std::isfinite(out.time_to_goal_s[s]))
      {
        largest_change = std::max(largest_change, 1.0);
      }
      out.success_probability[s] = p;
      out.time_to_goal_s[s] = t;
    }
    if (largest_change <= kTolerance)
    {
      break;
    }
  }
  return out;
}

}  // namespace core
}  // namespace uav_mdp_nav
