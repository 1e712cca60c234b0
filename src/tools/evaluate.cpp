// evaluate: the paper's Table I with measured success rates (issue 7). Plans once per algorithm (A*, MDP-R1, MDP-R2;
// transitions by Algorithm 1 through the disk cache), then flies N seeded closed-loop missions per algorithm
// (core/mission_simulation.h: simulator, observations, EKF, controller on the belief, the executive's
// PolicyFollower) in parallel on every core, and reports success, collisions, time, their intervals, the
// differences between algorithms and the calibration of the predictions. JSON on stdout (and --json FILE), one CSV
// row per run with --csv, progress on stderr; bad input exits 2 naming the flag, file or id.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "estimation_options.h"
#include "progress_bar.h"
#include "uav_mdp_nav/core/common/parallel.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/evaluation/mission_simulation.h"
#include "uav_mdp_nav/core/evaluation/mission_statistics.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"

namespace
{
using namespace uav_mdp_nav::core;
using nlohmann::json;
using namespace uav_mdp_nav::tools;

json finiteOrNull(double value)
{
  return std::isfinite(value) ? json(value) : json(nullptr);
}

json interval(double low, double high)
{
  return json::array({finiteOrNull(low), finiteOrNull(high)});
}

json proportionJson(const Proportion& p)
{
  return {{"successes", p.successes}, {"n", p.n}, {"rate", p.rate}, {"ci95", interval(p.ci95_low, p.ci95_high)}};
}

json differenceJson(const Difference& d)
{
  return {{"difference", d.value}, {"ci95", interval(d.ci95_low, d.ci95_high)}};
}

json statsJson(const SampleStats& s)
{
  return {{"n", s.n}, {"mean", s.mean}, {"std", s.std}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

std::string joinPath(const std::vector<int>& states)
{
  std::string text;
  for (std::size_t i = 0; i < states.size(); ++i)
  {
    text += (i ? "-" : "") + std::to_string(states[i]);
  }
  return text;
}

std::string csvField(const std::string& text)
{
  if (text.find_first_of(",\"\n") == std::string::npos)
  {
    return text;
  }
  std::string quoted = "\"";
  for (char c : text)
  {
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  }
  return quoted + "\"";
}

std::vector<PlanningAlgorithm> parseAlgorithms(const std::string& text)
{
  std::vector<PlanningAlgorithm> algorithms;
  std::stringstream list(text);
  std::string name;
  while (std::getline(list, name, ','))
  {
    PlanningAlgorithm algorithm;
    if (!parsePlanningAlgorithm(name, &algorithm))
    {
      throw std::invalid_argument("--algorithms: '" + name + "' is not astar, mdp_r1 or mdp_r2");
    }
    for (PlanningAlgorithm a : algorithms)
    {
      if (a == algorithm)
      {
        throw std::invalid_argument("--algorithms: '" + name + "' is listed twice");
      }
    }
    algorithms.push_back(algorithm);
  }
  if (algorithms.empty())
  {
    throw std::invalid_argument("--algorithms: no algorithm given");
  }
  return algorithms;
}

/// Eq. 4's noise for the estimator's rollouts, the simulator and the EKF's Q alike (the EKF's sigmas raised by
/// the 4 Hz readings' own noise, as ekf_localization.yaml).
void applyNoise(const std::string& preset, double eta, double sigma, TransitionEstimatorParams* params,
                MissionConfig* mission)
{
  MotionNoiseParams& noise = params->noise;
  applyNoiseLevel(preset, &noise);
  if (!std::isnan(eta))
  {
    noise.eta_v = noise.eta_w = eta;
  }
  if (!std::isnan(sigma))
  {
    noise.sigma_v = noise.sigma_w = sigma;
  }
  mission->simulator.noise = noise;
  mission->simulator.noise.mode = NoiseMode::PerStep;
  MotionNoiseParams& q = mission->ekf.ekf.motion_noise;
  q.eta_v = noise.eta_v;
  q.eta_w = noise.eta_w;
  const double period = std::sqrt(mission->odometry_period_s);
  q.sigma_v = std::hypot(noise.sigma_v, mission->simulator.reading_noise_linear_mps * period);
  q.sigma_w = std::hypot(noise.sigma_w, mission->simulator.reading_noise_angular_radps * period);
}

/// One algorithm's plan and its missions.
struct Evaluation
{
  PlanningAlgorithm algorithm;
  PlanResult plan;
  bool flown = false;
  MissionPlan mission;
  std::vector<MissionResult> results;
  std::vector<std::uint64_t> seeds;
};

json summaryJson(const Evaluation& e)
{
  json out = {{"algorithm", toString(e.algorithm)},
              {"worth_flying", e.plan.worth_flying},
              {"message", e.plan.message},
              {"path", e.plan.path},
              {"edge_probabilities", e.plan.hop_probabilities},
              {"predicted_success_probability", e.plan.predicted_success_probability},
              {"predicted_time_s", finiteOrNull(e.plan.predicted_time_s)},
              {"path_nominal_time_s", e.plan.path_nominal_time_s},
              {"path_turn_time_s", e.plan.path_turn_time_s},
              {"runs", 0}};
  if (!e.flown)
  {
    return out;
  }
  const MissionSummary s = summarizeMissions(e.results, e.plan.path);
  json outcomes = json::object();
  for (const auto& [outcome, count] : s.outcomes)
  {
    outcomes[toString(outcome)] = count;
  }
  out.update({{"runs", s.runs},
              {"successes", s.success.successes},
              {"success_rate", s.success.rate},
              {"success_ci95", interval(s.success.ci95_low, s.success.ci95_high)},
              {"strict_success_rate", s.strict_success.rate},
              {"strict_success_ci95", interval(s.strict_success.ci95_low, s.strict_success.ci95_high)},
              {"strict_successes", s.strict_success.successes},
              {"collision_rate", s.rate(MissionOutcome::Collision)},
              {"timeout_rate", s.rate(MissionOutcome::Timeout)},
              {"lost_localization_rate", s.rate(MissionOutcome::LostLocalization)},
              {"aborted_rate", s.rate(MissionOutcome::Aborted)},
              {"invalid_input_rate", s.rate(MissionOutcome::InvalidInput)},
              {"fault_rate", s.rate(MissionOutcome::Fault)},
              {"outcomes", outcomes},
              {"failures_by_reason", s.failures_by_reason},
              {"failures_by_phase", s.failures_by_phase},
              {"mean_time_s", s.time_s.n > 0 ? json(s.time_s.mean) : json(nullptr)},
              {"p95_time_s", s.time_s.n > 0 ? json(s.time_s.p95) : json(nullptr)},
              {"time_s", statsJson(s.time_s)},
              {"final_position_error_m", statsJson(s.final_position_error_m)},
              {"final_heading_error_rad", statsJson(s.final_heading_error_rad)},
              {"mean_reattachments", s.mean_reattachments},
              {"mean_replans", s.mean_replans},
              {"hop_attempts", s.hop_attempts},
              {"hops_within_margin", s.hops_within_margin},
              {"hop_start",
               {{"offset_rms_m", s.hop_start_offset_rms_m},
                {"offset_rms_rad", s.hop_start_offset_rms_rad},
                {"belief_error_rms_m", s.hop_start_belief_error_rms_m},
                {"belief_error_rms_rad", s.hop_start_belief_error_rms_rad}}},
              {"prediction_inside_strict_ci95", s.strict_success.contains(e.plan.path_success_probability)},
              {"prediction_inside_ci95", s.success.contains(e.plan.predicted_success_probability)}});
  return out;
}

json compare(const Evaluation& a, const Evaluation& b)
{
  const MissionSummary sa = summarizeMissions(a.results, a.plan.path);
  const MissionSummary sb = summarizeMissions(b.results, b.plan.path);
  return {{"same_path", a.plan.path == b.plan.path},
          {"success", differenceJson(newcombeDifference(sa.success, sb.success))},
          {"strict_success", differenceJson(newcombeDifference(sa.strict_success, sb.strict_success))},
          // Null when either has no successful mission: there is no time to compare.
          {"mean_time_s",
           sa.time_s.n > 0 && sb.time_s.n > 0 ? differenceJson(meanDifference(sa.time_s, sb.time_s)) : json(nullptr)}};
}

json calibrationJson(const std::vector<Evaluation>& evaluations, const std::vector<HopEstimate>& estimates)
{
  std::vector<const MissionResult*> all;
  for (const Evaluation& e : evaluations)
  {
    for (const MissionResult& r : e.results)
    {
      all.push_back(&r);
    }
  }
  json edges = json::array();
  int inside = 0;
  for (const HopCalibration& h : calibrateHops(all, estimates))
  {
    inside += h.prediction_inside;
    edges.push_back({{"from", h.from},
                     {"to", h.to},
                     {"predicted", finiteOrNull(h.predicted)},
                     {"predicted_ci95", interval(h.predicted_ci95_low, h.predicted_ci95_high)},
                     {"attempts", h.measured.n},
                     {"within_margin", h.measured.successes},
                     {"measured", h.measured.rate},
                     {"measured_ci95", interval(h.measured.ci95_low, h.measured.ci95_high)},
                     {"prediction_inside", h.prediction_inside}});
  }
  json plans = json::object();
  for (const Evaluation& e : evaluations)
  {
    if (!e.flown)
    {
      continue;
    }
    const MissionSummary s = summarizeMissions(e.results, e.plan.path);
    plans[toString(e.algorithm)] = {{"path", e.plan.path},
                                    {"predicted", e.plan.path_success_probability},
                                    {"measured_strict", proportionJson(s.strict_success)},
                                    {"measured", proportionJson(s.success)},
                                    {"prediction_inside", s.strict_success.contains(e.plan.path_success_probability)}};
  }
  return {
      {"edges", edges}, {"edges_inside", inside}, {"edges_total", static_cast<int>(edges.size())}, {"plans", plans}};
}

void printCalibration(const json& calibration)
{
  std::fprintf(stderr, "calibration per hop (predicted p vs measured within r, 95%% Wilson):\n");
  for (const json& h : calibration["edges"])
  {
    std::fprintf(stderr, "  %3d -> %-3d predicted %s  measured %.3f [%.3f, %.3f] of %4d  %s\n", h["from"].get<int>(),
                 h["to"].get<int>(),
                 h["predicted"].is_null() ? "  n/a" : std::to_string(h["predicted"].get<double>()).substr(0, 5).c_str(),
                 h["measured"].get<double>(), h["measured_ci95"][0].get<double>(), h["measured_ci95"][1].get<double>(),
                 h["attempts"].get<int>(), h["prediction_inside"].get<bool>() ? "inside" : "OUTSIDE");
  }
  for (const auto& [name, p] : calibration["plans"].items())
  {
    std::fprintf(stderr, "  plan %-6s predicted %.3f  measured strict %.3f [%.3f, %.3f]  %s\n", name.c_str(),
                 p["predicted"].get<double>(), p["measured_strict"]["rate"].get<double>(),
                 p["measured_strict"]["ci95"][0].get<double>(), p["measured_strict"]["ci95"][1].get<double>(),
                 p["prediction_inside"].get<bool>() ? "inside" : "OUTSIDE");
  }
}

/// The comparisons and calibration of one pair's evaluations, with each algorithm's summary under its name.
json pairReport(const std::vector<Evaluation>& evaluations, const std::vector<HopEstimate>& estimates)
{
  json report = json::object();
  for (const Evaluation& e : evaluations)
  {
    report[toString(e.algorithm)] = summaryJson(e);
  }
  json comparisons = json::object();
  const auto find = [&](PlanningAlgorithm a) -> const Evaluation*
  {
    for (const Evaluation& e : evaluations)
    {
      if (e.algorithm == a && e.flown)
      {
        return &e;
      }
    }
    return nullptr;
  };
  const Evaluation* astar = find(PlanningAlgorithm::Astar);
  const Evaluation* r1 = find(PlanningAlgorithm::MdpR1);
  const Evaluation* r2 = find(PlanningAlgorithm::MdpR2);
  if (r1 != nullptr && astar != nullptr)
  {
    comparisons["mdp_r1_minus_astar"] = compare(*r1, *astar);
  }
  if (r2 != nullptr && r1 != nullptr)
  {
    comparisons["mdp_r2_minus_mdp_r1"] = compare(*r2, *r1);
  }
  if (r2 != nullptr && astar != nullptr)
  {
    comparisons["mdp_r2_minus_astar"] = compare(*r2, *astar);
  }
  report["comparisons"] = comparisons;
  report["calibration"] = calibrationJson(evaluations, estimates);
  return report;
}

/// One mission's start and goal state.
struct StartGoal
{
  int start = -1;
  int goal = -1;
};

/// The pairs of a --sweep file: a YAML (or JSON) list of {start: S, goal: G} maps or [S, G] lists, at the top level
/// or under "pairs". Throws std::invalid_argument naming --sweep and the file on a missing file, a bad entry, a
/// state not in the roadmap, or no pair at all.
std::vector<StartGoal> loadSweep(const std::string& path, const Roadmap& roadmap)
{
  const std::string where = "--sweep: '" + path + "'";
  if (!std::filesystem::is_regular_file(path))
  {
    throw std::invalid_argument(where + " does not exist");
  }
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(path);
  }
  catch (const YAML::Exception& e)
  {
    throw std::invalid_argument(where + " is not YAML/JSON: " + e.what());
  }
  const YAML::Node list = root.IsMap() ? root["pairs"] : root;
  std::vector<StartGoal> pairs;
  if (list && !list.IsNull() && !list.IsSequence())
  {
    throw std::invalid_argument(where + " must hold a list of start/goal pairs");
  }
  for (std::size_t i = 0; list && list.IsSequence() && i < list.size(); ++i)
  {
    const YAML::Node item = list[i];
    const std::string entry = where + ": pair " + std::to_string(i);
    StartGoal pair;
    try
    {
      if (item.IsMap() && item["start"] && item["goal"])
      {
        pair = {item["start"].as<int>(), item["goal"].as<int>()};
      }
      else if (item.IsSequence() && item.size() == 2)
      {
        pair = {item[0].as<int>(), item[1].as<int>()};
      }
      else
      {
        throw std::invalid_argument("");
      }
    }
    catch (const std::exception&)
    {
      throw std::invalid_argument(entry + " is not {start: S, goal: G} or [S, G] with integer states");
    }
    for (int state : {pair.start, pair.goal})
    {
      if (!roadmap.hasNode(state))
      {
        throw std::invalid_argument(entry + ": state " + std::to_string(state) + " is not in the roadmap");
      }
    }
    pairs.push_back(pair);
  }
  if (pairs.empty())
  {
    throw std::invalid_argument(where + " has no start/goal pairs");
  }
  return pairs;
}
}  // namespace

int main(int argc, char** argv)
{
  CLI::App app{"Fly N closed-loop missions per algorithm (A*, MDP-R1, MDP-R2) and measure success and time."};
  std::string map_path, roadmap_path, markers_path, json_path, csv_path, algorithms_text = "astar,mdp_r1,mdp_r2";
  std::string cache_dir = defaultTransitionCacheDir();
  int start_id = 0, goal_id = 0, runs = 100, threads = 0, inject_fault_run = -1, trajectory_run = -1;
  std::string trajectory_csv_path;
  std::uint64_t seed = 1;
  bool camera = false, no_cache = false, quiet = false, calibration = false, belief_aware = false, paper = false;
  double start_heading = 0.0, footprint_radius_m = kDefaultFootprintRadiusM;
  double noise_eta = std::nan(""), noise_sigma = std::nan("");
  std::string noise_preset = "default";
  TransitionEstimatorParams params;
  // Table I's 5000 rollouts; the belief-error model's default is the declaration's, like plan's and the planner's
  // (Table I's 0.08 m / 3 s are flags: scripts/evaluate_tables.py, docs/parameters.md).
  params.samples = 5000;
  useCalibratedBeliefModel(&params);
  PlannerParams planner_params;
  bool hop_times_only = false;
  MissionConfig mission;

  app.add_option("--map", map_path, "map_server YAML of the map")->required()->check(CLI::ExistingFile);
  app.add_option(
      "--roadmap", roadmap_path,
      "roadmap YAML (default: <map dir>/<map name>_roadmap.yaml, else one generated for the map and reused)");
  app.add_option(
      "--markers", markers_path,
      "marker map YAML (default: <map dir>/<map name>_markers.yaml, else one generated for the roadmap and reused)");
  std::string sweep_path;
  auto* start_option = app.add_option("--start", start_id, "start state id (or --sweep)");
  auto* goal_option = app.add_option("--goal", goal_id, "goal state id (or --sweep)");
  app.add_option("--sweep", sweep_path,
                 "a YAML/JSON list of start/goal pairs ({start: S, goal: G} or [S, G]): estimate once, then plan "
                 "and fly every pair with every algorithm; the report's \"pairs\" holds one entry per pair");
  app.add_option("--runs", runs, "missions per algorithm")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "base seed: mission i flies with stream i of it, the same for every algorithm")
      ->capture_default_str();
  app.add_option("--threads", threads, "worker threads (0: every core); results do not depend on it")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--json", json_path, "also write the JSON report to this file");
  app.add_option("--csv", csv_path, "write one row per mission to this file");
  app.add_option("--algorithms", algorithms_text, "comma-separated: astar, mdp_r1, mdp_r2")->capture_default_str();
  app.add_flag("--camera", camera,
               "rendered camera + ArUco detector instead of eq. 5-6 observations (~3.5 ms per frame: thousands of "
               "times slower)");
  app.add_option("--start-heading", start_heading, "the drone's true heading at the start state, rad")
      ->capture_default_str();
  // The simulation's own horizon (MissionConfig's; the supervisor's max_mission_time_s stays the executive's 0).
  app.add_option("--max-mission-time", mission.max_mission_time_s, "a mission not done by then is a timeout, s")
      ->capture_default_str();
  DeclaredOptions supervisor_options(app);  // --max-position-std, --recovery-timeout
  supervisor_options.add(mission.supervisor);
  app.add_flag("--initial-belief-error", mission.initial_belief_error,
               "start the EKF off the true pose by an error drawn from its initial covariance (0.1 m, 0.1 rad)");
  app.add_option("--noise", noise_preset,
                 "motion noise of eq. 4 in the simulator, the EKF and the estimator alike: none, default (eta 0.1, "
                 "sigma 0.01), high (eta 0.2, sigma 0.05) or very_high (eta 0.3, sigma 0.1)")
      ->capture_default_str();
  app.add_option("--noise-eta", noise_eta, "eta of eq. 4 for V and w (overrides the preset)");
  app.add_option("--noise-sigma", noise_sigma, "sigma of eq. 4 for V (m/s) and w (rad/s) (overrides the preset)");
  // --samples, --adaptive, --ci-width, --margin (also the missions' per-hop judgement), --belief-*, --ekf-* (the
  // hop start, with --belief-aware); the rest of the estimator follows the missions or has a flag of its own.
  DeclaredOptions estimator_options(app, {"seed", "threads", "dt_s", "time_limit_factor", "ekf_camera_rate_hz"});
  estimator_options.add(params);
  app.add_option("--estimator-seed", params.seed, "base seed of Algorithm 1's rollouts")->capture_default_str();
  app.add_flag("--belief-aware", belief_aware,
               "--belief-model ekf: the EKF inside Algorithm 1's rollouts (the missions' readings, ideal "
               "observations of --markers, walls hiding them, filter)");
  addPaperOption(app, paper);
  estimator_options.add(planner_params);  // --time-half-life
  addHopTimesOnlyOption(app, hop_times_only);
  std::string bundle_dir;
  addCacheOptions(app, footprint_radius_m, cache_dir, no_cache, bundle_dir);
  app.add_flag("--calibration", calibration, "print the calibration table (always in the JSON) on stderr");
  app.add_flag("--quiet", quiet, "no progress on stderr");
  app.add_option("--inject-fault", inject_fault_run, "testing: mission RUN of every algorithm throws after 1 s");
  app.add_option(
      "--trajectory-run", trajectory_run,
      "record mission RUN of every algorithm (truth, belief, std, phase every 0.05 s) into --trajectory-csv");
  app.add_option("--trajectory-csv", trajectory_csv_path, "the file --trajectory-run writes (one row per sample)");
  CLI11_PARSE(app, argc, argv);

