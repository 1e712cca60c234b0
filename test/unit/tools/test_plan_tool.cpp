// The plan tool as a user runs it: JSON fields, the cache reused by a second run (a restart), --no-cache, a
// corrupt cache entry recomputed with a warning, --write-transitions, --export-mdp, --transitions (a learned file
// planned with, a file of another roadmap refused), and errors naming the id.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "temp_dir.h"
#include "tool_runner.h"
#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"
#include "uav_mdp_nav/core/learning/hop_attempts.h"
#include "uav_mdp_nav/core/learning/learned_transitions.h"

namespace
{
using uav_mdp_nav::test::freshTestDirectory;
using uav_mdp_nav::test::ToolRun;
namespace core = uav_mdp_nav::core;

ToolRun runPlan(const std::string& args)
{
  const std::string maps = std::string(UAV_SOURCE_DIR) + "/maps/";
  return uav_mdp_nav::test::runTool("plan", "--map " + maps + "paper_room.yaml --roadmap " + maps +
                                                "paper_room_roadmap.yaml --samples 40 --threads 1 " + args);
}
}  // namespace

TEST(PlanTool, AllAlgorithmsAsJsonAndTheCacheIsReusedAfterARestart)
{
  const std::string cache = freshTestDirectory("cache");
  const ToolRun first = runPlan("--start 10 --goal 14 --algorithm all --json --cache-dir " + cache);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const nlohmann::json report = nlohmann::json::parse(first.out);
  EXPECT_FALSE(report["estimation"]["from_cache"].get<bool>());
  EXPECT_GT(report["estimation_time_s"].get<double>(), 0.0);
  EXPECT_EQ(report["estimation"]["hops"].get<int>(), 84);
  // Progress, plain lines (not a TTY): 84 hops; their phases are flown on from the hops' arrivals (EKF belief, the
  // default), so there are no phase cells of their own.
  EXPECT_NE(first.err.find("84/84 hops and phase cells"), std::string::npos) << first.err;
  for (const char* algorithm : {"astar", "mdp_r1", "mdp_r2"})
  {
    const nlohmann::json& result = report["results"][algorithm];
    ASSERT_TRUE(result.is_object()) << algorithm;
    const auto path = result["path"].get<std::vector<int>>();
    ASSERT_GE(path.size(), 2u) << algorithm;
    EXPECT_EQ(path.front(), 10);
    EXPECT_EQ(path.back(), 14);
    EXPECT_EQ(result["edge_probabilities"].size(), path.size() - 1);
    EXPECT_EQ(result["policy"].size(), 28u);
    EXPECT_EQ(result["policy"]["14"].get<int>(), -1);
    EXPECT_GT(result["path_nominal_time_s"].get<double>(), 0.0);
    EXPECT_TRUE(result.contains("solve_time_s"));
  }
  EXPECT_GE(report["results"]["mdp_r1"]["path_success_probability"].get<double>(),
            report["results"]["astar"]["path_success_probability"].get<double>());

  const ToolRun second = runPlan("--start 10 --goal 14 --algorithm mdp_r1 --json --cache-dir " + cache);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const nlohmann::json again = nlohmann::json::parse(second.out);
  EXPECT_TRUE(again["estimation"]["from_cache"].get<bool>());
  EXPECT_EQ(again["path"], report["results"]["mdp_r1"]["path"]);  // one algorithm: fields at the top level
  EXPECT_EQ(again["path_success_probability"], report["results"]["mdp_r1"]["path_success_probability"]);

  // Another seed is another key; --no-cache neither reads nor writes.
  const ToolRun other_seed = runPlan("--start 10 --goal 14 --seed 2 --json --cache-dir " + cache);
  EXPECT_FALSE(nlohmann::json::parse(other_seed.out)["estimation"]["from_cache"].get<bool>());
  EXPECT_NE(nlohmann::json::parse(other_seed.out)["estimation"]["cache_key"], report["estimation"]["cache_key"]);
  const ToolRun uncached = runPlan("--start 10 --goal 14 --json --no-cache --cache-dir " + cache);
  EXPECT_FALSE(nlohmann::json::parse(uncached.out)["estimation"]["from_cache"].get<bool>());

  // A corrupt entry: a warning, then a fresh estimate that replaces it.
  const std::string file = report["estimation"]["cache_file"].get<std::string>();
  std::ofstream(file) << "{\"schema\": \"uav_mdp_nav/transition_cache\", \"hops\": [";
  const ToolRun recovered = runPlan("--start 10 --goal 14 --json --cache-dir " + cache);
  ASSERT_EQ(recovered.exit_code, 0) << recovered.err;
  EXPECT_NE(recovered.err.find("warning"), std::string::npos) << recovered.err;
  EXPECT_NE(recovered.err.find(file), std::string::npos) << recovered.err;
  EXPECT_FALSE(nlohmann::json::parse(recovered.out)["estimation"]["from_cache"].get<bool>());
  EXPECT_TRUE(
      nlohmann::json::parse(runPlan("--start 10 --goal 14 --json --cache-dir " + cache).out)["estimation"]["from_cache"]
          .get<bool>());
  std::filesystem::remove_all(cache);
}

