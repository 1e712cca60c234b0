// plan: estimates a roadmap's transition probabilities (Algorithm 1, through the transition cache) and plans from
// a start to a goal state with A*, MDP-R1 and/or MDP-R2 (Sec. II-A, III-A). JSON on stdout with --json, a short
// summary otherwise; a progress bar on stderr while estimating; errors on stderr with exit code 2.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "estimation_options.h"
#include "progress_bar.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/planning/approach_pricing.h"
#include "uav_mdp_nav/core/planning/mdp_json.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/roadmap/region_coverage.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"
#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"
#include "uav_mdp_nav/core/estimation/transitions_parts.h"
#include "uav_mdp_nav/core/learning/learned_transitions.h"

namespace
{
using namespace uav_mdp_nav::core;
using namespace uav_mdp_nav::tools;

std::string hex16(std::uint64_t value)
{
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(value));
  return text;
}

nlohmann::json finiteOrNull(double value)
{
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json resultToJson(const PlanResult& result)
{
  nlohmann::json policy = nlohmann::json::object();
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t i = 0; i < result.policy_states.size(); ++i)
  {
    policy[std::to_string(result.policy_states[i])] = result.policy_next[i];
    values[std::to_string(result.policy_states[i])] = finiteOrNull(result.policy_values[i]);
  }
  return {{"algorithm", toString(result.algorithm)},
          {"worth_flying", result.worth_flying},
          {"message", result.message},
          {"path", result.path},
          {"edge_probabilities", result.hop_probabilities},
          {"path_success_probability", result.path_success_probability},
          {"path_nominal_time_s", result.path_nominal_time_s},
          {"path_turn_time_s", result.path_turn_time_s},
          {"predicted_success_probability", result.predicted_success_probability},
          {"predicted_time_s", finiteOrNull(result.predicted_time_s)},
          {"value_at_start", finiteOrNull(result.value_at_start)},
          {"policy", policy},
          {"policy_values", values},
          {"solve_time_s", result.solve_time_s},
          {"iterations", result.iterations}};
}

/// "I/N" with 0 <= I < N.
HopShard parseShard(const std::string& text)
{
  HopShard shard;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &shard.index, &shard.count, &extra) != 2 || shard.count < 1 ||
      shard.index < 0 || shard.index >= shard.count)
  {
    throw std::invalid_argument("--shard must be I/N with 0 <= I < N, got '" + text + "'");
  }
  return shard;
}

void printSummary(const PlanResult& result)
{
  std::cout << toString(result.algorithm) << ": ";
  if (!result.worth_flying)
  {
    std::cout << result.message << "\n";
    return;
  }
  for (std::size_t k = 0; k < result.path.size(); ++k)
  {
    std::cout << (k ? "-" : "") << result.path[k];
  }
  std::printf("  success %.4f  nominal %.1f s + turns %.1f s  predicted %.4f in %.1f s  (solved in %.3f ms)\n",
              result.path_success_probability, result.path_nominal_time_s, result.path_turn_time_s,
              result.predicted_success_probability, result.predicted_time_s, 1e3 * result.solve_time_s);
}

}  // namespace

