// MDP solvers and A* on random geometric roadmaps of 1,000 and 10,000 states (~10 hops per state): policy
// iteration with each policy evaluator (also at 100,000 states), value iteration, and A* with and without the
// Euclidean heuristic. Figures and the commands that produced them: docs/mdp.md, docs/benchmarks.md.
#include <map>
#include <memory>

#include <benchmark/benchmark.h>

#include "uav_mdp_nav/core/planning/astar.h"
#include "uav_mdp_nav/core/planning/mdp_model.h"
#include "uav_mdp_nav/core/planning/policy_iteration.h"
#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/core/planning/random_geometric_graph.h"
#include "uav_mdp_nav/core/planning/value_iteration.h"

namespace
{
using namespace uav_mdp_nav::core;

const RandomGeometricGraphParams& graphParams(int num_states)
{
  static std::map<int, RandomGeometricGraphParams> cache;
  auto& params = cache[num_states];
  params.num_states = num_states;
  params.seed = 2026;
  return params;
}

/// One roadmap per size, built once (building is not what is measured).
const GeometricGraph& roadmap(int num_states)
{
  static std::map<int, std::unique_ptr<GeometricGraph>> cache;
  auto& entry = cache[num_states];
  if (!entry)
  {
    entry = std::make_unique<GeometricGraph>(makeRandomGeometricGraph(graphParams(num_states)));
  }
  return *entry;
}

MdpParams rewardParams(int reward)
{
  MdpParams params;
  params.reward = reward == 1 ? RewardKind::R1GoalReached : RewardKind::R2TimePenalized;
  return params;
}

void addGraphCounters(benchmark::State& state, const TransitionGraph& graph)
{
  state.counters["states"] = graph.num_states;
  state.counters["hops_per_state"] = static_cast<double>(graph.numEdges()) / graph.num_states;
}

// Args: states, evaluator (0 Gauss-Seidel, 1 SparseLU), reward (1 R1, 2 R2).
void BM_PolicyIteration(benchmark::State& state)
{
  const GeometricGraph& geometric = roadmap(static_cast<int>(state.range(0)));
  const MdpModel model(geometric.graph, 0, rewardParams(static_cast<int>(state.range(2))));
  PolicyIterationOptions options;
  options.evaluation = state.range(1) == 0 ? PolicyEvaluationMethod::GaussSeidel : PolicyEvaluationMethod::SparseLu;
  int improvements = 0;
  for (auto _ : state)
  {
    const MdpSolution solution = solvePolicyIteration(model, options);
    improvements = solution.iterations;
    benchmark::DoNotOptimize(solution.value.data());
  }
  addGraphCounters(state, geometric.graph);
  state.counters["improvements"] = improvements;
}
BENCHMARK(BM_PolicyIteration)
    ->ArgNames({"states", "lu", "reward"})
    ->ArgsProduct({{1000, 10000, 100000}, {0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond);

// One evaluation of the most-probable-path tree policy: the evaluators alone. Args: states, evaluator, reward.
void BM_PolicyEvaluation(benchmark::State& state)
{
  const GeometricGraph& geometric = roadmap(static_cast<int>(state.range(0)));
  const MdpModel model(geometric.graph, 0, rewardParams(static_cast<int>(state.range(2))));
  const Policy policy = mostProbablePaths(model).next_state;
  PolicyIterationOptions options;
  options.evaluation = state.range(1) == 0 ? PolicyEvaluationMethod::GaussSeidel : PolicyEvaluationMethod::SparseLu;
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(evaluatePolicy(model, policy, options).data());
  }
  addGraphCounters(state, geometric.graph);
}
BENCHMARK(BM_PolicyEvaluation)
    ->ArgNames({"states", "lu", "reward"})
    ->ArgsProduct({{1000, 10000}, {0, 1}, {2}})
    ->Unit(benchmark::kMicrosecond);

// Args: states, reward.
void BM_ValueIteration(benchmark::State& state)
{
  const GeometricGraph& geometric = roadmap(static_cast<int>(state.range(0)));
  const MdpModel model(geometric.graph, 0, rewardParams(static_cast<int>(state.range(1))));
  int sweeps = 0;
  for (auto _ : state)
  {
    const MdpSolution solution = solveValueIteration(model);
    sweeps = solution.iterations;
    benchmark::DoNotOptimize(solution.value.data());
  }
  addGraphCounters(state, geometric.graph);
  state.counters["sweeps"] = sweeps;
}
BENCHMARK(BM_ValueIteration)
    ->ArgNames({"states", "reward"})
    ->ArgsProduct({{1000, 10000}, {1, 2}})
    ->Unit(benchmark::kMillisecond);

// Random start/goal queries, one per iteration. Args: states, heuristic (0 none = Dijkstra, 1 Euclidean/speed).
void BM_Astar(benchmark::State& state)
{
  const int num_states = static_cast<int>(state.range(0));
  const GeometricGraph& geometric = roadmap(num_states);
  const double speed_mps = graphParams(num_states).speed_mps;
  RandomSource rng(3);
  long expanded = 0;
  for (auto _ : state)
  {
    const int start = static_cast<int>(rng.uniform01() * num_states);
    const int goal = static_cast<int>(rng.uniform01() * num_states);
    TimeHeuristic heuristic;
    if (state.range(1) == 1)
    {
      heuristic = [&geometric, goal, speed_mps](int s)
      { return (geometric.positions[s] - geometric.positions[goal]).norm() / speed_mps; };
    }
    const AstarResult result = astarShortestTime(geometric.graph, start, goal, heuristic);
    expanded += result.expanded_states;
    benchmark::DoNotOptimize(result.nominal_time_s);
  }
  addGraphCounters(state, geometric.graph);
  state.counters["expanded_per_query"] = static_cast<double>(expanded) / state.iterations();
}
BENCHMARK(BM_Astar)
    ->ArgNames({"states", "heuristic"})
    ->ArgsProduct({{1000, 10000}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// The full validate() every planner call starts with (A*'s fixed cost per query). Args: states.
void BM_ValidateGraph(benchmark::State& state)
{
  const GeometricGraph& geometric = roadmap(static_cast<int>(state.range(0)));
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(geometric.graph.validate());
  }
  addGraphCounters(state, geometric.graph);
}
BENCHMARK(BM_ValidateGraph)->ArgNames({"states"})->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
