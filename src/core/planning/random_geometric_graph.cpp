#include "uav_mdp_nav/core/planning/random_geometric_graph.h"

#include <algorithm>
#include <cmath>

#include "uav_mdp_nav/core/common/random.h"

namespace uav_mdp_nav
{
namespace core
{
GeometricGraph makeRandomGeometricGraph(const RandomGeometricGraphParams& params)
{
  const int n = params.num_states;
  const double side_m = std::sqrt(static_cast<double>(n));
  const double radius_m = std::sqrt(params.mean_out_degree / M_PI);  // unit density: pi r^2 neighbours
  RandomSource rng(params.seed);

  GeometricGraph result;
  result.graph = TransitionGraph(n);
  result.positions.resize(n);
  for (auto& position : result.positions)
  {
    position = {side_m * rng.uniform01(), side_m * rng.uniform01()};
  }

  // Buckets of side r: neighbours lie in the 3x3 block around a state's bucket.
  const int cells = std::max(1, static_cast<int>(side_m / radius_m));
  const double cell_m = side_m / cells;
  auto cellOf = [&](double coordinate) { return std::min(cells - 1, static_cast<int>(coordinate / cell_m)); };
  std::vector<std::vector<int>> buckets(cells * cells);
  for (int state = 0; state < n; ++state)
  {
    buckets[cellOf(result.positions[state].y()) * cells + cellOf(result.positions[state].x())].push_back(state);
  }
  for (int state = 0; state < n; ++state)
  {
    const int cx = cellOf(result.positions[state].x());
    const int cy = cellOf(result.positions[state].y());
    for (int y = std::max(0, cy - 1); y <= std::min(cells - 1, cy + 1); ++y)
    {
      for (int x = std::max(0, cx - 1); x <= std::min(cells - 1, cx + 1); ++x)
      {
        for (int other : buckets[y * cells + x])
        {
          const double distance_m = (result.positions[other] - result.positions[state]).norm();
          if (other == state || distance_m >= radius_m)
          {
            continue;
          }
          const double risk_per_m = params.max_risk_per_m * rng.uniform01();
          const double time_s = distance_m / params.speed_mps + params.max_turn_time_s * rng.uniform01();
          result.graph.addEdge(state, other, std::exp(-risk_per_m * distance_m), time_s);
        }
      }
    }
  }
  return result;
}

Roadmap roadmapOf(const GeometricGraph& graph)
{
  Roadmap roadmap;
  for (int s = 0; s < graph.graph.num_states; ++s)
  {
    roadmap.addNode(s, graph.positions[s].x(), graph.positions[s].y());
  }
  for (int s = 0; s < graph.graph.num_states; ++s)
  {
    for (const TransitionEdge& edge : graph.graph.out_edges[s])
    {
      if (s < edge.to)
      {
        roadmap.addEdge(s, edge.to);
      }
    }
  }
  return roadmap;
}

}  // namespace core
}  // namespace uav_mdp_nav
