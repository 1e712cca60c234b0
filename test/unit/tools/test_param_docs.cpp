// param_docs: the declarations as JSON, and the node pages' parameter tables generated from them: the shipped
// pages agree with the declarations, and an edited table or a page without markers is reported.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tool_runner.h"

namespace
{
using uav_mdp_nav::test::runTool;
using uav_mdp_nav::test::ToolRun;

const std::string kSource = UAV_SOURCE_DIR;

/// A copy of the repository's docs/nodes under a fresh temporary directory (tests may run in parallel).
std::string copyOfNodePages(const std::string& name)
{
  const auto dir = std::filesystem::temp_directory_path() / ("param_docs_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "docs");
  std::filesystem::copy(kSource + "/docs/nodes", dir / "docs" / "nodes");
  return dir.string();
}

std::string readText(const std::string& path)
{
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// One node's declarations by key.
std::map<std::string, nlohmann::json> fieldsByKey(const nlohmann::json& docs)
{
  std::map<std::string, nlohmann::json> fields;
  for (const nlohmann::json& field : docs)
  {
    fields[field["key"].get<std::string>()] = field;
  }
  return fields;
}

TEST(ParamDocs, JsonListsEveryDeclaredNodeWithItsFields)
{
  const ToolRun run = runTool("param_docs", "");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json nodes = nlohmann::json::parse(run.out);
  for (const char* node :
       {"switching_controller", "ekf_localization", "aruco_detector", "unicycle_sim", "mdp_planner", "roadmap_builder",
        "mission_visualizer", "bebop_adapter", "mission_executive", "cmd_vel_watchdog"})
  {
    ASSERT_TRUE(nodes.contains(node)) << node;
    EXPECT_GE(nodes[node].size(), 3u) << node;
  }
  // The supervisor's flat keys, the follower's among them, with the core defaults.
  std::map<std::string, nlohmann::json> executive = fieldsByKey(nodes["mission_executive"]);
  ASSERT_EQ(executive.count("min_hop_timeout_s"), 1u) << nodes["mission_executive"].dump();
  EXPECT_EQ(executive["min_hop_timeout_s"]["default"].get<double>(), 30.0);
  EXPECT_EQ(executive["localization_recovery_timeout_s"]["flag"], "--recovery-timeout");
  EXPECT_EQ(executive["max_reattachments"]["rule"], ">= 0");
  // The node's own settings, declared with the supervisor's.
  ASSERT_EQ(executive.count("update_rate_hz"), 1u) << nodes["mission_executive"].dump();
  EXPECT_EQ(executive["update_rate_hz"]["default"].get<double>(), 10.0);
  EXPECT_EQ(executive["update_rate_hz"]["rule"], "finite and > 0");
  EXPECT_EQ(executive["collision_topic"]["default"], "ground_truth/collision");
  EXPECT_EQ(executive["footprint_radius_m"]["rule"], "finite and >= 0");
  std::map<std::string, nlohmann::json> planner = fieldsByKey(nodes["mdp_planner"]);
  ASSERT_EQ(planner.count("controller/kp1"), 1u) << nodes["mdp_planner"].dump();
  EXPECT_EQ(planner["controller/kp1"]["default"].get<double>(), 0.5);
  EXPECT_TRUE(planner["controller/kp1"]["estimate"].get<bool>());
  ASSERT_EQ(planner.count("use_cache"), 1u) << nodes["mdp_planner"].dump();
  EXPECT_EQ(planner["use_cache"]["type"], "bool");
  EXPECT_TRUE(planner["use_cache"]["default"].get<bool>());
  EXPECT_FALSE(planner["cache_dir"]["estimate"].get<bool>());
  std::map<std::string, nlohmann::json> ekf = fieldsByKey(nodes["ekf_localization"]);
  ASSERT_EQ(ekf.count("publish_rate_hz"), 1u) << nodes["ekf_localization"].dump();
  EXPECT_EQ(ekf["publish_rate_hz"]["default"].get<double>(), 20.0);
  EXPECT_EQ(ekf["base_frame"]["default"], "base_link");
  EXPECT_EQ(ekf.count("eta_v"), 1u) << "the filter's declarations follow the node's own";
  std::map<std::string, nlohmann::json> sim = fieldsByKey(nodes["unicycle_sim"]);
  ASSERT_EQ(sim.count("sim_rate_hz"), 1u) << nodes["unicycle_sim"].dump();
  EXPECT_EQ(sim["sim_rate_hz"]["default"].get<double>(), 100.0);
  EXPECT_EQ(sim["footprint_radius_m"]["default"].get<double>(), 0.25);
  EXPECT_EQ(sim["ground_truth_frame"]["default"], "base_link_ground_truth");
  std::map<std::string, nlohmann::json> builder = fieldsByKey(nodes["roadmap_builder"]);
  ASSERT_EQ(builder.count("footprint_radius_m"), 1u) << nodes["roadmap_builder"].dump();
  EXPECT_EQ(builder["footprint_radius_m"]["default"].get<double>(), 0.25);
  EXPECT_EQ(builder["frame_id"]["default"], "map");
  std::map<std::string, nlohmann::json> bebop = fieldsByKey(nodes["bebop_adapter"]);
  ASSERT_EQ(bebop.count("command_rate_hz"), 1u) << nodes["bebop_adapter"].dump();
  EXPECT_EQ(bebop["command_rate_hz"]["default"].get<double>(), 20.0);
  EXPECT_TRUE(bebop["land_on_shutdown"]["default"].get<bool>());
  std::map<std::string, nlohmann::json> visualizer = fieldsByKey(nodes["mission_visualizer"]);
  ASSERT_EQ(visualizer.count("publish_period_s"), 1u) << nodes["mission_visualizer"].dump();
  EXPECT_EQ(visualizer["publish_period_s"]["rule"], "finite and >= 0");
  std::map<std::string, nlohmann::json> controller = fieldsByKey(nodes["switching_controller"]);
  ASSERT_EQ(controller.count("pose_timeout_s"), 1u) << nodes["switching_controller"].dump();
  EXPECT_EQ(controller["pose_timeout_s"]["default"].get<double>(), 0.5);
  EXPECT_EQ(controller["pose_type"]["default"], "odometry");
}

TEST(ParamDocs, TheShippedNodePagesAgreeWithTheDeclarations)
{
  const ToolRun run = runTool("param_docs", "--check-docs " + kSource);
  EXPECT_EQ(run.exit_code, 0) << run.err << "\nrun: param_docs --write-docs " << kSource;
}

TEST(ParamDocs, AnEditedTableIsReportedAndRewritten)
{
  const std::string repo = copyOfNodePages("edited");
  const std::string page = repo + "/docs/nodes/switching_controller.md";
  std::string text = readText(page);
  const std::string row = "| `kp1` | `0.5` |";
  ASSERT_NE(text.find(row), std::string::npos) << text;
  text.replace(text.find(row), row.size(), "| `kp1` | `0.3` |");
  std::ofstream(page) << text;

  const ToolRun check = runTool("param_docs", "--check-docs " + repo);
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_NE(check.err.find("switching_controller.md"), std::string::npos) << check.err;
  EXPECT_EQ(check.err.find("ekf_localization.md"), std::string::npos) << check.err;

  const ToolRun write = runTool("param_docs", "--write-docs " + repo);
  EXPECT_EQ(write.exit_code, 0) << write.err;
  EXPECT_NE(readText(page).find(row), std::string::npos);
  EXPECT_EQ(runTool("param_docs", "--check-docs " + repo).exit_code, 0);
  std::filesystem::remove_all(repo);
}

TEST(ParamDocs, APageWithoutItsMarkersIsAnError)
{
  const std::string repo = copyOfNodePages("markers");
  std::ofstream(repo + "/docs/nodes/roadmap_builder.md") << "# roadmap_builder\n\nno table\n";
  const ToolRun check = runTool("param_docs", "--check-docs " + repo);
  EXPECT_EQ(check.exit_code, 2);
  EXPECT_NE(check.err.find("roadmap_builder.md"), std::string::npos) << check.err;
  EXPECT_NE(check.err.find("parameters:begin roadmap_builder"), std::string::npos) << check.err;
  std::filesystem::remove_all(repo);
}
}  // namespace