TEST(PlanTool, WritesTransitionsAndTheMdp)
{
  const std::string dir = freshTestDirectory("files");
  std::filesystem::create_directories(dir);
  const ToolRun run = runPlan("--start 0 --goal 15 --algorithm mdp_r2 --no-cache --write-transitions " + dir +
                              "/rm.yaml --export-mdp " + dir + "/mdp.json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream mdp_file(dir + "/mdp.json");
  const nlohmann::json mdp = nlohmann::json::parse(mdp_file);
  EXPECT_EQ(mdp["schema"], "uav_mdp_nav/mdp");
  EXPECT_EQ(mdp["num_states"].get<int>(), 29);             // 28 states + FAIL
  EXPECT_EQ(mdp["reward"]["name"], "R2_time_discounted");  // R2 as the planner solves it
  EXPECT_EQ(mdp["reward"]["time_half_life_s"].get<double>(), 240.0);
  std::ifstream roadmap_file(dir + "/rm.yaml");
  const std::string text((std::istreambuf_iterator<char>(roadmap_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("transitions:"), std::string::npos);
  EXPECT_NE(text.find("{from: 8, to: 12, probability: "), std::string::npos);
  std::filesystem::remove_all(dir);
}

/// The hop from -> to made to fail 19 times in 20 (every failure a collision).
void makeHopFail(std::vector<core::HopEstimate>* estimates, int from, int to)
{
  for (core::HopEstimate& e : *estimates)
  {
    if (e.from == from && e.to == to)
    {
      e.probability = 0.05;
      e.ci95_low = 0.01;
      e.ci95_high = 0.2;
      e.samples = 20;
      e.successes = 1;
      e.collisions = 19;
      e.misses = e.lost_localization = e.timeouts = 0;
      e.reattached.clear();
      return;
    }
  }
  FAIL() << "no hop " << from << " -> " << to;
}

TEST(PlanTool, PlansWithALearnedTransitionsFile)
{
  const std::string dir = freshTestDirectory("learned");
  std::filesystem::create_directories(dir);
  const std::string estimated = dir + "/estimated.yaml";
  const ToolRun run =
      runPlan("--start 0 --goal 15 --algorithm mdp_r1 --json --no-cache --write-transitions " + estimated);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json plan = nlohmann::json::parse(run.out);
  const auto path = plan["path"].get<std::vector<int>>();
  ASSERT_GE(path.size(), 3u);

  // The file as written: the same plan, no estimate.
  ToolRun again = runPlan("--start 0 --goal 15 --algorithm mdp_r1 --json --no-cache --transitions " + estimated);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  nlohmann::json replanned = nlohmann::json::parse(again.out);
  EXPECT_EQ(replanned["path"], plan["path"]);
  EXPECT_NEAR(replanned["path_success_probability"].get<double>(), plan["path_success_probability"].get<double>(),
              1e-9);
  EXPECT_EQ(replanned["estimation_time_s"].get<double>(), 0.0);
  EXPECT_EQ(replanned["transitions_file"]["hops"].get<int>(), 84);
  EXPECT_TRUE(replanned["transitions_file"]["learned_attempts"].is_null());
  EXPECT_NE(again.err.find("transitions from " + estimated + " (84 hops)"), std::string::npos) << again.err;

  // Flights found the policy's first hop failing: the plan goes round it, with the file's probabilities.
  core::PhaseRisks risks;
  std::vector<core::HopEstimate> learned = core::loadRoadmapTransitions(estimated, &risks);
  makeHopFail(&learned, path[0], path[1]);
  const std::string posterior = dir + "/posterior.yaml";
  const core::Roadmap roadmap = core::Roadmap::load(estimated);
  core::savePosteriorTransitions(posterior, roadmap, learned, risks,
                                 {core::posteriorProvenanceLine(estimated, 20, 12), "  flight.bag"});
  again = runPlan("--start 0 --goal 15 --algorithm mdp_r1 --json --no-cache --transitions " + posterior);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("transitions from " + posterior + " (84 hops, learned from 12 attempts)"), std::string::npos)
      << again.err;
  replanned = nlohmann::json::parse(again.out);
  EXPECT_EQ(replanned["transitions_file"]["learned_attempts"].get<int>(), 12);
  const auto detour = replanned["path"].get<std::vector<int>>();
  ASSERT_GE(detour.size(), 2u);
  EXPECT_EQ(detour.front(), 0);
  EXPECT_EQ(detour.back(), 15);
  for (std::size_t k = 0; k + 1 < detour.size(); ++k)
  {
    EXPECT_FALSE(detour[k] == path[0] && detour[k + 1] == path[1]) << "the failing hop is still flown";
    for (const core::HopEstimate& e : learned)
    {
      if (e.from == detour[k] && e.to == detour[k + 1])
      {
        EXPECT_DOUBLE_EQ(replanned["edge_probabilities"][k].get<double>(), e.probability) << k;
      }
    }
  }
  EXPECT_LT(replanned["path_success_probability"].get<double>(),
            plan["path_success_probability"].get<double>() + 1e-12);
  EXPECT_GT(replanned["path_success_probability"].get<double>(), 0.05);
  std::filesystem::remove_all(dir);
}

TEST(PlanTool, ATransitionsFileOfAnotherRoadmapIsRefused)
{
  const std::string dir = freshTestDirectory("mismatch");
  std::filesystem::create_directories(dir);
  const std::string estimated = dir + "/estimated.yaml";
  ASSERT_EQ(runPlan("--start 0 --goal 15 --algorithm astar --no-cache --write-transitions " + estimated).exit_code, 0);
  core::PhaseRisks risks;
  const std::vector<core::HopEstimate> estimates = core::loadRoadmapTransitions(estimated, &risks);
  const core::Roadmap roadmap = core::Roadmap::load(estimated);

  // State 3 moved by 2 mm.
  core::Roadmap moved(roadmap.frameId());
  for (const core::RoadmapNode& n : roadmap.nodes())
  {
    moved.addNode(n.id, n.x + (n.id == 3 ? 0.002 : 0.0), n.y);
  }
  for (const core::RoadmapEdge& e : roadmap.edges())
  {
    moved.addEdge(e.from, e.to);
  }
  const std::string other = dir + "/moved.yaml";
  core::saveRoadmapWithTransitions(other, moved, estimates, risks);
  ToolRun run = runPlan("--start 0 --goal 15 --no-cache --transitions " + other);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("transitions file '" + other + "' is for another roadmap: it has state 3 at"),
            std::string::npos)
      << run.err;

  // A hop of the roadmap without its estimate.
  std::vector<core::HopEstimate> fewer = estimates;
  const core::HopEstimate dropped = fewer.back();
  fewer.pop_back();
  const std::string lacking = dir + "/lacking.yaml";
  core::saveRoadmapWithTransitions(lacking, roadmap, fewer, risks);
  run = runPlan("--start 0 --goal 15 --no-cache --transitions " + lacking);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("transitions file '" + lacking + "' has no estimate of hop " + std::to_string(dropped.from) +
                         " -> " + std::to_string(dropped.to)),
            std::string::npos)
      << run.err;

  run = runPlan("--start 0 --goal 15 --no-cache --transitions " + estimated + " --write-transitions " + dir +
                "/again.yaml");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--transitions plans with a file's estimates"), std::string::npos) << run.err;
  std::filesystem::remove_all(dir);
}

