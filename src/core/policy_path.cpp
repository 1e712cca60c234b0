#include "uav_mdp_nav/core/policy_path.h"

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

}  // namespace core
}  // namespace uav_mdp_nav