  try
  {
    estimator_options.apply();
    supervisor_options.apply();
    const std::vector<PlanningAlgorithm> algorithms = parseAlgorithms(algorithms_text);
    const bool sweep = !sweep_path.empty();
    if (sweep && (*start_option || *goal_option))
    {
      throw std::invalid_argument("--sweep replaces --start and --goal: give one or the other");
    }
    if (!sweep && !(*start_option && *goal_option))
    {
      throw std::invalid_argument("--start and --goal are required (or --sweep FILE)");
    }
    if (sweep && (!csv_path.empty() || trajectory_run >= 0))
    {
      throw std::invalid_argument("--csv and --trajectory-run record one pair's missions: not with --sweep");
    }
    if (!(footprint_radius_m > 0.0))
    {
      throw std::invalid_argument("--footprint-radius must be positive");
    }
    const MissionFiles files =
        missionFiles("evaluate", map_path, roadmap_path, markers_path, footprint_radius_m, bundle_dir, quiet);
    roadmap_path = files.roadmap;
    markers_path = files.markers;
    if (!std::isfinite(start_heading))
    {
      throw std::invalid_argument("--start-heading must be finite");
    }
    applyNoise(noise_preset, noise_eta, noise_sigma, &params, &mission);
    if (belief_aware)
    {
      params.belief_model = BeliefModel::Ekf;
    }
    if (paper)
    {
      applyPaperPreset(app, &params, &hop_times_only);
    }
    params.threads = threads;
    matchPlannerToEstimator(params, hop_times_only, &planner_params);
    mission.margin_m = params.margin_m;
    mission.observations = camera ? ObservationSource::Camera : ObservationSource::Ideal;
    const OccupancyMap map = OccupancyMap::loadFromYaml(map_path);
    const Roadmap roadmap = Roadmap::load(roadmap_path);
    const auto shared_markers = std::make_shared<const MarkerMap>(MarkerMap::loadYaml(markers_path));
    const MarkerMap& markers = *shared_markers;
    if (params.belief_model == BeliefModel::Ekf)
    {
      // The missions' localization chain in every rollout: the same EKF, readings, frame rate and markers.
      EkfRolloutParams& ekf = params.ekf_rollout;
      ekf.markers = shared_markers;
      ekf.walls_hide_markers = true;
      ekf.filter = mission.ekf;
      ekf.odometry_rate_hz = 1.0 / mission.odometry_period_s;
      ekf.camera_rate_hz = 1.0 / mission.camera_period_s;
      ekf.reading_noise_linear_mps = mission.simulator.reading_noise_linear_mps;
      ekf.reading_noise_angular_radps = mission.simulator.reading_noise_angular_radps;
    }
    for (const std::string& error : {params.validate(), planner_params.validate(), mission.validate()})
    {
      if (!error.empty())
      {
        throw std::invalid_argument(error);
      }
    }
    std::vector<StartGoal> pairs;
    if (sweep)
    {
      pairs = loadSweep(sweep_path, roadmap);
    }
    else
    {
      requireRoadmapStates(roadmap, roadmap_path, start_id, goal_id);
      pairs = {{start_id, goal_id}};
    }
    const DistanceFieldChecker checker(map, footprint_radius_m);
    const TransitionCache cache(cache_dir);
    params.supervision.supervisor = mission.supervisor;  // the rollouts fly by the supervisor the missions fly
    ProgressBar estimation_progress("estimating", "hops and phase cells");
    const RoadmapEstimate estimate =
        estimateRoadmap(checker, readFileBytes(map_path), map, roadmap, params, no_cache ? nullptr : &cache,
                        quiet ? std::function<void(std::size_t, std::size_t)>{} : std::ref(estimation_progress));
    for (const std::string& warning : estimate.warnings)
    {
      std::cerr << "evaluate: warning: " << warning << std::endl;
    }
    if (!quiet && estimate.hop_start)
    {
      std::cerr << "evaluate: " << measuredHopStartText(estimate) << std::endl;
    }
    const Planner planner(roadmap, estimate.estimates, planner_params, estimate.phase_risks);

    std::vector<std::vector<Evaluation>> evaluations(pairs.size());  // per pair, per algorithm
    for (std::size_t p = 0; p < pairs.size(); ++p)
    {
      const std::string pair_name =
          sweep ? " (" + std::to_string(pairs[p].start) + " -> " + std::to_string(pairs[p].goal) + ")" : "";
      for (PlanningAlgorithm algorithm : algorithms)
      {
        Evaluation e{algorithm, planner.plan(pairs[p].start, pairs[p].goal, algorithm, start_heading), false, {}, {},
                     {}};
        const std::string refusal =
            minSuccessRefusal(e.plan.predicted_success_probability, mission.supervisor.min_success_probability);
        if (!refusal.empty())  // the executive's rule (--min-success)
        {
          e.plan.worth_flying = false;
          e.plan.message = refusal;
        }
        if (!e.plan.worth_flying)
        {
          std::cerr << "evaluate: " << toString(algorithm) << pair_name << ": " << e.plan.message << " (not flown)"
                    << std::endl;
        }
        else
        {
          e.mission = missionPlanFor(roadmap, e.plan, estimate.estimates, start_heading);
          e.flown = true;
          e.results.resize(runs);
          e.seeds.resize(runs);
          for (int i = 0; i < runs; ++i)
          {
            e.seeds[i] = RandomSource::streamSeed(seed, static_cast<std::uint64_t>(i));
          }
        }
        evaluations[p].push_back(std::move(e));
      }
    }

    // Every (pair, algorithm, run) is one task; each mission has its own seed, so the order does not matter.
    struct Task
    {
      std::size_t pair, algorithm;
      int run;
    };
    std::vector<Task> tasks;
    for (std::size_t p = 0; p < evaluations.size(); ++p)
    {
      for (std::size_t a = 0; a < evaluations[p].size(); ++a)
      {
        for (int i = 0; evaluations[p][a].flown && i < runs; ++i)
        {
          tasks.push_back({p, a, i});
        }
      }
    }
    const MissionWorld world{&map, &checker, &markers, &planner};  // the planner: live re-planning
    ProgressBar mission_progress("flying", "missions");
    std::atomic<std::size_t> done{0};
    const auto start_time = std::chrono::steady_clock::now();
    parallelFor(tasks.size(), threads,
                [&](std::size_t t)
                {
                  Evaluation& e = evaluations[tasks[t].pair][tasks[t].algorithm];
                  const int run = tasks[t].run;
                  MissionStepHook hook;
                  if (run == inject_fault_run)
                  {
                    hook = [](double time_s)
                    {
                      if (time_s >= 1.0)
                      {
                        throw std::runtime_error("injected by --inject-fault");
                      }
                    };
                  }
                  MissionConfig config = mission;
                  if (run == trajectory_run)  // one mission to look into, step by step
                  {
                    config.record_trajectory = true;
                    config.record_period_s = config.dt_s;
                  }
                  e.results[run] = runMission(config, e.mission, world, e.seeds[run], hook);
                  const std::size_t finished = ++done;
                  if (!quiet)
                  {
                    mission_progress(finished, tasks.size());
                  }
                });
    const double flying_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();

    json report = {{"map", map_path},
                   {"roadmap", roadmap_path},
                   {"markers", markers_path},
                   {"runs", runs},
                   {"seed", seed},
                   {"observations", camera ? "camera_detector" : "ideal_eq5_eq6"},
                   {"belief_aware_estimation", params.belief_model == BeliefModel::Ekf},
                   {"paper_preset", paper},
                   {"belief_model", toString(params.belief_model)},
                   {"estimation",
                    {{"hops", estimate.estimates.size()},
                     {"samples", params.samples},
                     {"adaptive", params.adaptive},
                     {"seed", params.seed},
                     {"margin_m", params.margin_m},
                     {"from_cache", estimate.from_cache},
                     {"cache_file", estimate.cache_file},
                     {"estimation_time_s", estimate.estimation_time_s},
                     {"estimation_error",
                      {{"position_std_m", params.estimation_error.position_std_m},
                       {"heading_std_rad", params.estimation_error.heading_std_rad},
                       {"correlation_time_s", params.estimation_error.correlation_time_s}}},
                     {"time_half_life_s", planner_params.time_half_life_s},
                     {"turns_priced", planner_params.price_turns},
                     {"belief_model", toString(params.belief_model)},
                     {"time_limit_factor", params.time_limit_factor},
                     {"noise_mode", toString(params.noise.mode)},
                     {"ekf_rollout", params.belief_model == BeliefModel::Ekf
                                         ? json{{"initial_position_std_m", params.ekf_rollout.initial_position_std_m},
                                                {"initial_heading_std_rad", params.ekf_rollout.initial_heading_std_rad},
                                                {"warmup_s", params.ekf_rollout.warmup_s},
                                                {"camera_rate_hz", params.ekf_rollout.camera_rate_hz}}
                                         : json(nullptr)},
                     {"noise",
                      {{"eta_v", params.noise.eta_v},
                       {"eta_w", params.noise.eta_w},
                       {"sigma_v", params.noise.sigma_v},
                       {"sigma_w", params.noise.sigma_w}}}}},
                   {"mission",
                    {{"max_mission_time_s", mission.max_mission_time_s},
                     {"max_position_std_m", mission.supervisor.max_position_std_m},
                     {"localization_recovery_timeout_s", mission.supervisor.localization_recovery_timeout_s},
                     {"min_hop_timeout_s", mission.supervisor.follower.min_hop_timeout_s},
                     {"final_settle_s", mission.supervisor.final_settle_s},
                     {"camera_period_s", mission.camera_period_s},
                     {"initial_belief_error", mission.initial_belief_error},
                     {"dt_s", mission.dt_s},
                     {"start_heading_rad", start_heading}}},
                   {"flying_time_s", flying_s},
                   {"missions_per_s", flying_s > 0 ? tasks.size() / flying_s : 0.0}};
    if (params.belief_model ==
        BeliefModel::Ekf)  // the hop start as the estimate flew it: the measured values in mode measured
    {
      report["estimation"]["ekf_rollout"].update(ekfHopStartJson(params.ekf_rollout, estimate));
    }
    if (sweep)
    {
      report["sweep"] = sweep_path;
      report["pairs"] = json::array();
      for (std::size_t p = 0; p < pairs.size(); ++p)
      {
        json entry = {{"start", pairs[p].start}, {"goal", pairs[p].goal}};
        entry.update(pairReport(evaluations[p], estimate.estimates));
        report["pairs"].push_back(entry);
      }
    }
    else
    {
      report["start"] = start_id;
      report["goal"] = goal_id;
      report.update(pairReport(evaluations[0], estimate.estimates));
    }
    for (std::size_t p = 0; calibration && p < pairs.size(); ++p)
    {
      printCalibration(sweep ? report["pairs"][p]["calibration"] : report["calibration"]);
    }

    if (!csv_path.empty())
    {
      std::ofstream csv(csv_path);
      csv << "algorithm,run,seed,outcome,reason,time_s,final_position_error_m,final_heading_error_rad,reattachments,"
             "hops,strict_success,path\n";
      for (const Evaluation& e : evaluations[0])
      {
        for (int i = 0; e.flown && i < runs; ++i)
        {
          const MissionResult& r = e.results[i];
          csv << toString(e.algorithm) << ',' << i << ',' << e.seeds[i] << ',' << toString(r.outcome) << ','
              << csvField(r.reason) << ',' << r.time_s << ',' << r.final_position_error_m << ','
              << r.final_heading_error_rad << ',' << r.reattachments << ',' << r.hops.size() << ','
              << (r.strictSuccess(e.plan.path) ? 1 : 0) << ',' << joinPath(r.visited_states) << '\n';
        }
      }
      if (!csv)
      {
        throw std::runtime_error("--csv: cannot write '" + csv_path + "'");
      }
    }
    if (trajectory_run >= 0 && !trajectory_csv_path.empty())
    {
      std::ofstream csv(trajectory_csv_path);
      csv << "algorithm,run,time_s,truth_x,truth_y,truth_theta,belief_x,belief_y,belief_theta,position_std_m,phase\n";
      for (const Evaluation& e : evaluations[0])
      {
        if (!e.flown || trajectory_run >= runs)
        {
          continue;
        }
        for (const MissionSample& sample : e.results[trajectory_run].trajectory)
        {
          csv << toString(e.algorithm) << ',' << trajectory_run << ',' << sample.time_s << ',' << sample.truth.x << ','
              << sample.truth.y << ',' << sample.truth.theta << ',' << sample.belief.x << ',' << sample.belief.y << ','
              << sample.belief.theta << ',' << sample.position_std_m << ',' << toString(sample.phase) << '\n';
        }
      }
      if (!csv)
      {
        throw std::runtime_error("--trajectory-csv: cannot write '" + trajectory_csv_path + "'");
      }
    }
    const std::string text = report.dump(2);
    if (!json_path.empty())
    {
      std::ofstream out(json_path);
      out << text << '\n';
      if (!out)
      {
        throw std::runtime_error("--json: cannot write '" + json_path + "'");
      }
    }
    std::cout << text << std::endl;
    return 0;
  }
  catch (const std::exception& e)  // bad flags, files, ids, unreachable goals, invalid settings
  {
    std::cerr << "evaluate: error: " << e.what() << std::endl;
    return 2;
  }
}