TEST(PlanTool, BadRequestsNameTheProblem)
{
  ToolRun run = runPlan("--start 99 --goal 15 --no-cache");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--start: state 99 is not in the roadmap"), std::string::npos) << run.err;
  run = runPlan("--start 0 --goal 15 --algorithm dijkstra --no-cache");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--algorithm"), std::string::npos) << run.err;
  run = runPlan("--start 0 --goal 15 --belief-model gauss_markov --belief-position-std -1 --no-cache");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("position_std_m"), std::string::npos) << run.err;
  run = runPlan("--start 0 --goal 15 --time-half-life 0 --no-cache");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("time_half_life_s"), std::string::npos) << run.err;
  // R2 however dear time is: it still answers a reachable goal (the time cost of eq. 11 refused it).
  run = runPlan("--start 0 --goal 24 --algorithm mdp_r2 --time-half-life 1 --json --no-cache");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  EXPECT_TRUE(report["worth_flying"].get<bool>());
  EXPECT_EQ(report["path"].front(), 0);
  EXPECT_EQ(report["path"].back(), 24);
  EXPECT_GT(report["predicted_success_probability"].get<double>(), 0.0);
}

// A goal no roadmap path reaches is named before the estimate (which would take minutes on a large roadmap).
TEST(PlanTool, AGoalInAnotherRoadmapComponentIsRefusedBeforeEstimating)
{
  const std::string maps = std::string(UAV_SOURCE_DIR) + "/maps/";
  const std::string dir = uav_mdp_nav::test::freshTestDirectory("apart");
  {
    std::ofstream roadmap(dir + "/apart.yaml");
    roadmap << "frame_id: map\nnodes:\n  - {id: 0, x: 0.0, y: 0.0}\n  - {id: 1, x: 1.0, y: 4.0}\n"
            << "  - {id: 2, x: 0.5, y: 0.0}\nedges:\n  - {from: 0, to: 2, length_m: 0.5}\n";
  }
  const ToolRun run = uav_mdp_nav::test::runTool("plan", "--map " + maps + "paper_room.yaml --roadmap " + dir +
                                                             "/apart.yaml --start 0 --goal 1 --no-cache --markers " +
                                                             maps + "paper_room_markers.yaml --samples 100000");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("apart.yaml: goal state 1 is unreachable from start state 0: both lie in the free-space "
                         "region"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("different components of the roadmap"), std::string::npos) << run.err;
}

