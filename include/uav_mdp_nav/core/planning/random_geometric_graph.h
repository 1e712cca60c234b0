#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "uav_mdp_nav/core/planning/transition_graph.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace core
{
/// Settings of a synthetic roadmap for benchmarks and tests (no map, no Monte Carlo).
struct RandomGeometricGraphParams
{
  int num_states = 1000;
  double mean_out_degree = 10.0;  ///< expected hops per state: states closer than r are linked both ways
  double speed_mps = 0.4;         ///< nominal time = distance / speed + a turn in place
  double max_turn_time_s = 2.0;   ///< the turn in place adds uniform [0, max] s
  double max_risk_per_m = 0.5;    ///< p = exp(-risk * distance), risk uniform [0, max] per directed hop
  std::uint64_t seed = 1;
};

/// A random geometric graph with its state positions (unit density: side sqrt(N) m).
struct GeometricGraph
{
  TransitionGraph graph;
  std::vector<Eigen::Vector2d> positions;
};

/// Builds one; every hop's nominal time is >= distance / speed_mps, so distance / speed_mps is an admissible and
/// consistent A* heuristic.
GeometricGraph makeRandomGeometricGraph(const RandomGeometricGraphParams& params);

/// Its states as roadmap nodes 0..N-1 at their positions, and an edge per linked pair (for the Planner).
Roadmap roadmapOf(const GeometricGraph& graph);

}  // namespace core
}  // namespace uav_mdp_nav