int main(int argc, char** argv)
{
  CLI::App app{"Estimate a roadmap's transitions (Algorithm 1) and plan with A*, MDP-R1 and MDP-R2."};
  std::string map_path, roadmap_path, algorithm_name = "all", cache_dir = defaultTransitionCacheDir();
  std::string export_mdp_path, write_transitions_path, noise_preset = "default", noise_mode = "per_step";
  std::string transitions_path;
  int start_id = 0, goal_id = 0;
  bool no_cache = false, json = false, quiet = false;
  double footprint_radius_m = kDefaultFootprintRadiusM;
  TransitionEstimatorParams params;
  useCalibratedBeliefModel(&params);
  PlannerParams planner_params;
  bool hop_times_only = false, paper = false;
  double start_heading = std::numeric_limits<double>::quiet_NaN();
  std::string shard_text;
  std::vector<std::string> merge_paths;
  auto* map_option = app.add_option("--map", map_path, "map_server YAML of the map")->check(CLI::ExistingFile);
  app.add_option("--roadmap", roadmap_path,
                 "roadmap YAML (default: <map dir>/<map name>_roadmap.yaml, else one generated for the map and reused)")
      ->check(CLI::ExistingFile);
  auto* start_option = app.add_option("--start", start_id, "start state id");
  app.add_option("--start-heading", start_heading,
                 "the drone's heading at the start, rad (prices the first turn; "
                 "default: unknown, the first turn is free)");
  auto* goal_option = app.add_option("--goal", goal_id, "goal state id");
  app.add_option("--shard", shard_text,
                 "estimate only shard I of N (0 <= I < N, a stable hash of each hop) and write it to "
                 "--write-transitions as a part for --merge; no plan");
  app.add_option("--merge", merge_paths,
                 "join the parts of --shard 0/N .. N-1/N into --write-transitions (the one-process file, byte for "
                 "byte); no estimate, no plan")
      ->check(CLI::ExistingFile);
  app.add_option("--algorithm", algorithm_name, "astar, mdp_r1, mdp_r2 or all")->capture_default_str();
  DeclaredOptions estimator_options(app);  // --samples, --margin, --seed, --dt, --belief-*, --ekf-*, ...
  estimator_options.add(params);
  estimator_options.add(planner_params);  // --time-half-life
  addHopTimesOnlyOption(app, hop_times_only);
  addPaperOption(app, paper);
  app.add_option("--noise", noise_preset,
                 "motion noise level of eq. 4: none, default (eta 0.1, sigma 0.01), high (eta 0.2, sigma 0.05) or "
                 "very_high (eta 0.3, sigma 0.1)")
      ->capture_default_str();
  auto* eta = app.add_option("--noise-eta", "eta of eq. 4 for both V and w (overrides the preset)");
  auto* eta_v = app.add_option("--noise-eta-v", "eta_v of eq. 4");
  auto* eta_w = app.add_option("--noise-eta-w", "eta_w of eq. 4");
  auto* sigma_v = app.add_option("--noise-sigma-v", "sigma_v of eq. 4, m/s");
  auto* sigma_w = app.add_option("--noise-sigma-w", "sigma_w of eq. 4, rad/s");
  app.add_option("--noise-mode", noise_mode, "per_step (eq. 3) or per_rollout (Algorithm 1)")->capture_default_str();
  std::string markers_path;
  bool no_occlusion = false;
  EkfRolloutParams& ekf = params.ekf_rollout;
  app.add_option(
      "--markers", markers_path,
      "marker map YAML (landmarks of the EKF in the rollouts; default: <map dir>/<map name>_markers.yaml, else one "
      "generated for the roadmap and reused)");
  app.add_flag("--no-occlusion", no_occlusion, "ekf: the map's walls do not hide markers");
  std::string bundle_dir;
  addCacheOptions(app, footprint_radius_m, cache_dir, no_cache, bundle_dir);
  app.add_option("--export-mdp", export_mdp_path, "write the complete MDP (R2, or R1 with --algorithm mdp_r1) as JSON");
  app.add_option("--write-transitions", write_transitions_path, "write the roadmap with its transition statistics");
  app.add_option("--transitions", transitions_path,
                 "plan with this transitions file's estimates and phase risks (--write-transitions, learn_from_bags "
                 "--out) instead of estimating; refused unless its roadmap is --roadmap's")
      ->check(CLI::ExistingFile);
  std::vector<double> approach_xy;
  app.add_option("--approach-xy", approach_xy,
                 "x,y: a pose goal's final approach from the goal state to this point (its segment must be free), "
                 "priced like a hop: its estimate multiplies into the predicted success")
      ->expected(2)
      ->delimiter(',');
  app.add_flag("--json", json, "print the result as JSON");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  CLI11_PARSE(app, argc, argv);

  try
  {
    const bool sharded = !shard_text.empty();
    const bool merging = !merge_paths.empty();
    if ((sharded || merging) && write_transitions_path.empty())
    {
      throw std::invalid_argument(std::string(sharded ? "--shard" : "--merge") + " needs --write-transitions");
    }
    if (!transitions_path.empty() && (sharded || merging || !write_transitions_path.empty()))
    {
      throw std::invalid_argument(
          "--transitions plans with a file's estimates: no --shard, --merge or "
          "--write-transitions with it");
    }
    if (sharded && merging)
    {
      throw std::invalid_argument("--shard and --merge are two steps: give one of them");
    }
    if (merging)
    {
      if (roadmap_path.empty())
      {
        throw std::invalid_argument("--merge needs the --roadmap the parts were estimated on");
      }
      const Roadmap roadmap = Roadmap::load(roadmap_path);
      const MergedTransitions merged = mergeTransitionsParts(merge_paths, roadmap);
      saveRoadmapWithTransitions(write_transitions_path, roadmap, merged.estimates, merged.phase_risks);
      std::cerr << "plan: merged " << merge_paths.size() << " parts, " << merged.estimates.size() << " hops, into "
                << write_transitions_path << std::endl;
      return 0;
    }
    if (map_option->count() == 0)
    {
      throw std::invalid_argument("--map is required");
    }
    if (!sharded && (start_option->count() == 0 || goal_option->count() == 0))
    {
      throw std::invalid_argument("--start and --goal are required (unless --shard or --merge)");
    }
    const HopShard shard = sharded ? parseShard(shard_text) : HopShard{};
    std::vector<PlanningAlgorithm> algorithms;
    if (algorithm_name == "all")
    {
      algorithms = {PlanningAlgorithm::Astar, PlanningAlgorithm::MdpR1, PlanningAlgorithm::MdpR2};
    }
    else
    {
      PlanningAlgorithm algorithm;
      if (!parsePlanningAlgorithm(algorithm_name, &algorithm))
      {
        throw std::invalid_argument("--algorithm must be astar, mdp_r1, mdp_r2 or all, got '" + algorithm_name + "'");
      }
      algorithms = {algorithm};
    }
    estimator_options.apply();
    applyNoiseLevel(noise_preset, &params.noise);
    if (*eta)
    {
      params.noise.eta_v = params.noise.eta_w = eta->as<double>();
    }
    if (*eta_v)
    {
      params.noise.eta_v = eta_v->as<double>();
    }
    if (*eta_w)
    {
      params.noise.eta_w = eta_w->as<double>();
    }
    if (*sigma_v)
    {
      params.noise.sigma_v = sigma_v->as<double>();
    }
    if (*sigma_w)
    {
      params.noise.sigma_w = sigma_w->as<double>();
    }
    if (!parseNoiseMode(noise_mode, &params.noise.mode))
    {
      throw std::invalid_argument("--noise-mode must be per_step or per_rollout, got '" + noise_mode + "'");
    }
    if (paper)
    {
      applyPaperPreset(app, &params, &hop_times_only);
    }
    if (!(footprint_radius_m > 0.0))
    {
      throw std::invalid_argument("--footprint-radius must be positive");
    }
    const MissionFiles files =
        missionFiles("plan", map_path, roadmap_path, markers_path, footprint_radius_m, bundle_dir, quiet);
    roadmap_path = files.roadmap;
    if (params.belief_model == BeliefModel::Ekf)
    {
      markers_path = files.markers;
      ekf.markers = std::make_shared<const MarkerMap>(MarkerMap::loadYaml(markers_path));
      ekf.walls_hide_markers = !no_occlusion;
    }
    matchPlannerToEstimator(params, hop_times_only, &planner_params);
    const std::string error = params.validate();
    if (!error.empty())
    {
      throw std::invalid_argument(error);
    }

    const OccupancyMap map = OccupancyMap::loadFromYaml(map_path);
    const Roadmap roadmap = Roadmap::load(roadmap_path);
    const DistanceFieldChecker checker(map, footprint_radius_m);
    if (!sharded)
    {
      requireRoadmapStates(roadmap, roadmap_path, start_id, goal_id);
      // Before the estimate, which can take minutes: a goal no roadmap path reaches is an error at once.
      const std::string unreachable = reachabilityProblem(roadmap, FreeSpaceRegions(checker), start_id, goal_id);
      if (!unreachable.empty())
      {
        throw PlanningError(roadmap_path + ": " + unreachable);
      }
    }
    const TransitionCache cache(cache_dir);
    std::optional<int> learned_attempts;
    std::string transitions_text;
    ProgressBar progress("estimating", "hops and phase cells", "rollouts", params.samples,
                         params.adaptive ? "<= " : "");
    const std::string map_yaml_bytes = readFileBytes(map_path);
    RoadmapEstimate estimate;
    if (transitions_path.empty())
    {
      estimate = estimateRoadmap(checker, map_yaml_bytes, map, roadmap, params, no_cache ? nullptr : &cache,
                                 quiet ? std::function<void(std::size_t, std::size_t)>{} : std::ref(progress), shard);
    }
    else
    {
      LoadedTransitions loaded = loadTransitionsForRoadmap(transitions_path, roadmap);
      transitions_text = describeLoadedTransitions(transitions_path, loaded);
      if (!quiet)
      {
        std::cerr << "plan: " << transitions_text << std::endl;
      }
      estimate.estimates = std::move(loaded.estimates);
      estimate.phase_risks = std::move(loaded.phase_risks);
      learned_attempts = loaded.learned_attempts;
    }
    for (const std::string& warning : estimate.warnings)
    {
      std::cerr << "plan: warning: " << warning << std::endl;
    }
    if (!quiet && transitions_path.empty())
    {
      std::cerr << "plan: reused " << estimate.reused_hops << " of " << estimate.estimates.size() << " hops"
                << (sharded ? " of shard " + shard_text : std::string()) << std::endl;
    }
    if (sharded)
    {
      saveTransitionsPart(
          write_transitions_path,
          transitionsPartIdentity(map_yaml_bytes, map, roadmap, params, footprint_radius_m, estimate.hop_start), shard,
          estimate.estimates);
      std::cerr << "plan: shard " << shard_text << ": " << estimate.estimates.size() << " hops written to "
                << write_transitions_path << std::endl;
      return 0;
    }
    if (!write_transitions_path.empty())
    {
      saveRoadmapWithTransitions(write_transitions_path, roadmap, estimate.estimates, estimate.phase_risks);
    }

    const Planner planner(roadmap, estimate.estimates, planner_params, estimate.phase_risks);
    nlohmann::json report = {
        {"map", map_path},
        {"roadmap", roadmap_path},
        {"start", start_id},
        {"goal", goal_id},
        {"estimation_time_s", estimate.estimation_time_s},
        {"estimation",
         {{"hops", estimate.estimates.size()},
          {"unflyable_hops", planner.unflyableHops().size()},
          {"samples", params.samples},
          {"adaptive", params.adaptive},
          {"rollouts", estimate.rollouts},
          {"rollouts_per_s", estimate.estimation_time_s > 0 ? estimate.rollouts / estimate.estimation_time_s : 0.0},
          {"seed", params.seed},
          {"from_cache", estimate.from_cache},
          {"reused_hops", estimate.reused_hops},
          {"cache_file", estimate.cache_file},
          {"cache_key", hex16(estimate.cache_key)},
          {"belief_model", toString(params.belief_model)},
          {"paper_preset", paper},
          {"time_limit_factor", params.time_limit_factor},
          {"noise_mode", toString(params.noise.mode)},
          {"turns_priced", planner_params.price_turns},
          {"estimation_error",
           {{"position_std_m", params.estimation_error.position_std_m},
            {"heading_std_rad", params.estimation_error.heading_std_rad},
            {"correlation_time_s", params.estimation_error.correlation_time_s}}}}},
        {"results", nlohmann::json::object()}};
    if (!transitions_path.empty())
    {
      report["transitions_file"] = {
          {"path", transitions_path},
          {"hops", estimate.estimates.size()},
          {"learned_attempts", learned_attempts ? nlohmann::json(*learned_attempts) : nlohmann::json(nullptr)}};
    }
    if (params.belief_model == BeliefModel::Ekf)
    {
      report["estimation"]["ekf_rollout"] = {{"markers", markers_path},
                                             {"marker_count", ekf.markers->markers().size()},
                                             {"camera_rate_hz", ekf.camera_rate_hz},
                                             {"odometry_rate_hz", ekf.odometry_rate_hz},
                                             {"warmup_s", ekf.warmup_s},
                                             {"walls_hide_markers", ekf.walls_hide_markers}};
      report["estimation"]["ekf_rollout"].update(ekfHopStartJson(ekf, estimate));
    }
    std::optional<HopEstimate> approach;
    if (!approach_xy.empty())
    {
      const RoadmapNode& goal = roadmap.node(goal_id);
      const FclCollisionChecker fcl(map, footprint_radius_m);
      const GoalApproach planned = planGoalApproach(&fcl, goal_id, goal.x, goal.y, approach_xy[0], approach_xy[1], 0.0);
      if (!planned.fly)
      {
        throw std::invalid_argument("--approach-xy: " + planned.why_not);
      }
      approach =
          estimateApproachHop(checker, map, roadmap, planned, params, estimate.hop_start, no_cache ? nullptr : &cache);
      report["approach"] = {{"from_state", goal_id},
                            {"x", planned.x},
                            {"y", planned.y},
                            {"distance_m", planned.distance_m},
                            {"probability", approach->probability},
                            {"samples", approach->samples},
                            {"nominal_time_s", approach->nominal_time_s}};
    }
    for (PlanningAlgorithm algorithm : algorithms)
    {
      PlanResult result = planner.plan(start_id, goal_id, algorithm, start_heading);
      if (approach)
      {
        addApproach(*approach, &result);
      }
      if (!result.worth_flying)
      {
        std::cerr << "plan: " << toString(algorithm) << ": " << result.message << std::endl;
      }
      report["results"][toString(algorithm)] = resultToJson(result);
      if (algorithms.size() == 1)  // one algorithm: its fields at the top level too
      {
        report.update(resultToJson(result));
      }
      if (!json)
      {
        printSummary(result);
      }
    }
    if (!export_mdp_path.empty())
    {
      const bool r1 = algorithms.size() == 1 && algorithms[0] == PlanningAlgorithm::MdpR1;
      std::ofstream out(export_mdp_path);
      writeMdpJson(planner.mdpModel(goal_id, r1 ? PlanningAlgorithm::MdpR1 : PlanningAlgorithm::MdpR2), out);
      if (!out)
      {
        throw std::runtime_error("cannot write --export-mdp file '" + export_mdp_path + "'");
      }
    }
    if (json)
    {
      std::cout << report.dump(2) << std::endl;
    }
    else
    {
      if (!transitions_path.empty())
      {
        std::printf("estimate: %s\n", transitions_text.c_str());
      }
      else
      {
        std::printf("estimate: %zu hops, %s in %.2f s (reused %zu of %zu hops)\n", estimate.estimates.size(),
                    estimate.from_cache ? "from the cache" : "estimated", estimate.estimation_time_s,
                    estimate.reused_hops, estimate.estimates.size());
      }
      if (estimate.hop_start)
      {
        std::printf("%s\n", measuredHopStartText(estimate).c_str());
      }
    }
    return 0;
  }
  catch (const std::exception& e)  // bad flags, map or roadmap errors, unknown or unreachable states
  {
    std::cerr << "plan: error: " << e.what() << std::endl;
    return 2;
  }
}