TEST(PlanTool, EkfBeliefModelWithTheMarkerMap)
{
  const std::string maps = std::string(UAV_SOURCE_DIR) + "/maps/";
  const std::string cache = freshTestDirectory("ekf");
  const ToolRun ekf = runPlan("--start 10 --goal 14 --algorithm mdp_r1 --json --belief-model ekf --markers " + maps +
                              "paper_room_markers.yaml --cache-dir " + cache);
  ASSERT_EQ(ekf.exit_code, 0) << ekf.err;
  const nlohmann::json report = nlohmann::json::parse(ekf.out);
  EXPECT_EQ(report["estimation"]["belief_model"], "ekf");
  EXPECT_EQ(report["estimation"]["ekf_rollout"]["marker_count"].get<int>(), 22);
  EXPECT_TRUE(report["estimation"]["ekf_rollout"]["walls_hide_markers"].get<bool>());
  EXPECT_EQ(report["path"].front().get<int>(), 10);
  EXPECT_EQ(report["path"].back().get<int>(), 14);
  EXPECT_GT(report["path_success_probability"].get<double>(), 0.9);  // the markers keep the belief close

  // Another belief model, or walls that no longer hide markers, is another cache key.
  const ToolRun gauss_markov = runPlan("--start 10 --goal 14 --json --belief-model gauss_markov --cache-dir " + cache);
  ASSERT_EQ(gauss_markov.exit_code, 0) << gauss_markov.err;
  EXPECT_EQ(nlohmann::json::parse(gauss_markov.out)["estimation"]["belief_model"], "gauss_markov");
  EXPECT_NE(nlohmann::json::parse(gauss_markov.out)["estimation"]["cache_key"], report["estimation"]["cache_key"]);
  const ToolRun see_through = runPlan("--start 10 --goal 14 --json --belief-model ekf --no-occlusion --markers " +
                                      maps + "paper_room_markers.yaml --cache-dir " + cache);
  ASSERT_EQ(see_through.exit_code, 0) << see_through.err;
  EXPECT_NE(nlohmann::json::parse(see_through.out)["estimation"]["cache_key"], report["estimation"]["cache_key"]);

  const ToolRun no_markers = runPlan("--start 10 --goal 14 --belief-model ekf --no-cache --markers /nonexistent.yaml");
  EXPECT_EQ(no_markers.exit_code, 2);
  EXPECT_NE(no_markers.err.find("--markers: file '/nonexistent.yaml' does not exist"), std::string::npos)
      << no_markers.err;
  // No marker map beside the map: one is generated for the roadmap (not planned on dead reckoning), and with no
  // roadmap either, both; the next run reuses them. (An unknown goal ends each run before the estimate.)
  const std::string dir = freshTestDirectory("no_markers");
  std::filesystem::copy_file(maps + "paper_room.yaml", dir + "/room.yaml");
  std::filesystem::copy_file(maps + "paper_room.pgm", dir + "/paper_room.pgm");
  const std::string own_map = "--map " + dir + "/room.yaml --bundle-dir " + dir + "/generated --start 10 --goal 9999 ";
  const ToolRun beside =
      uav_mdp_nav::test::runTool("plan", own_map + "--roadmap " + maps + "paper_room_roadmap.yaml --no-cache");
  EXPECT_EQ(beside.exit_code, 2);
  EXPECT_NE(beside.err.find("--goal: state 9999 is not in the roadmap"), std::string::npos) << beside.err;
  EXPECT_NE(beside.err.find("no marker map beside it: generated in " + dir + "/generated/"), std::string::npos)
      << beside.err;
  const ToolRun neither = uav_mdp_nav::test::runTool("plan", own_map + "--no-cache");
  EXPECT_NE(neither.err.find("no roadmap nor marker map beside it: generated in"), std::string::npos) << neither.err;
  const ToolRun again = uav_mdp_nav::test::runTool("plan", own_map + "--no-cache");
  EXPECT_NE(again.err.find("no roadmap nor marker map beside it: reused in"), std::string::npos) << again.err;
  std::filesystem::remove_all(dir);
  const ToolRun unknown = runPlan("--start 10 --goal 14 --belief-model kalman --no-cache");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("--belief-model"), std::string::npos) << unknown.err;
  const ToolRun bad_rate = runPlan("--start 10 --goal 14 --belief-model ekf --camera-rate 0 --no-cache --markers " +
                                   maps + "paper_room_markers.yaml");
  EXPECT_EQ(bad_rate.exit_code, 2);
  EXPECT_NE(bad_rate.err.find("camera_rate_hz"), std::string::npos) << bad_rate.err;
  const ToolRun bad_map =
      runPlan("--start 10 --goal 14 --belief-model ekf --no-cache --markers " + maps + "paper_room.yaml");
  EXPECT_EQ(bad_map.exit_code, 2);
  EXPECT_NE(bad_map.err.find("paper_room.yaml"), std::string::npos) << bad_map.err;
}

