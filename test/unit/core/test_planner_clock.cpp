// A*, R1 and R2 on one clock (hops, turns in place, the final alignment) with every outcome priced, on 200+
// random roadmaps (random_geometric_graph.h): R2 answers every reachable start, and its predicted success and
// expected time lie between A*'s and R1's (proven for deterministic routes, docs/mdp.md; with misses the share
// where it holds is measured and asserted to stay high).
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_support.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/planning/random_geometric_graph.h"

namespace
{
using namespace uav_mdp_nav::core;

/// A random geometric graph as a roadmap with hop estimates of 1000 rollouts, the turn risk growing with the
/// turn's size at every state, a final-alignment risk at every state, and (with `miss_share` > 0) that share of
/// the hops missing 10 % of the rollouts into a state next to the hop's start.
struct RandomWorld
{
  Roadmap roadmap;
  std::vector<HopEstimate> estimates;
  PhaseRisks risks;

  RandomWorld(std::uint64_t seed, double miss_share) : RandomWorld(randomGraph(seed), seed, miss_share) {}

  static GeometricGraph randomGraph(std::uint64_t seed)
  {
    RandomGeometricGraphParams params;
    params.num_states = 30;
    params.mean_out_degree = 5.0;
    params.max_risk_per_m = 0.3;
    params.seed = seed;
    return makeRandomGeometricGraph(params);
  }

  RandomWorld(const GeometricGraph& random, std::uint64_t seed, double miss_share) : roadmap(roadmapOf(random))
  {
    std::mt19937_64 rng(seed * 7919 + 3);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    constexpr int kSamples = 1000;
    for (int s = 0; s < random.graph.num_states; ++s)
    {
      for (const TransitionEdge& edge : random.graph.out_edges[s])
      {
        HopEstimate estimate =
            uav_mdp_nav::test::hopEstimate(s, edge.to, edge.success_probability, edge.nominal_time_s, kSamples);
        if (unit(rng) < miss_share && estimate.successes >= 100)
        {
          const int near =
              random.graph.out_edges[s][static_cast<std::size_t>(unit(rng) * random.graph.out_edges[s].size())].to;
          estimate.successes -= 100;
          estimate.misses = 100;
          estimate.probability = static_cast<double>(estimate.successes) / kSamples;
          estimate.reattached.push_back({near == edge.to ? s : near, 100});
        }
        estimates.push_back(estimate);
      }
    }
    risks.turn = PhaseRiskTable(6);
    risks.final_align = PhaseRiskTable(6);
    for (int s = 0; s < random.graph.num_states; ++s)
    {
      const double risk_per_bin = 0.03 * unit(rng);  // up to 15 % of the half turns fail at the worst state
      for (int bin = 0; bin < 6; ++bin)
      {
        PhaseRiskCell cell;
        cell.samples = 200;
        cell.successes = static_cast<int>(std::lround(200 * (1.0 - risk_per_bin * bin)));
        cell.collisions = cell.samples - cell.successes;
        risks.turn.set(s, bin, cell);
        cell.successes = static_cast<int>(std::lround(200 * (1.0 - 0.05 * unit(rng))));
        cell.collisions = cell.samples - cell.successes;
        risks.final_align.set(s, bin, cell);
      }
    }
  }
};

struct Ordering
{
  int starts = 0;
  int success_between = 0;
  int time_between = 0;
  /// Starts where a derived optimum revisits a roadmap state, so a per-state policy cannot fly it and the planner
  /// flies the roadmap-level policy (its message says so): outside the proof's premise, counted apart.
  int revisiting = 0;

