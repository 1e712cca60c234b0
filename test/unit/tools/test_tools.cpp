// The command-line tools, run as a user runs them: exit codes, JSON on stdout, files written.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "temp_dir.h"
#include "tool_runner.h"

namespace
{
using uav_mdp_nav::test::ToolRun;

/// stdout and stderr together: these tests look for messages in either.
ToolRun runTool(const std::string& tool, const std::string& args)
{
  ToolRun run = uav_mdp_nav::test::runTool(tool, args);
  run.out += run.err;
  return run;
}

nlohmann::json jsonOf(const ToolRun& run)
{
  // Tools print one JSON document on stdout; stderr (merged here) only carries progress and errors before it.
  const auto start = run.out.find('{');
  return nlohmann::json::parse(run.out.substr(start == std::string::npos ? 0 : start));
}

std::string source(const std::string& relative)
{
  return std::string(UAV_SOURCE_DIR) + "/" + relative;
}

/// Writes name.pgm (white = free) and name.yaml at 5 cm cells; `wall(ix, row_from_top)` marks black pixels.
template <typename Wall>
std::string writeMap(const uav_mdp_nav::test::TempDir& dir, const std::string& name, int width, int height,
                     double free_thresh, Wall wall)
{
  std::ofstream pgm(dir.file(name + ".pgm"), std::ios::binary);
  pgm << "P5\n" << width << " " << height << "\n255\n";
  for (int row = 0; row < height; ++row)
  {
    for (int ix = 0; ix < width; ++ix)
    {
      pgm.put(static_cast<char>(wall(ix, row) ? 0 : 254));
    }
  }
  std::ofstream yaml(dir.file(name + ".yaml"));
  yaml << "image: " << name << ".pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
       << "occupied_thresh: 0.65\nfree_thresh: " << free_thresh << "\n";
  return dir.file(name + ".yaml");
}
}  // namespace

TEST(ControllerCompareTool, PaperFig34Case)
{
  const uav_mdp_nav::test::TempDir dir("uav_controller_compare_test");
  const std::string csv = dir.file("compare.csv");
  const ToolRun run = runTool("controller_compare", "--start 0,0,1.5 --target 1,4,0 --csv " + csv);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json result = jsonOf(run);
  EXPECT_LT(result["switching"]["final_heading_error_rad"].get<double>(), 0.02);
  EXPECT_LT(result["switching"]["final_position_error_m"].get<double>(), 0.1);
  EXPECT_GT(result["dfl"]["final_heading_error_rad"].get<double>(), 0.5);
  EXPECT_GT(result["dfl"]["time_s"].get<double>(), 0.0);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("controller,time_s,x,y,theta", 0), 0u);
  int rows = 0;
  for (std::string line; std::getline(in, line);)
  {
    ++rows;
  }
  EXPECT_GT(rows, 100);
}

TEST(ControllerCompareTool, BadPoseNamesTheFlag)
{
  ToolRun run = runTool("controller_compare", "--start 1,2 --target 1,4,0");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.out.find("--start"), std::string::npos) << run.out;
  run = runTool("controller_compare", "--start 0,0,0 --target 1,nan,0");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.out.find("--target"), std::string::npos) << run.out;
  run = runTool("controller_compare", "--dt -0.1");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.out.find("dt_s"), std::string::npos) << run.out;
}

TEST(RoadmapTool, ValidatesTheShippedPaperRoomRoadmap)
{
  const ToolRun run = runTool("roadmap_tool", "--map " + source("maps/paper_room.yaml") + " --roadmap " +
                                                  source("maps/paper_room_roadmap.yaml"));
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json result = jsonOf(run);
  EXPECT_EQ(result["nodes"].get<int>(), 28);
  EXPECT_EQ(result["components"].get<int>(), 1);
}

TEST(RoadmapTool, RejectsARoadmapOnTheWrongMap)
{
  const ToolRun run = runTool(
      "roadmap_tool", "--map " + source("maps/paper_room.yaml") + " --roadmap " + source("maps/office_roadmap.yaml"));
  EXPECT_NE(run.exit_code, 0) << run.out;
}

