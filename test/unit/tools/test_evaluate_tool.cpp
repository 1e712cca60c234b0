// The evaluate tool as a user runs it: JSON fields present and consistent (rates sum to 1, intervals contain their
// rates, comparisons and calibration), CSV rows = runs, same seed -> same report on any thread count, a faulting
// run counted with its reason without losing the others, bad flags, files and ids named; a --sweep flies what the
// single-pair runs fly on one estimate, --noise very_high and the --paper preset set what they say.
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "temp_dir.h"
#include "tool_runner.h"

namespace
{
using uav_mdp_nav::test::freshTestDirectory;
using uav_mdp_nav::test::ToolRun;

const std::string kMaps = std::string(UAV_SOURCE_DIR) + "/maps/";

/// paper_room with few samples and runs; the cache in a private directory, shared by the tests of this file.
ToolRun runEvaluate(const std::string& args)
{
  static const std::string cache = freshTestDirectory("cache");
  return uav_mdp_nav::test::runTool(
      "evaluate", "--map " + kMaps + "paper_room.yaml --samples 200 --cache-dir " + cache + " " + args);
}

void expectInside(const nlohmann::json& interval, double value, const std::string& what)
{
  ASSERT_TRUE(interval.is_array()) << what;
  EXPECT_LE(interval[0].get<double>(), value + 1e-12) << what;
  EXPECT_GE(interval[1].get<double>(), value - 1e-12) << what;
}

/// A run that failed on bad input: a non-zero exit (2 from evaluate, CLI11's own for its checks), the error naming
/// `text`, nothing on stdout.
void expectError(const ToolRun& run, const std::string& text)
{
  EXPECT_NE(run.exit_code, 0) << text;
  EXPECT_NE(run.err.find(text), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

/// Everything in a report that does not depend on wall time.
nlohmann::json withoutTimings(nlohmann::json report)
{
  report.erase("flying_time_s");
  report.erase("missions_per_s");
  report["estimation"].erase("from_cache");
  report["estimation"].erase("estimation_time_s");
  return report;
}
}  // namespace

TEST(EvaluateTool, JsonFieldsAreConsistentAndTheCsvHasARowPerRun)
{
  const std::string dir = freshTestDirectory("files");
  const ToolRun run = runEvaluate("--start 10 --goal 14 --runs 20 --threads 2 --calibration --csv " + dir +
                                  "/runs.csv --json " + dir + "/report.json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  std::ifstream file(dir + "/report.json");
  EXPECT_EQ(nlohmann::json::parse(file), report);                     // --json FILE holds what stdout shows
  EXPECT_NE(run.err.find("flying ["), std::string::npos) << run.err;  // progress, plain lines (not a TTY)
  EXPECT_NE(run.err.find("60/60 missions"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("calibration per hop"), std::string::npos) << run.err;
  EXPECT_EQ(report["roadmap"], kMaps + "paper_room_roadmap.yaml");  // derived from --map
  EXPECT_EQ(report["markers"], kMaps + "paper_room_markers.yaml");
  for (const char* algorithm : {"astar", "mdp_r1", "mdp_r2"})
  {
    const nlohmann::json& a = report[algorithm];
    ASSERT_TRUE(a.is_object()) << algorithm;
    EXPECT_EQ(a["runs"].get<int>(), 20) << algorithm;
    const double success = a["success_rate"].get<double>();
    expectInside(a["success_ci95"], success, std::string(algorithm) + " success");
    expectInside(a["strict_success_ci95"], a["strict_success_rate"].get<double>(), algorithm);
    EXPECT_LE(a["strict_success_rate"].get<double>(), success);
    double sum = 0.0;
    for (const char* rate : {"success_rate", "collision_rate", "timeout_rate", "lost_localization_rate", "aborted_rate",
                             "invalid_input_rate", "fault_rate"})
    {
      ASSERT_TRUE(a[rate].is_number()) << algorithm << " " << rate;
      sum += a[rate].get<double>();
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << algorithm;
    int outcomes = 0;
    for (const auto& [name, count] : a["outcomes"].items())
    {
      outcomes += count.get<int>();
    }
    EXPECT_EQ(outcomes, 20);
    int failures = 0;
    for (const auto& [reason, count] : a["failures_by_reason"].items())
    {
      EXPECT_FALSE(reason.empty());
      failures += count.get<int>();
    }
    EXPECT_EQ(failures, 20 - a["successes"].get<int>());
    const auto path = a["path"].get<std::vector<int>>();
    ASSERT_GE(path.size(), 2u);
    EXPECT_EQ(path.front(), 10);
    EXPECT_EQ(path.back(), 14);
    EXPECT_GT(a["predicted_success_probability"].get<double>(), 0.0);
    if (a["successes"].get<int>() > 0)
    {
      EXPECT_GT(a["mean_time_s"].get<double>(), a["path_nominal_time_s"].get<double>() * 0.8);
      EXPECT_GE(a["p95_time_s"].get<double>(), a["time_s"]["median"].get<double>());
      EXPECT_LT(a["final_position_error_m"]["max"].get<double>(), 0.15);
    }
    EXPECT_GE(a["mean_reattachments"].get<double>(), 0.0);
  }
  for (const char* key : {"mdp_r1_minus_astar", "mdp_r2_minus_mdp_r1"})
  {
    const nlohmann::json& c = report["comparisons"][key];
    ASSERT_TRUE(c.is_object()) << key;
    expectInside(c["success"]["ci95"], c["success"]["difference"].get<double>(), key);
    expectInside(c["mean_time_s"]["ci95"], c["mean_time_s"]["difference"].get<double>(), key);
  }
  EXPECT_NEAR(report["comparisons"]["mdp_r1_minus_astar"]["success"]["difference"].get<double>(),
              report["mdp_r1"]["success_rate"].get<double>() - report["astar"]["success_rate"].get<double>(), 1e-12);
  const nlohmann::json& calibration = report["calibration"];
  ASSERT_GT(calibration["edges"].size(), 3u);
  for (const nlohmann::json& edge : calibration["edges"])
  {
    EXPECT_GT(edge["attempts"].get<int>(), 0);
    expectInside(edge["measured_ci95"], edge["measured"].get<double>(), "edge");
    EXPECT_TRUE(edge["predicted"].is_number());
  }
  ASSERT_TRUE(calibration["plans"]["mdp_r1"].is_object());
  EXPECT_EQ(calibration["plans"]["mdp_r1"]["predicted"], report["mdp_r1"]["predicted_success_probability"]);

  std::ifstream csv(dir + "/runs.csv");
  std::string line;
  int rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("algorithm,run,seed,outcome,reason,time_s,", 0), 0u) << line;
  while (std::getline(csv, line))
  {
    ++rows;
    EXPECT_TRUE(line.rfind("astar,", 0) == 0 || line.rfind("mdp_r1,", 0) == 0 || line.rfind("mdp_r2,", 0) == 0) << line;
  }
  EXPECT_EQ(rows, 60);
  std::filesystem::remove_all(dir);
}

TEST(EvaluateTool, TheSameSeedGivesTheSameReportOnAnyThreadCount)
{
  const ToolRun one = runEvaluate("--start 8 --goal 19 --runs 12 --threads 1 --algorithms mdp_r1,astar --quiet");
  const ToolRun two = runEvaluate("--start 8 --goal 19 --runs 12 --threads 2 --algorithms mdp_r1,astar --quiet");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_TRUE(one.err.empty()) << one.err;  // --quiet
  const nlohmann::json a = withoutTimings(nlohmann::json::parse(one.out));
  EXPECT_EQ(a, withoutTimings(nlohmann::json::parse(two.out)));
  EXPECT_FALSE(a.contains("mdp_r2"));
  EXPECT_TRUE(a["comparisons"].contains("mdp_r1_minus_astar"));
  const ToolRun other = runEvaluate("--start 8 --goal 19 --runs 12 --seed 5 --algorithms mdp_r1,astar --quiet");
  EXPECT_NE(withoutTimings(nlohmann::json::parse(other.out))["mdp_r1"]["time_s"], a["mdp_r1"]["time_s"]);
}

TEST(EvaluateTool, AFaultingRunIsCountedWithItsReasonAndTheOthersAreKept)
{
  const ToolRun run = runEvaluate("--start 10 --goal 14 --runs 10 --algorithms mdp_r1 --inject-fault 3 --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json r1 = nlohmann::json::parse(run.out)["mdp_r1"];
  EXPECT_EQ(r1["runs"].get<int>(), 10);
  EXPECT_EQ(r1["outcomes"]["fault"].get<int>(), 1);
  EXPECT_NEAR(r1["fault_rate"].get<double>(), 0.1, 1e-12);
  bool named = false;
  for (const auto& [reason, count] : r1["failures_by_reason"].items())
  {
    named = named || reason.find("injected by --inject-fault") != std::string::npos;
  }
  EXPECT_TRUE(named) << r1["failures_by_reason"].dump();
  EXPECT_GE(r1["successes"].get<int>(), 7);  // the other nine flew
}

TEST(EvaluateTool, APlanBelowMinSuccessIsNotFlownAndSaysWhy)
{
  // The executive's min_success_probability: a plan predicted below it is refused naming the option and both
  // numbers, as mission_executive would end the mission NO_PLAN; one at or above it flies.
  const ToolRun run = runEvaluate(
      "--start 10 --goal 14 --runs 2 --algorithms mdp_r1 --noise very_high --min-success 0.9999 "
      "--quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json r1 = nlohmann::json::parse(run.out)["mdp_r1"];
  ASSERT_LT(r1["predicted_success_probability"].get<double>(), 0.9999) << r1.dump();
  EXPECT_FALSE(r1["worth_flying"].get<bool>());
  EXPECT_EQ(r1["runs"].get<int>(), 0);
  EXPECT_NE(r1["message"].get<std::string>().find("below min_success_probability 0.9999"), std::string::npos)
      << r1["message"];
  const ToolRun bad = runEvaluate("--start 10 --goal 14 --min-success 1.5");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("min_success_probability"), std::string::npos) << bad.err;
}

// One mission recorded step by step: a row per 0.05 s for each algorithm, time rising, the truth starting at the
// start state, and the phases the follower goes through.
TEST(EvaluateTool, ATrajectoryRunIsRecordedStepByStep)
{
  const std::string dir = freshTestDirectory("trajectory");
  const ToolRun run = runEvaluate(
      "--start 10 --goal 14 --runs 3 --algorithms astar,mdp_r1 --trajectory-run 1 "
      "--trajectory-csv " +
      dir + "/trajectory.csv --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream csv(dir + "/trajectory.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "algorithm,run,time_s,truth_x,truth_y,truth_theta,belief_x,belief_y,belief_theta,position_std_m,phase");
  std::map<std::string, std::vector<double>> times;
  std::set<std::string> phases;
  double first_x = 0.0, first_y = 0.0;
  while (std::getline(csv, line))
  {
    std::stringstream row(line);
    std::vector<std::string> f;
    for (std::string cell; std::getline(row, cell, ',');)
    {
      f.push_back(cell);
    }
    ASSERT_EQ(f.size(), 11u) << line;
    EXPECT_EQ(f[1], "1");
    if (times[f[0]].empty())
    {
      first_x = std::stod(f[3]);
      first_y = std::stod(f[4]);
      EXPECT_NEAR(first_x, 2.6, 0.05) << "state 10 is at (2.6, 1.8)";
      EXPECT_NEAR(first_y, 1.8, 0.05);
    }
    times[f[0]].push_back(std::stod(f[2]));
    phases.insert(f[10]);
  }
  ASSERT_EQ(times.size(), 2u);
  for (const auto& [algorithm, t] : times)
  {
    EXPECT_GT(t.size(), 400u) << algorithm << ": a mission of tens of seconds at 0.05 s";
    EXPECT_TRUE(std::is_sorted(t.begin(), t.end())) << algorithm;
    EXPECT_NEAR(t[1] - t[0], 0.05, 1e-9);
  }
  EXPECT_TRUE(phases.count("TURNING") && phases.count("HOPPING")) << "phases seen: " << phases.size();
}

TEST(EvaluateTool, BadInputIsNamed)
{
  expectError(runEvaluate("--start 99 --goal 14 --runs 2"), "--start: state 99 is not in the roadmap");
  expectError(runEvaluate("--start 10 --goal 77 --runs 2"), "--goal: state 77");
  expectError(runEvaluate("--start 10 --goal 14 --algorithms astar,dijkstra"), "--algorithms: 'dijkstra'");
  expectError(runEvaluate("--start 10 --goal 14 --runs 0"), "--runs");
  expectError(runEvaluate("--start 10 --goal 14 --belief-model gauss_markov --belief-position-std -1"),
              "position_std_m");
  expectError(runEvaluate("--start 10 --goal 14 --max-position-std 0"), "max_position_std_m");
  expectError(runEvaluate("--start 10 --goal 14 --roadmap /nonexistent.yaml"), "/nonexistent.yaml");
  expectError(runEvaluate("--start 10 --goal 14 --markers /nonexistent.yaml"), "--markers");
  expectError(uav_mdp_nav::test::runTool("evaluate", "--map /nonexistent.yaml --start 1 --goal 2"), "--map");

  // A map with no roadmap or marker map beside it: both generated into the bundle folder (the first run) and reused
  // (the second); then a roadmap of its own whose state 2 has no edge, its markers generated: an unreachable goal.
  const std::string dir = freshTestDirectory("bad");
  std::filesystem::copy_file(kMaps + "paper_room.yaml", dir + "/room.yaml");
  std::filesystem::copy_file(kMaps + "paper_room.pgm", dir + "/paper_room.pgm");
  const std::string args =
      "--map " + dir + "/room.yaml --samples 20 --no-cache --bundle-dir " + dir + "/generated --start 0 ";
  const ToolRun generated = uav_mdp_nav::test::runTool("evaluate", args + "--goal 9999");
  expectError(generated, "--goal: state 9999 is not in the roadmap");
  EXPECT_NE(generated.err.find("no roadmap nor marker map beside it: generated in " + dir + "/generated/"),
            std::string::npos)
      << generated.err;
  const ToolRun reused = uav_mdp_nav::test::runTool("evaluate", args + "--goal 9999");
  EXPECT_NE(reused.err.find("reused in " + dir + "/generated/"), std::string::npos) << reused.err;
  std::ofstream(dir + "/room_roadmap.yaml") << "frame_id: map\nnodes:\n  - {id: 0, x: 0.0, y: 0.0}\n"
                                               "  - {id: 1, x: 1.0, y: 0.0}\n  - {id: 2, x: 4.0, y: 0.0}\n"
                                               "edges:\n  - {from: 0, to: 1, length_m: 1.0}\n";
  expectError(uav_mdp_nav::test::runTool("evaluate", args + "--goal 2"), "goal state 2 is unreachable");
  std::filesystem::remove_all(dir);
}

TEST(EvaluateTool, BeliefAwareEstimationPlansOnTheEkfRollouts)
{
  const ToolRun run = runEvaluate("--start 10 --goal 14 --runs 4 --algorithms mdp_r1 --belief-aware --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  EXPECT_TRUE(report["belief_aware_estimation"].get<bool>());
  EXPECT_EQ(report["belief_model"], "ekf");
  EXPECT_EQ(report["mdp_r1"]["runs"].get<int>(), 4);
  EXPECT_EQ(report["mdp_r1"]["path"].front().get<int>(), 10);
  const ToolRun plain = runEvaluate("--start 10 --goal 14 --runs 4 --algorithms mdp_r1 --quiet");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const nlohmann::json calibrated = nlohmann::json::parse(plain.out);  // the default: ekf, hop start measured
  EXPECT_EQ(calibrated["belief_model"], "ekf");
  EXPECT_EQ(calibrated["estimation"]["ekf_rollout"]["hop_start"], "measured");
  const ToolRun gauss_markov =
      runEvaluate("--start 10 --goal 14 --runs 4 --algorithms mdp_r1 --belief-model gauss_markov --quiet");
  ASSERT_EQ(gauss_markov.exit_code, 0) << gauss_markov.err;
  EXPECT_EQ(nlohmann::json::parse(gauss_markov.out)["belief_model"], "gauss_markov");
  EXPECT_FALSE(nlohmann::json::parse(gauss_markov.out)["belief_aware_estimation"].get<bool>());
  // The hop-start statistics the EKF rollouts' initial stds stand for.
  EXPECT_GT(report["mdp_r1"]["hop_start"]["offset_rms_m"].get<double>(), 0.0);
  EXPECT_LT(report["mdp_r1"]["hop_start"]["offset_rms_m"].get<double>(), 0.1);
}

TEST(EvaluateTool, ASweepEstimatesOnceAndFliesEveryPairAsASinglePairRunWould)
{
  const std::string dir = freshTestDirectory("sweep");
  std::ofstream(dir + "/pairs.yaml") << "pairs:\n  - {start: 10, goal: 14}\n  - [8, 19]\n";
  const ToolRun sweep =
      runEvaluate("--sweep " + dir + "/pairs.yaml --runs 6 --algorithms astar,mdp_r1 --noise very_high --quiet");
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  const nlohmann::json report = nlohmann::json::parse(sweep.out);
  EXPECT_EQ(report["estimation"]["noise"]["eta_v"].get<double>(), 0.3);  // very_high: eta 0.3, sigma 0.1
  EXPECT_EQ(report["estimation"]["noise"]["sigma_w"].get<double>(), 0.1);
  ASSERT_EQ(report["pairs"].size(), 2u);
  EXPECT_FALSE(report.contains("start"));
  const std::vector<std::pair<int, int>> pairs = {{10, 14}, {8, 19}};
  for (std::size_t p = 0; p < pairs.size(); ++p)
  {
    const nlohmann::json& entry = report["pairs"][p];
    EXPECT_EQ(entry["start"].get<int>(), pairs[p].first);
    EXPECT_EQ(entry["goal"].get<int>(), pairs[p].second);
    // The same missions as evaluate with --start/--goal on the same (cached) estimate.
    const ToolRun single =
        runEvaluate("--start " + std::to_string(pairs[p].first) + " --goal " + std::to_string(pairs[p].second) +
                    " --runs 6 --algorithms astar,mdp_r1 --noise very_high --quiet");
    ASSERT_EQ(single.exit_code, 0) << single.err;
    const nlohmann::json one = nlohmann::json::parse(single.out);
    EXPECT_TRUE(one["estimation"]["from_cache"].get<bool>());
    for (const char* algorithm : {"astar", "mdp_r1"})
    {
      EXPECT_EQ(entry[algorithm], one[algorithm]) << algorithm;
      int failures = 0;
      for (const auto& [phase, count] : entry[algorithm]["failures_by_phase"].items())
      {
        failures += count.get<int>();
      }
      EXPECT_EQ(failures, 6 - entry[algorithm]["successes"].get<int>()) << algorithm;
      EXPECT_EQ(entry[algorithm]["failures_by_phase"].size(), 6u);  // turn, hop, final_align, lost, timeout, other
    }
    EXPECT_EQ(entry["comparisons"], one["comparisons"]);
  }
  std::filesystem::remove_all(dir);
}

TEST(EvaluateTool, BadSweepsAndNoiseLevelsAreNamed)
{
  const std::string dir = freshTestDirectory("bad_sweep");
  std::ofstream(dir + "/empty.json") << "[]\n";
  std::ofstream(dir + "/unknown.json") << "[{\"start\": 10, \"goal\": 99}]\n";
  std::ofstream(dir + "/broken.json") << "[{\"start\": 10}]\n";
  expectError(runEvaluate("--sweep " + dir + "/empty.json"),
              "--sweep: '" + dir + "/empty.json' has no start/goal pairs");
  expectError(runEvaluate("--sweep " + dir + "/unknown.json"), "pair 0: state 99 is not in the roadmap");
  expectError(runEvaluate("--sweep " + dir + "/broken.json"), "pair 0 is not {start: S, goal: G}");
  expectError(runEvaluate("--sweep " + dir + "/none.json"), "--sweep: '" + dir + "/none.json' does not exist");
  expectError(runEvaluate("--sweep " + dir + "/empty.json --start 1 --goal 2"), "--sweep replaces --start");
  expectError(runEvaluate("--runs 2"), "--start and --goal are required (or --sweep FILE)");
  expectError(runEvaluate("--start 10 --goal 14 --noise extreme"),
              "--noise must be none, default, high or very_high, got 'extreme'");
  std::filesystem::remove_all(dir);
}

TEST(EvaluateTool, ThePaperPresetRunsThePapersMethod)
{
  const ToolRun run = runEvaluate("--start 10 --goal 14 --runs 4 --algorithms mdp_r1 --paper --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json report = nlohmann::json::parse(run.out);
  EXPECT_TRUE(report["paper_preset"].get<bool>());
  EXPECT_EQ(report["belief_model"], "exact");
  EXPECT_EQ(report["estimation"]["noise_mode"], "per_rollout");
  EXPECT_EQ(report["estimation"]["time_limit_factor"].get<double>(), 1.0);
  EXPECT_FALSE(report["estimation"]["turns_priced"].get<bool>());
  // A flag that sets what the preset sets is an error naming it.
  for (const char* flag : {"--belief-model ekf", "--belief-aware", "--ekf-hop-start measured"})
  {
    const ToolRun conflict = runEvaluate(std::string("--start 10 --goal 14 --paper ") + flag);
    EXPECT_EQ(conflict.exit_code, 2) << flag;
    EXPECT_NE(conflict.err.find("--paper sets " + std::string(flag).substr(0, std::string(flag).find(' '))),
              std::string::npos)
        << conflict.err;
  }
}