  void add(const Ordering& other)
  {
    starts += other.starts;
    success_between += other.success_between;
    time_between += other.time_between;
    revisiting += other.revisiting;
  }
};

/// Plans every reachable start to goal 0 with all three; R2 must answer each. Counts where R2's predicted success
/// and expected time lie between A*'s and R1's.
Ordering checkOrdering(const RandomWorld& world, double start_heading_rad)
{
  Ordering ordering;
  const Planner planner(world.roadmap, world.estimates, PlannerParams{}, world.risks);
  const int goal = 0;
  for (int start = 1; start < static_cast<int>(world.roadmap.nodeCount()); ++start)
  {
    PlanResult astar;
    try
    {
      astar = planner.plan(start, goal, PlanningAlgorithm::Astar, start_heading_rad);
    }
    catch (const PlanningError&)
    {
      continue;  // not connected
    }
    bool reachable = true;
    PlanResult r1;
    try
    {
      r1 = planner.plan(start, goal, PlanningAlgorithm::MdpR1, start_heading_rad);
    }
    catch (const PlanningError&)
    {
      reachable = false;  // only hops with p = 0 lead there
    }
    if (!reachable)
    {
      continue;
    }
    const PlanResult r2 = planner.plan(start, goal, PlanningAlgorithm::MdpR2, start_heading_rad);
    EXPECT_TRUE(r2.worth_flying) << start << ": " << r2.message;
    EXPECT_GT(r2.value_at_start, 0.0) << start;
    EXPECT_GT(r2.predicted_success_probability, 0.0) << start;
    EXPECT_FALSE(r2.path.empty()) << start;
    if (r2.path.empty())
    {
      continue;
    }
    EXPECT_EQ(r2.path.front(), start);
    EXPECT_EQ(r2.path.back(), goal);
    if (!astar.message.empty() || !r1.message.empty() || !r2.message.empty())
    {
      ++ordering.revisiting;
      continue;
    }
    ++ordering.starts;
    constexpr double kTolerance = 1e-9;
    ordering.success_between +=
        r2.predicted_success_probability >= astar.predicted_success_probability - kTolerance &&
                r2.predicted_success_probability <= r1.predicted_success_probability + kTolerance
            ? 1
            : 0;
    const bool time_between = r2.predicted_time_s >= astar.predicted_time_s - kTolerance &&
                              r2.predicted_time_s <= r1.predicted_time_s + kTolerance;
    ordering.time_between += time_between ? 1 : 0;
  }
  return ordering;
}
}  // namespace

TEST(PlannerClock, R2LiesBetweenAstarAndR1OnRandomRoadmapsWithPhaseRisks)
{
  // Without misses every route is deterministic and the ordering is a theorem: it must hold on every start.
  Ordering total;
  for (std::uint64_t seed = 1; seed <= 120; ++seed)
  {
    const RandomWorld world(seed, 0.0);
    total.add(checkOrdering(world, seed % 2 == 0 ? 0.0 : std::nan("")));
  }
  std::printf("deterministic: %d starts, success between %d, time between %d; %d more with a revisiting optimum\n",
              total.starts, total.success_between, total.time_between, total.revisiting);
  EXPECT_GT(total.starts, 1000);
  EXPECT_LT(total.revisiting, total.starts / 100);
  EXPECT_EQ(total.success_between, total.starts);
  EXPECT_EQ(total.time_between, total.starts);
}

TEST(PlannerClock, R2AnswersAndMostlyLiesBetweenWithMisses)
{
  // With misses re-attached the outcomes branch and the bound is not proven: measured, required on >= 95 %.
  Ordering total;
  for (std::uint64_t seed = 1001; seed <= 1100; ++seed)
  {
    const RandomWorld world(seed, 0.3);
    total.add(checkOrdering(world, 0.0));
  }
  std::printf(
      "with misses: %d starts, success between %d (%.1f %%), time between %d (%.1f %%); %d more with a "
      "revisiting optimum\n",
      total.starts, total.success_between, 100.0 * total.success_between / total.starts, total.time_between,
      100.0 * total.time_between / total.starts, total.revisiting);
  EXPECT_GT(total.starts, 1000);
  EXPECT_GE(total.success_between, 0.95 * total.starts);
  EXPECT_GE(total.time_between, 0.95 * total.starts);
}

TEST(PlannerClock, EmptyRisksAndNoMissesPredictThePathsProduct)
{
  // The paper's model: the prediction is the product of the route's hops, its time the hops' plus the turns.
  const RandomWorld world(7, 0.0);
  const Planner planner(world.roadmap, world.estimates);
  for (PlanningAlgorithm algorithm : {PlanningAlgorithm::Astar, PlanningAlgorithm::MdpR1, PlanningAlgorithm::MdpR2})
  {
    for (int start = 1; start < static_cast<int>(world.roadmap.nodeCount()); ++start)
    {
      PlanResult plan;
      try
      {
        plan = planner.plan(start, 0, algorithm, 0.0);
      }
      catch (const PlanningError&)
      {
        continue;
      }
      EXPECT_NEAR(plan.predicted_success_probability, plan.path_success_probability, 1e-12) << start;
      if (plan.predicted_success_probability > 0.0)
      {
        EXPECT_NEAR(plan.predicted_time_s, plan.path_nominal_time_s + plan.path_turn_time_s, 1e-9) << start;
      }
    }
  }
}
