#include "uav_mdp_nav/core/transition_graph.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace uav_mdp_nav
{
void TransitionGraph::addEdge(int from, int to, double success_probability, double nominal_time_s)
{
  if (from < 0 || from >= num_states || from >= static_cast<int>(out_edges.size()))
  {
    std::ostringstream error;
    error << "edge (" << from << " -> " << to << "): 'from' state " << from << " is not in [0, " << num_states << ")";
    throw std::invalid_argument(error.str());
  }
  out_edges[from].push_back({to, success_probability, nominal_time_s});
}

std::string TransitionGraph::validate() const
{
  std::ostringstream error;
  if (num_states < 0)
  {
    error << "transition graph 'num_states' must be >= 0, got " << num_states;
    return error.str();
  }
  if (static_cast<int>(out_edges.size()) != num_states)
  {
    error << "transition graph has " << out_edges.size() << " adjacency lists for 'num_states' = " << num_states;
    return error.str();
  }
  std::unordered_set<int> targets;
  for (int from = 0; from < num_states; ++from)
  {
    targets.clear();
    for (const TransitionEdge& edge : out_edges[from])
    {
      error << "edge (" << from << " -> " << edge.to << "): ";
      if (edge.to < 0 || edge.to >= num_states)
      {
        error << "'to' state " << edge.to << " is not in [0, " << num_states << ")";
        return error.str();
      }
      if (edge.to == from)
      {
        error << "self-loop (a hop must go to a neighbour)";
        return error.str();
      }
      if (!targets.insert(edge.to).second)
      {
        error << "duplicate hop (each neighbour is one action)";
        return error.str();
      }
      // Written so that NaN fails too.
      if (!(edge.success_probability >= 0.0 && edge.success_probability <= 1.0))
      {
        error << "'success_probability' must be in [0, 1], got " << edge.success_probability;
        return error.str();
      }
      if (!(std::isfinite(edge.nominal_time_s) && edge.nominal_time_s > 0.0))
      {
        error << "'nominal_time_s' must be finite and > 0, got " << edge.nominal_time_s;
        return error.str();
      }
      error.str("");
    }
  }
  return "";
}

void TransitionGraph::throwIfInvalid() const
{
  const std::string error = validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
}

double TransitionGraph::maxNominalTime() const
{
  double max_time_s = 0.0;
  for (const auto& edges : out_edges)
  {
    for (const TransitionEdge& edge : edges)
    {
      max_time_s = std::max(max_time_s, edge.nominal_time_s);
    }
  }
  return max_time_s;
}

int TransitionGraph::numEdges() const
{
  int count = 0;
  for (const auto& edges : out_edges)
  {
    count += static_cast<int>(edges.size());
  }
  return count;
}

const TransitionEdge* TransitionGraph::findEdge(int from, int to) const
{
  if (from < 0 || from >= static_cast<int>(out_edges.size()))
  {
    return nullptr;
  }
  for (const TransitionEdge& edge : out_edges[from])
  {
    if (edge.to == to)
    {
      return &edge;
    }
  }
  return nullptr;
}

}  // namespace uav_mdp_nav