// --ekf-hop-start measured: the JSON reports the measured hop start and the stds flown (the measured ones); a cache
// hit reports the same; bad values are named.
TEST(PlanTool, EkfMeasuredHopStart)
{
  const std::string maps = std::string(UAV_SOURCE_DIR) + "/maps/";
  const std::string cache = freshTestDirectory("hop_start");
  const std::string flags =
      "--start 10 --goal 14 --algorithm mdp_r1 --json --belief-model ekf "
      "--ekf-hop-start measured --markers " +
      maps + "paper_room_markers.yaml --cache-dir " + cache;
  const ToolRun first = runPlan(flags);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const nlohmann::json ekf = nlohmann::json::parse(first.out)["estimation"]["ekf_rollout"];
  EXPECT_EQ(ekf["hop_start"], "measured");
  const nlohmann::json& measured = ekf["measured_hop_start"];
  ASSERT_TRUE(measured.is_object()) << ekf.dump();
  EXPECT_EQ(measured["hops"].get<int>(), 84);
  EXPECT_GT(measured["offset_position_std_m"].get<double>(), 0.01);
  // The hop starts anchored on the belief: its offset is the belief's measured one.
  EXPECT_TRUE(ekf["belief_anchored_start"].get<bool>());
  EXPECT_EQ(ekf["start_offset_position_std_m"], measured["belief_offset_position_std_m"]);
  EXPECT_EQ(ekf["initial_heading_std_rad"], measured["belief_heading_std_rad"]);
  const ToolRun again = runPlan(flags);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const nlohmann::json estimation = nlohmann::json::parse(again.out)["estimation"];
  EXPECT_TRUE(estimation["from_cache"].get<bool>());
  EXPECT_EQ(estimation["ekf_rollout"]["measured_hop_start"]["offset_position_std_m"],
            measured["offset_position_std_m"]);

  const ToolRun fixed = runPlan(
      "--start 10 --goal 14 --json --belief-model ekf --ekf-hop-start fixed --no-cache "
      "--markers " +
      maps + "paper_room_markers.yaml --ekf-start-offset-position-std 0.03");
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  const nlohmann::json fixed_ekf = nlohmann::json::parse(fixed.out)["estimation"]["ekf_rollout"];
  EXPECT_EQ(fixed_ekf["hop_start"], "fixed");
  EXPECT_EQ(fixed_ekf["start_offset_position_std_m"].get<double>(), 0.03);
  EXPECT_TRUE(fixed_ekf["measured_hop_start"].is_null());

  const ToolRun bad_mode = runPlan(
      "--start 10 --goal 14 --belief-model ekf --no-cache --ekf-hop-start calibrated "
      "--markers " +
      maps + "paper_room_markers.yaml");
  EXPECT_NE(bad_mode.exit_code, 0);
  EXPECT_NE(bad_mode.err.find("--ekf-hop-start"), std::string::npos) << bad_mode.err;
  const ToolRun negative = runPlan("--start 10 --goal 14 --belief-model ekf --no-cache --markers " + maps +
                                   "paper_room_markers.yaml --ekf-start-offset-heading-std -0.1");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("start_offset_heading_std_rad"), std::string::npos) << negative.err;
}

