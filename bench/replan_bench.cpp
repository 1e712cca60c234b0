// Live re-planning's re-solve (docs/mission_supervisor.md, "Re-planning") on the shipped paper_room and warehouse
// roadmaps, beside the first solve of the same request in the same run: BM_FirstSolve is plan() on the planner the
// node serves; BM_Resolve is Planner::withHopOverrides (the planner copied, the first hop of the route planned at
// half its estimate) and plan() again from the same start. BM_BuildPlanner is the planner's construction, what the
// node pays once per estimate. Arg: 0 = paper_room 8 -> 19, 1 = warehouse 1580 -> 1135 (evaluate's experiments),
// MDP-R2 with the turns priced. The estimates are stand-ins (p from a seeded stream in [0.6, 1], the nominal time
// the hop's length at 0.4 m/s plus 1 s): the solve's cost is that of the graph, not of the numbers.
// Figures in docs/benchmarks.md, "Re-planning".
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/roadmap/hop.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace
{
using namespace uav_mdp_nav::core;

struct Scenario
{
  std::string name;
  Roadmap roadmap;
  std::vector<HopEstimate> estimates;
  int start = -1;
  int goal = -1;
};

Scenario scenario(const std::string& map, int start, int goal)
{
  Scenario s;
  s.name = map;
  s.roadmap = Roadmap::load(std::string(UAV_SOURCE_DIR) + "/maps/" + map + "_roadmap.yaml");
  s.start = start;
  s.goal = goal;
  RandomSource rng(17);
  for (const Hop& hop : directedHops(s.roadmap))
  {
    HopEstimate e;
    e.from = hop.from;
    e.to = hop.to;
    e.samples = 1000;
    e.probability = 0.6 + 0.4 * rng.uniform01();
    e.successes = static_cast<int>(std::lround(e.probability * e.samples));
    e.nominal_time_s = std::hypot(hop.to_x - hop.from_x, hop.to_y - hop.from_y) / 0.4 + 1.0;
    e.mean_time_s = e.nominal_time_s;
    s.estimates.push_back(e);
  }
  return s;
}

const Scenario& scenarioOf(const benchmark::State& state)
{
  static const Scenario paper_room = scenario("paper_room", 8, 19);
  static const Scenario warehouse = scenario("warehouse", 1580, 1135);
  return state.range(0) == 0 ? paper_room : warehouse;
}

void label(benchmark::State& state, const Scenario& s)
{
  state.SetLabel(s.name + " " + std::to_string(s.start) + " -> " + std::to_string(s.goal));
  state.counters["hops"] = static_cast<double>(s.estimates.size());
}

void BM_BuildPlanner(benchmark::State& state)
{
  const Scenario& s = scenarioOf(state);
  for (auto _ : state)
  {
    const Planner planner(s.roadmap, s.estimates);
    benchmark::DoNotOptimize(&planner);
  }
  label(state, s);
}

void BM_FirstSolve(benchmark::State& state)
{
  const Scenario& s = scenarioOf(state);
  const Planner planner(s.roadmap, s.estimates);
  for (auto _ : state)
  {
    const PlanResult result = planner.plan(s.start, s.goal, PlanningAlgorithm::MdpR2, 0.0);
    benchmark::DoNotOptimize(result.path.data());
  }
  label(state, s);
}

void BM_Resolve(benchmark::State& state)
{
  const Scenario& s = scenarioOf(state);
  const Planner planner(s.roadmap, s.estimates);
  const PlanResult first = planner.plan(s.start, s.goal, PlanningAlgorithm::MdpR2, 0.0);
  const HopOverride failed{first.path[0], first.path[1], 0.5 * first.hop_probabilities[0]};
  for (auto _ : state)
  {
    const PlanResult result = planner.withHopOverrides({failed}).plan(s.start, s.goal, PlanningAlgorithm::MdpR2, 0.0);
    benchmark::DoNotOptimize(result.path.data());
  }
  label(state, s);
}
}  // namespace

BENCHMARK(BM_BuildPlanner)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FirstSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Resolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
