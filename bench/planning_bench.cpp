// Planning under motion uncertainty on paper_room: Monte Carlo rollouts per second on the distance field (the
// inner loop of Algorithm 1, with and without the estimation-error model, and with the EKF in the loop), the whole
// roadmap's estimate at 200 samples on 1 and 2 threads (EKF: 200 and 1000 samples on 2 threads; the calibrated
// default's whole estimate of paper_room, office and corridor with and without the phase tables), and one plan() per
// algorithm. Figures in docs/planning_notes.md.
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "uav_mdp_nav/core/estimation/ekf_rollout.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/planning/random_geometric_graph.h"
#include "uav_mdp_nav/core/planning/roadmap_graph.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"
#include "uav_mdp_nav/core/estimation/rollout_lanes.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "paper_room.h"

namespace
{
using namespace uav_mdp_nav::core;

/// paper_room as the tests load it (test/support/paper_room.h), with its directed hops.
struct PaperRoom : uav_mdp_nav::test::PaperRoom
{
  std::vector<Hop> hops = directedHops(roadmap);

  /// The estimator with the EKF in every rollout, walls hiding markers.
  TransitionEstimatorParams ekfParams() const
  {
    TransitionEstimatorParams params;
    params.belief_model = BeliefModel::Ekf;
    params.ekf_rollout.markers = markers;
    params.ekf_rollout.line_of_sight = mapLineOfSight(map);
    return params;
  }
};

const PaperRoom& paperRoom()
{
  static const PaperRoom room;
  return room;
}

/// Rollouts per second of `params` (20 samples per call), every hop of paper_room in turn, one core.
void runRollouts(benchmark::State& state, TransitionEstimatorParams params)
{
  const PaperRoom& room = paperRoom();
  params.samples = 20;
  long rollouts = 0;
  std::size_t next_hop = 0;
  for (auto _ : state)
  {
    const HopEstimate estimate = estimateHop(room.field, room.hops[next_hop], params);
    next_hop = (next_hop + 1) % room.hops.size();
    rollouts += estimate.samples;
    benchmark::DoNotOptimize(estimate.successes);
  }
  state.counters["rollouts_per_s"] = benchmark::Counter(static_cast<double>(rollouts), benchmark::Counter::kIsRate);
}

/// Closed-loop steps per second of the same rollouts (the belief error makes rollouts longer as well: the
/// controller chases a belief that keeps moving, so rollouts/s alone overstates the per-step cost), the scalar
/// path: one rollout after another.
void runScalarSteps(benchmark::State& state, const EstimationErrorParams& belief_error)
{
  const PaperRoom& room = paperRoom();
  TransitionEstimatorParams params;
  ClosedLoopConfig loop;
  loop.estimation_error = belief_error;
  NoisyUnicycle motion(params.noise);
  long steps = 0, rollouts = 0;
  std::size_t next_hop = 0;
  for (auto _ : state)
  {
    const Hop& hop = room.hops[next_hop];
    next_hop = (next_hop + 1) % room.hops.size();
    RandomSource rng(rolloutSeed(1, hop.from, hop.to, static_cast<int>(rollouts)));
    motion.startRollout(rng);
    loop.max_time_s = 60.0;
    const ClosedLoopResult flight = flyClosedLoop(
        hopStartPose(hop), hopTargetPose(hop), params.controller, loop, &motion, &rng,
        [&room](double, const Pose2D& pose, const ControlOutput&) { return room.field.isFree(pose.x, pose.y); });
    steps += flight.steps;
    ++rollouts;
    benchmark::DoNotOptimize(flight.final_pose);
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["steps_per_rollout"] = static_cast<double>(steps) / static_cast<double>(rollouts);
}

/// The same rollouts in SIMD lanes (rollout_lanes.h): 64 rollouts of a hop per call, the hops in turn, one core.
void runLaneSteps(benchmark::State& state, const EstimationErrorParams& belief_error)
{
  constexpr int kRolloutsPerHop = 64;
  const PaperRoom& room = paperRoom();
  TransitionEstimatorParams params;
  ClosedLoopConfig loop;
  loop.estimation_error = belief_error;
  loop.max_time_s = 60.0;
  std::vector<std::uint64_t> streams;
  std::vector<LaneRolloutEnd> ends(kRolloutsPerHop);
  long steps = 0, rollouts = 0;
  std::size_t next_hop = 0;
  for (auto _ : state)
  {
    const Hop& hop = room.hops[next_hop];
    next_hop = (next_hop + 1) % room.hops.size();
    LaneHopFlight flight = laneHopFlight(room.field, hopStartPose(hop), hopTargetPose(hop), params, loop);
    const int first = static_cast<int>(rollouts);
    laneRolloutStreams(1, hop, first, first + kRolloutsPerHop, &streams);
    flight.rollout_states = streams.data();
    flight.first_rollout = first;
    flight.end_rollout = first + kRolloutsPerHop;
    flyRolloutLanes(flight, ends.data());
    for (const LaneRolloutEnd& end : ends)
    {
      steps += end.steps;
    }
    rollouts += kRolloutsPerHop;
    benchmark::DoNotOptimize(ends.data());
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["steps_per_rollout"] = static_cast<double>(steps) / static_cast<double>(rollouts);
  state.SetLabel(std::string(laneSimdTarget()) + ", " + std::to_string(laneCount()) + " lanes");
}

void BM_StepsPaperRoomBeliefError(benchmark::State& state)
{
  runLaneSteps(state, planningEstimationError());
}
void BM_StepsPaperRoomTruePose(benchmark::State& state)
{
  runLaneSteps(state, EstimationErrorParams{});
}
void BM_StepsPaperRoomBeliefError_Scalar(benchmark::State& state)
{
  runScalarSteps(state, planningEstimationError());
}
void BM_StepsPaperRoomTruePose_Scalar(benchmark::State& state)
{
  runScalarSteps(state, EstimationErrorParams{});
}

void BM_RolloutsPaperRoomBeliefError(benchmark::State& state)
{
  TransitionEstimatorParams params;
  params.estimation_error = planningEstimationError();
  runRollouts(state, params);
}
void BM_RolloutsPaperRoomTruePose(benchmark::State& state)
{
  TransitionEstimatorParams params;
  params.estimation_error = EstimationErrorParams{};
  runRollouts(state, params);
}
void BM_RolloutsPaperRoomBeliefError_Scalar(benchmark::State& state)
{
  TransitionEstimatorParams params;
  params.simd_lanes = false;
  runRollouts(state, params);
}

/// Rollouts with the EKF in the loop (BeliefModel::Ekf), every hop of paper_room in turn, one core.
void BM_RolloutsPaperRoomEkf(benchmark::State& state)
{
  runRollouts(state, paperRoom().ekfParams());
}

/// Closed-loop steps per second with the EKF in the loop: controller on the belief, motion, 4 Hz readings, 15 Hz
/// ideal observations (line of sight per marker in range) and the filter's corrections, one core.
void BM_StepsPaperRoomEkf(benchmark::State& state)
{
  const PaperRoom& room = paperRoom();
  const TransitionEstimatorParams params = room.ekfParams();
  EkfRollout rollout(params.ekf_rollout);
  NoisyUnicycle motion(params.noise);
  long steps = 0, rollouts = 0, observations = 0;
  std::size_t next_hop = 0;
  for (auto _ : state)
  {
    const Hop& hop = room.hops[next_hop];
    next_hop = (next_hop + 1) % room.hops.size();
    RandomSource rng(rolloutSeed(1, hop.from, hop.to, static_cast<int>(rollouts)));
    motion.startRollout(rng);
    const EkfRolloutResult result = rollout.fly(
        hopStartPose(hop), hopTargetPose(hop), params.controller, params.dt_s, 60.0, motion, rng,
        [&room](double, const Pose2D& pose, const ControlOutput&) { return room.field.isFree(pose.x, pose.y); });
    steps += result.flight.steps;
    observations += result.observations;
    ++rollouts;
    benchmark::DoNotOptimize(result.flight.final_pose);
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["steps_per_rollout"] = static_cast<double>(steps) / static_cast<double>(rollouts);
  state.counters["observations_per_step"] = static_cast<double>(observations) / static_cast<double>(steps);
}

/// Algorithm 1 over all 84 directed hops with `params`, wall time (UseRealTime).
void runEstimate(benchmark::State& state, const TransitionEstimatorParams& params)
{
  const PaperRoom& room = paperRoom();
  for (auto _ : state)
  {
    const auto estimates = estimateTransitions(room.field, room.hops, params);
    benchmark::DoNotOptimize(estimates.data());
  }
  state.counters["rollouts_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * room.hops.size() * params.samples), benchmark::Counter::kIsRate);
}

/// At 200 samples; state.range(0) threads.
void BM_EstimatePaperRoomRoadmap(benchmark::State& state)
{
  TransitionEstimatorParams params;
  params.samples = 200;
  params.threads = static_cast<int>(state.range(0));
  runEstimate(state, params);
}

/// The same with the EKF in the loop: state.range(0) samples, state.range(1) threads.
void BM_EstimatePaperRoomRoadmapEkf(benchmark::State& state)
{
  TransitionEstimatorParams params = paperRoom().ekfParams();
  params.samples = static_cast<int>(state.range(0));
  params.threads = static_cast<int>(state.range(1));
  runEstimate(state, params);
}

/// The calibrated default's whole estimate of a shipped map (belief_model ekf, ekf_hop_start measured, walls hiding
/// markers): the pilot, every hop and, with phases, both phase-risk tables; no cache. state.range(0): map (0
/// paper_room, 1 office, 2 corridor), range(1): 1 = with the phase tables, 0 = the hops alone, range(2): m; 2 threads.
void BM_EstimateRoadmapEkfWithPhases(benchmark::State& state)
{
  static const char* const kMaps[] = {"paper_room", "office", "corridor"};
  const std::string name = kMaps[state.range(0)];
  const std::string yaml_path = uav_mdp_nav::test::shippedMap(name + ".yaml");
  const std::string yaml = readFileBytes(yaml_path);
  const OccupancyMap map = OccupancyMap::loadFromYaml(yaml_path);
  const DistanceFieldChecker field(map);
  const Roadmap roadmap = Roadmap::load(uav_mdp_nav::test::shippedMap(name + "_roadmap.yaml"));
  TransitionEstimatorParams params;
  params.belief_model = BeliefModel::Ekf;
  params.ekf_rollout.hop_start = HopStartMode::Measured;
  params.ekf_rollout.markers =
      std::make_shared<const MarkerMap>(MarkerMap::loadYaml(uav_mdp_nav::test::shippedMap(name + "_markers.yaml")));
  params.samples = static_cast<int>(state.range(2));
  params.threads = 2;
  params.supervision.estimate_phases = state.range(1) != 0;
  long rollouts = 0;
  for (auto _ : state)
  {
    const RoadmapEstimate estimate = estimateRoadmap(field, yaml, map, roadmap, params, nullptr);
    rollouts += estimate.rollouts;
    benchmark::DoNotOptimize(estimate.estimates.data());
  }
  state.counters["rollouts"] = static_cast<double>(rollouts) / static_cast<double>(state.iterations());
  state.counters["hops"] = static_cast<double>(directedHops(roadmap).size());
  state.SetLabel(name + (params.supervision.estimate_phases ? " with phases" : " hops only"));
}

/// Arg: 1 = turns in place priced (the default), 0 = the hops' times alone.
void runPlan(benchmark::State& state, PlanningAlgorithm algorithm)
{
  const PaperRoom& room = paperRoom();
  static const std::vector<HopEstimate> estimates = [&room]
  {
    TransitionEstimatorParams params;
    params.samples = 200;
    return estimateTransitions(room.field, room.hops, params);
  }();
  PlannerParams params;
  params.price_turns = state.range(0) != 0;
  const Planner planner(room.roadmap, estimates, params);
  for (auto _ : state)
  {
    const PlanResult result = planner.plan(10, 14, algorithm, 0.0);  // across the central wall
    benchmark::DoNotOptimize(result.path.data());
  }
}
void BM_PlanAstar(benchmark::State& state)
{
  runPlan(state, PlanningAlgorithm::Astar);
}
void BM_PlanMdpR1(benchmark::State& state)
{
  runPlan(state, PlanningAlgorithm::MdpR1);
}
void BM_PlanMdpR2(benchmark::State& state)
{
  runPlan(state, PlanningAlgorithm::MdpR2);
}

/// A warehouse-sized roadmap (Arg(0) states, ~10 hops each; Arg(1): turns priced): the arrival-heading MDP has a
/// state per directed hop.
void BM_PlanRandomRoadmap(benchmark::State& state)
{
  RandomGeometricGraphParams graph_params;
  graph_params.num_states = static_cast<int>(state.range(0));
  const GeometricGraph random = makeRandomGeometricGraph(graph_params);
  const Roadmap roadmap = roadmapOf(random);
  std::vector<HopEstimate> estimates;
  for (int s = 0; s < random.graph.num_states; ++s)
  {
    for (const TransitionEdge& edge : random.graph.out_edges[s])
    {
      HopEstimate e;
      e.from = s;
      e.to = edge.to;
      e.probability = edge.success_probability;
      e.nominal_time_s = edge.nominal_time_s;
      estimates.push_back(e);
    }
  }
  PlannerParams params;
  params.price_turns = state.range(1) != 0;
  const Planner planner(roadmap, estimates, params);
  const int goal = random.graph.num_states - 1;
  for (auto _ : state)
  {
    const PlanResult result = planner.plan(0, goal, PlanningAlgorithm::MdpR2, 0.0);
    benchmark::DoNotOptimize(result.path.data());
  }
  state.counters["hops"] = static_cast<double>(estimates.size());
}
}  // namespace

BENCHMARK(BM_RolloutsPaperRoomBeliefError);
BENCHMARK(BM_RolloutsPaperRoomBeliefError_Scalar);
BENCHMARK(BM_RolloutsPaperRoomTruePose);
BENCHMARK(BM_StepsPaperRoomBeliefError);
BENCHMARK(BM_StepsPaperRoomBeliefError_Scalar);
BENCHMARK(BM_StepsPaperRoomTruePose);
BENCHMARK(BM_StepsPaperRoomTruePose_Scalar);
BENCHMARK(BM_RolloutsPaperRoomEkf);
BENCHMARK(BM_StepsPaperRoomEkf);
BENCHMARK(BM_EstimatePaperRoomRoadmap)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EstimatePaperRoomRoadmapEkf)
    ->Args({200, 2})
    ->Args({1000, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_EstimateRoadmapEkfWithPhases)
    ->Args({0, 0, 1000})
    ->Args({0, 1, 1000})
    ->Args({2, 0, 100})  // corridor and office at m = 100: 2,580 and ~5,900 hops
    ->Args({2, 1, 100})
    ->Args({1, 0, 100})
    ->Args({1, 1, 100})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_PlanAstar)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanMdpR1)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanMdpR2)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanRandomRoadmap)->Args({1600, 0})->Args({1600, 1})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