// The calibrated default: the EKF in the rollouts with the measured hop start, the marker map beside the map.
TEST(PlanTool, TheDefaultBeliefModelIsTheCalibratedOne)
{
  const ToolRun run = runPlan("--start 10 --goal 14 --algorithm mdp_r1 --json --no-cache");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json estimation = nlohmann::json::parse(run.out)["estimation"];
  EXPECT_EQ(estimation["belief_model"], "ekf");
  EXPECT_EQ(estimation["ekf_rollout"]["hop_start"], "measured");
  EXPECT_EQ(estimation["ekf_rollout"]["markers"], std::string(UAV_SOURCE_DIR) + "/maps/paper_room_markers.yaml");
  EXPECT_TRUE(estimation["ekf_rollout"]["measured_hop_start"].is_object());
}

TEST(PlanTool, ThePaperPresetAndTheNoiseLevels)
{
  const ToolRun paper = runPlan("--start 10 --goal 14 --json --no-cache --paper --noise very_high");
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  const nlohmann::json report = nlohmann::json::parse(paper.out);
  EXPECT_EQ(report["estimation"]["belief_model"], "exact");
  EXPECT_TRUE(report["estimation"]["paper_preset"].get<bool>());
  EXPECT_EQ(report["estimation"]["noise_mode"], "per_rollout");
  EXPECT_EQ(report["estimation"]["time_limit_factor"].get<double>(), 1.0);
  EXPECT_FALSE(report["estimation"]["turns_priced"].get<bool>());
  const ToolRun conflict = runPlan("--start 10 --goal 14 --paper --noise-mode per_step");
  EXPECT_EQ(conflict.exit_code, 2);
  EXPECT_NE(conflict.err.find("--paper sets --noise-mode"), std::string::npos) << conflict.err;
  const ToolRun unknown = runPlan("--start 10 --goal 14 --noise loud");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("--noise must be none, default, high or very_high, got 'loud'"), std::string::npos)
      << unknown.err;
}

