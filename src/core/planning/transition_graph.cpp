#include "uav_mdp_nav/core/planning/transition_graph.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace uav_mdp_nav
{
namespace core
{
void TransitionGraph::addEdge(int from, int to, double success_probability, double nominal_time_s,
                              std::vector<MissOutcome> misses)
{
  if (from < 0 || from >= num_states || from >= static_cast<int>(out_edges.size()))
  {
    std::ostringstream error;
    error << "edge (" << from << " -> " << to << "): 'from' state " << from << " is not in [0, " << num_states << ")";
    throw std::invalid_argument(error.str());
  }
  out_edges[from].push_back({to, success_probability, nominal_time_s, std::move(misses)});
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
  // last_source[t] = the last state seen with a hop to t: finds duplicates in O(edges), no hashing (planners
  // validate on every call).
  std::vector<int> last_source(num_states, -1);
  for (int from = 0; from < num_states; ++from)
  {
    for (const TransitionEdge& edge : out_edges[from])
    {
      auto edgeError = [&]() -> std::ostringstream&
      {
        error << "edge (" << from << " -> " << edge.to << "): ";
        return error;
      };
      if (edge.to < 0 || edge.to >= num_states)
      {
        edgeError() << "'to' state " << edge.to << " is not in [0, " << num_states << ")";
        return error.str();
      }
      if (edge.to == from)
      {
        edgeError() << "self-loop (a hop must go to a neighbour)";
        return error.str();
      }
      if (last_source[edge.to] == from)
      {
        edgeError() << "duplicate hop (each neighbour is one action)";
        return error.str();
      }
      last_source[edge.to] = from;
      // Written so that NaN fails too.
      if (!(edge.success_probability >= 0.0 && edge.success_probability <= 1.0))
      {
        edgeError() << "'success_probability' must be in [0, 1], got " << edge.success_probability;
        return error.str();
      }
      if (!(std::isfinite(edge.nominal_time_s) && edge.nominal_time_s > 0.0))
      {
        edgeError() << "'nominal_time_s' must be finite and > 0, got " << edge.nominal_time_s;
        return error.str();
      }
      for (const MissOutcome& miss : edge.misses)
      {
        if (miss.state < 0 || miss.state >= num_states)
        {
          edgeError() << "miss 'state' " << miss.state << " is not in [0, " << num_states << ")";
          return error.str();
        }
        if (!(miss.probability >= 0.0 && miss.probability <= 1.0))
        {
          edgeError() << "miss 'probability' must be in [0, 1], got " << miss.probability;
          return error.str();
        }
      }
      if (!(edge.continueProbability() <= 1.0 + 1e-12))
      {
        edgeError() << "success and miss probabilities sum to " << edge.continueProbability() << " > 1";
        return error.str();
      }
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

}  // namespace core
}  // namespace uav_mdp_nav