TEST(RoadmapTool, SameSeedReproducesTheShippedCorridorRoadmap)
{
  const uav_mdp_nav::test::TempDir dir("uav_roadmap_tool_test");
  const std::string out = dir.file("corridor_rebuilt.yaml");
  const ToolRun run = runTool("roadmap_tool", "--map " + source("maps/corridor.yaml") +
                                                  " --nodes 200 --seed 1 --planner prm --k 8 --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const auto slurp = [](const std::filesystem::path& path)
  {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  EXPECT_EQ(slurp(out), slurp(source("maps/corridor_roadmap.yaml")));
}

TEST(RoadmapTool, MissingMapIsAClearError)
{
  const uav_mdp_nav::test::TempDir dir("uav_roadmap_tool_test");
  const ToolRun run =
      runTool("roadmap_tool", "--map /nonexistent/map.yaml --nodes 10 --out " + dir.file("never_written.yaml"));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.out.find("/nonexistent/map.yaml"), std::string::npos) << run.out;
}

TEST(RoadmapTool, MapWithNoFreeSpaceIsRefusedNamingTheFile)
{
  const uav_mdp_nav::test::TempDir dir("uav_roadmap_tool_test");
  const auto open = [](int, int) { return false; };
  for (const std::string& map :
       {writeMap(dir, "one_by_five", 5, 1, 0.196, open), writeMap(dir, "nothing_free", 40, 40, 0.0, open)})
  {
    const ToolRun run = runTool("roadmap_tool", "--map " + map + " --out " + dir.file("never_written.yaml"));
    EXPECT_EQ(run.exit_code, 1) << run.out;
    EXPECT_NE(run.out.find(map + ": no free space"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("0.25 m footprint radius"), std::string::npos) << run.out;
    EXPECT_FALSE(std::filesystem::exists(dir.file("never_written.yaml")));
  }
}

TEST(RoadmapTool, ReportsFreeSpaceComponentsAndRequiresConnected)
{
  // 4 x 3 m split at x = 2 m by a wall with a 0.7 m door at y = 1.0-1.7 m: one free-space region.
  const uav_mdp_nav::test::TempDir dir("uav_roadmap_tool_test");
  const std::string map =
      writeMap(dir, "door", 80, 60, 0.196, [](int ix, int row) { return ix == 40 && !(row >= 26 && row < 40); });
  const std::string few = " --nodes 30 --seed 4 --require-connected --out " + dir.file("door_roadmap.yaml");
  // JSON on stdout, warnings on stderr: kept apart here.
  ToolRun run = uav_mdp_nav::test::runTool("roadmap_tool", "--map " + map + few + " --no-connect");
  EXPECT_EQ(run.exit_code, 3) << run.out;
  nlohmann::json result = nlohmann::json::parse(run.out);
  EXPECT_EQ(result["free_space_components"], 1);
  EXPECT_GE(result["components"].get<int>(), 2);
  EXPECT_FALSE(result["connected"].get<bool>());
  ASSERT_EQ(result["disconnected_regions"].size(), 1u);
  EXPECT_NEAR(result["disconnected_regions"][0]["bounding_box"][0].get<double>(), 0.25, 0.05);
  EXPECT_NE(run.err.find("warning: the free-space region [0.2"), std::string::npos) << run.err;

  run = uav_mdp_nav::test::runTool("roadmap_tool", "--map " + map + few);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  result = nlohmann::json::parse(run.out);
  EXPECT_EQ(result["free_space_components"], 1);
  EXPECT_EQ(result["components"], 1);
  EXPECT_TRUE(result["connected"].get<bool>());
  EXPECT_GT(result["connecting_nodes"].get<int>(), 0);

  // Validate mode reports the same for the roadmap just built.
  run =
      runTool("roadmap_tool", "--map " + map + " --roadmap " + dir.file("door_roadmap.yaml") + " --require-connected");
  EXPECT_EQ(run.exit_code, 0) << run.out;
  EXPECT_EQ(jsonOf(run)["free_space_components"], 1);
}

TEST(RoadmapTool, SparseRoadmapIsSmallerConnectedValidAndSeeded)
{
  const uav_mdp_nav::test::TempDir dir("uav_roadmap_tool_test");
  const std::string build = "--map " + source("maps/office.yaml") + " --seed 4 --sparse --out ";
  const ToolRun first = runTool("roadmap_tool", build + dir.file("first.yaml"));
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err;
  const nlohmann::json report = jsonOf(first);
  EXPECT_EQ(report["dense_nodes"].get<int>(), 1000);
  EXPECT_LT(report["nodes"].get<int>(), report["dense_nodes"].get<int>() / 3);
  EXPECT_EQ(report["nodes"].get<int>(), report["guards"].get<int>() + report["connectors"].get<int>());
  EXPECT_LT(report["edges"].get<int>(), report["dense_edges"].get<int>());
  EXPECT_TRUE(report["connected"].get<bool>());
  EXPECT_EQ(report["components"], report["free_space_components"]);

  const ToolRun second = runTool("roadmap_tool", build + dir.file("second.yaml"));
  ASSERT_EQ(second.exit_code, 0) << second.out;
  const auto slurp = [](const std::string& path)
  {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  EXPECT_EQ(slurp(dir.file("first.yaml")), slurp(dir.file("second.yaml")));  // same seed, same sparse roadmap

  const ToolRun check = runTool("roadmap_tool", "--map " + source("maps/office.yaml") + " --roadmap " +
                                                    dir.file("first.yaml") + " --require-connected");
  EXPECT_EQ(check.exit_code, 0) << check.out;
  EXPECT_EQ(jsonOf(check)["problem_count"], 0);  // every state and edge free for FCL

  const ToolRun bad = runTool("roadmap_tool", build + dir.file("never.yaml") + " --sparse-radius 0");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("visibility_radius_m"), std::string::npos) << bad.err;
}

TEST(LocalizationEvalTool, OneFlightWithWallsHidingMarkers)
{
  const ToolRun run = runTool("localization_eval", "--markers " + source("maps/paper_room_markers.yaml") + " --map " +
                                                       source("maps/paper_room.yaml") + " --runs 1 --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json result = jsonOf(run);
  EXPECT_EQ(result["flight"], "paper_room");
  EXPECT_EQ(result["waypoints_reached"].get<int>(), result["waypoints_total"].get<int>());
  EXPECT_LT(result["rmse_position_m"].get<double>(), 0.10);
  EXPECT_GT(result["detection_rate"].get<double>(), 0.8);
  EXPECT_TRUE(result["unknown_ids"].empty());
  // Consistent with the real detector (docs/localization_notes.md: 3.3 over 10 runs; one run spreads more).
  EXPECT_GT(result["nees_mean"].get<double>(), 1.5);
  EXPECT_LT(result["nees_mean"].get<double>(), 4.5);
  EXPECT_GT(result["position_within_3_sigma_share"].get<double>(), 0.95);
}

// The band above can fail: the same flight with the detector's error taken as white (R not inflated for the frames
// it persists over) is overconfident.
TEST(LocalizationEvalTool, WhiteNoiseModelOfTheDetectorIsOverconfident)
{
  const ToolRun run =
      runTool("localization_eval", "--markers " + source("maps/paper_room_markers.yaml") + " --map " +
                                       source("maps/paper_room.yaml") + " --runs 1 --correlated-frames 1 --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_GT(jsonOf(run)["nees_mean"].get<double>(), 4.5);
}

TEST(LocalizationEvalTool, CorridorFlightIsConsistent)
{
  // stdout only: stderr names the detected ids the corridor's map lacks (dropped).
  const ToolRun run =
      uav_mdp_nav::test::runTool("localization_eval", "--markers " + source("maps/corridor_markers.yaml") + " --map " +
                                                          source("maps/corridor.yaml") + " --runs 1 --json");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json result = jsonOf(run);
  EXPECT_EQ(result["flight"], "corridor");
  EXPECT_EQ(result["waypoints_reached"].get<int>(), result["waypoints_total"].get<int>());
  EXPECT_GT(result["nees_mean"].get<double>(), 1.5);
  EXPECT_LT(result["nees_mean"].get<double>(), 4.5);
}

TEST(LocalizationEvalTool, UnknownFlightIsAClearError)
{
  const ToolRun run = runTool("localization_eval", "--markers " + source("maps/paper_room_markers.yaml") +
                                                       " --flight warehouse --runs 1 --json");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.out.find("unknown flight 'warehouse'"), std::string::npos) << run.out;
}

TEST(LocalizationEvalTool, MissingMapIsAClearError)
{
  const ToolRun run = runTool("localization_eval", "--markers " + source("maps/paper_room_markers.yaml") +
                                                       " --map /nonexistent/room.yaml --runs 1 --json");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.out.find("/nonexistent/room.yaml"), std::string::npos) << run.out;
}