TEST(PlanTool, AnApproachIsPricedLikeAHopOrRefusedWhenBlocked)
{
  const std::string cache = freshTestDirectory("cache");
  const ToolRun plain = runPlan("--start 0 --goal 6 --algorithm mdp_r1 --json --cache-dir " + cache);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const nlohmann::json without = nlohmann::json::parse(plain.out);
  EXPECT_FALSE(without.contains("approach"));
  // 0.4 m north of state 6 (1.2, 1.0), open space.
  const ToolRun priced =
      runPlan("--start 0 --goal 6 --algorithm mdp_r1 --json --approach-xy 1.2,1.4 --cache-dir " + cache);
  ASSERT_EQ(priced.exit_code, 0) << priced.err;
  const nlohmann::json with = nlohmann::json::parse(priced.out);
  const double p = with["approach"]["probability"].get<double>();
  EXPECT_EQ(with["approach"]["from_state"].get<int>(), 6);
  EXPECT_NEAR(with["approach"]["distance_m"].get<double>(), 0.4, 1e-9);
  EXPECT_EQ(with["approach"]["samples"].get<int>(), 40);
  EXPECT_GT(p, 0.9);
  EXPECT_DOUBLE_EQ(with["predicted_success_probability"].get<double>(),
                   without["predicted_success_probability"].get<double>() * p);
  EXPECT_GT(with["predicted_time_s"].get<double>(), without["predicted_time_s"].get<double>());
  EXPECT_EQ(with["path"], without["path"]);
  // Through the central wall from state 15: refused, naming the flag and why.
  const ToolRun blocked = runPlan("--start 0 --goal 15 --algorithm mdp_r1 --approach-xy 0.5,2.2 --cache-dir " + cache);
  EXPECT_EQ(blocked.exit_code, 2);
  EXPECT_NE(blocked.err.find("--approach-xy: the approach from state 15"), std::string::npos) << blocked.err;
  EXPECT_NE(blocked.err.find("blocked"), std::string::npos) << blocked.err;
  std::filesystem::remove_all(cache);
}
