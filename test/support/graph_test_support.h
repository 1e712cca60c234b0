// Shared by the MDP and A* tests: random small graphs, simple-path enumeration (the brute-force oracle), and an
// exception-message check.
#pragma once

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/planning/transition_graph.h"

namespace uav_mdp_nav
{
namespace test
{
using namespace uav_mdp_nav::core;

/// A hop estimate with probability p (rounded to `samples` rollouts) and its nominal (= mean) time.
inline HopEstimate hopEstimate(int from, int to, double p, double nominal_time_s, int samples)
{
  HopEstimate e;
  e.from = from;
  e.to = to;
  e.samples = samples;
  e.successes = static_cast<int>(std::lround(p * samples));
  e.probability = static_cast<double>(e.successes) / samples;
  e.nominal_time_s = nominal_time_s;
  e.mean_time_s = nominal_time_s;
  return e;
}

/// A random small graph: 4-8 states, each ordered pair linked with probability 0.45; p is 0 or 1 a fifth of the
/// time each, otherwise uniform; times uniform in [0.5, 10] s.
inline TransitionGraph randomSmallGraph(RandomSource& rng)
{
  const int n = 4 + static_cast<int>(rng.uniform01() * 5.0);
  TransitionGraph graph(n);
  for (int from = 0; from < n; ++from)
  {
    for (int to = 0; to < n; ++to)
    {
      if (from == to || rng.uniform01() > 0.45)
      {
        continue;
      }
      const double kind = rng.uniform01();
      const double p = kind < 0.2 ? 0.0 : (kind < 0.4 ? 1.0 : rng.uniform01());
      graph.addEdge(from, to, p, 0.5 + 9.5 * rng.uniform01());
    }
  }
  return graph;
}

/// Calls `visit(hops)` for every simple path start -> goal (start != goal), hops in flight order.
inline void forEachSimplePath(const TransitionGraph& graph, int start, int goal,
                              const std::function<void(const std::vector<const TransitionEdge*>&)>& visit)
{
  std::vector<char> on_path(graph.num_states, 0);
  std::vector<const TransitionEdge*> hops;
  std::function<void(int)> extend = [&](int state)
  {
    if (state == goal)
    {
      visit(hops);
      return;
    }
    on_path[state] = 1;
    for (const TransitionEdge& edge : graph.out_edges[state])
    {
      if (!on_path[edge.to])
      {
        hops.push_back(&edge);
        extend(edge.to);
        hops.pop_back();
      }
    }
    on_path[state] = 0;
  };
  extend(start);
}

/// Expects `action` to throw std::invalid_argument whose message contains `fragment`.
inline void expectInvalidArgument(const std::function<void()>& action, const std::string& fragment)
{
  try
  {
    action();
    ADD_FAILURE() << "no exception; expected one naming '" << fragment << "'";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

}  // namespace test
}  // namespace uav_mdp_nav
