// Complete simulated missions per second (issue 7): paper_room, MDP-R1's plan for 8 -> 19 (Table I), one mission
// per iteration with its own seed; eq. 5-6 observations and the rendered camera + ArUco detector. Run with
// --benchmark_filter and compare the Threads(1) and Threads(2) rows (items_per_second = missions/s over all threads,
// real time).
#include <atomic>
#include <string>

#include <benchmark/benchmark.h>

#include "uav_mdp_nav/core/evaluation/mission_simulation.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"

namespace
{
using namespace uav_mdp_nav::core;

struct PaperRoom
{
  PaperRoom()
    : map(OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room.yaml")),
      roadmap(Roadmap::load(std::string(UAV_SOURCE_DIR) + "/maps/paper_room_roadmap.yaml")),
      markers(MarkerMap::loadYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room_markers.yaml")),
      checker(map)
  {
    TransitionEstimatorParams params;  // Table I's belief error, fewer samples: only the path matters here
    params.samples = 500;
    params.estimation_error.position_std_m = 0.08;
    params.estimation_error.correlation_time_s = 3.0;
    const RoadmapEstimate estimate = estimateRoadmap(
        checker, readFileBytes(std::string(UAV_SOURCE_DIR) + "/maps/paper_room.yaml"), map, roadmap, params, nullptr);
    const Planner planner(roadmap, estimate.estimates);
    plan = missionPlanFor(roadmap, planner.plan(8, 19, PlanningAlgorithm::MdpR1), estimate.estimates);
  }
  MissionWorld world() const { return {&map, &checker, &markers, nullptr}; }

  OccupancyMap map;
  Roadmap roadmap;
  MarkerMap markers;
  DistanceFieldChecker checker;
  MissionPlan plan;
};

const PaperRoom& paperRoom()
{
  static const PaperRoom room;  // thread-safe initialisation
  return room;
}

std::atomic<std::uint64_t> next_seed{1};

void runMissions(benchmark::State& state, ObservationSource source)
{
  const PaperRoom& room = paperRoom();
  MissionConfig config;
  config.observations = source;
  long succeeded = 0, frames = 0;
  double sim_time_s = 0.0;
  for (auto _ : state)
  {
    const MissionResult r = runMission(config, room.plan, room.world(), next_seed++);
    succeeded += r.outcome == MissionOutcome::Succeeded;
    sim_time_s += r.time_s;
    frames += r.frames;
    benchmark::DoNotOptimize(r.final_pose);
  }
  state.SetItemsProcessed(state.iterations());
  // Per thread, averaged over the threads.
  state.counters["success"] =
      benchmark::Counter(static_cast<double>(succeeded) / state.iterations(), benchmark::Counter::kAvgThreads);
  state.counters["frames_per_mission"] =
      benchmark::Counter(static_cast<double>(frames) / state.iterations(), benchmark::Counter::kAvgThreads);
  state.counters["sim_s_per_mission"] =
      benchmark::Counter(sim_time_s / state.iterations(), benchmark::Counter::kAvgThreads);
}

void BM_MissionIdealObservations(benchmark::State& state)
{
  runMissions(state, ObservationSource::Ideal);
}
BENCHMARK(BM_MissionIdealObservations)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_MissionCameraDetector(benchmark::State& state)
{
  runMissions(state, ObservationSource::Camera);
}
BENCHMARK(BM_MissionCameraDetector)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(5.0);
}  // namespace

BENCHMARK_MAIN();
