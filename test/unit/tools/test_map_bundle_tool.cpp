// map_bundle as roslaunch runs it (<param command="map_bundle ... --print FIELD">): a map drawn by the test gets its
// roadmap and markers generated and reused, points become states, and a goal no path reaches, a start in a wall or
// a marker map of another map exit 1 with the reason on stderr.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "map_files.h"
#include "temp_dir.h"
#include "tool_runner.h"

namespace
{
using uav_mdp_nav::test::runTool;
using uav_mdp_nav::test::TempDir;
using uav_mdp_nav::test::ToolRun;
using uav_mdp_nav::test::twoRoomMap;
using uav_mdp_nav::test::writeMapFiles;
const std::string kMaps = std::string(UAV_SOURCE_DIR) + "/maps/";

bool contains(const std::string& text, const std::string& fragment)
{
  return text.find(fragment) != std::string::npos;
}

class MapBundleTool : public ::testing::Test
{
protected:
  /// map_bundle on `map` with its generated files in the test's folder, plus args.
  ToolRun run(const std::string& map, const std::string& args)
  {
    return runTool("map_bundle",
                   "--map " + map + " --roadmap '' --markers '' --cache-dir " + dir_.file("generated") + " " + args);
  }
  TempDir dir_{"map_bundle_tool"};
};
}  // namespace

TEST_F(MapBundleTool, PrintsTheGeneratedFilesAndTheSnappedGoal)
{
  const std::string map = writeMapFiles(twoRoomMap(true), dir_.path().string(), "rooms");
  const ToolRun roadmap = run(map, "--print roadmap_file");
  ASSERT_EQ(roadmap.exit_code, 0) << roadmap.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(roadmap.out)) << "'" << roadmap.out << "'";  // no newline
  EXPECT_TRUE(contains(roadmap.err, "map_bundle: generated the roadmap")) << roadmap.err;
  const ToolRun markers = run(map, "--print marker_map_file");
  ASSERT_EQ(markers.exit_code, 0) << markers.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(markers.out));
  EXPECT_FALSE(contains(markers.err, "generated the roadmap")) << markers.err;  // reused

  const ToolRun report = run(map, "--max-start-distance 10 --start-xy 1.0,1.0 --goal-xy 5.0,3.0,1.5");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const nlohmann::json json = nlohmann::json::parse(report.out);
  EXPECT_EQ(json["roadmap_file"], roadmap.out);
  EXPECT_EQ(json["marker_map_file"], markers.out);
  const double goal_x = json["goal"]["state_x"];
  const double goal_y = json["goal"]["state_y"];
  EXPECT_NEAR(json["goal"]["distance_m"].get<double>(), std::hypot(goal_x - 5.0, goal_y - 3.0), 1e-9);
  EXPECT_GT(goal_x, 3.05);  // in the east room, as the point
  EXPECT_DOUBLE_EQ(json["goal"]["theta"].get<double>(), 1.5);
  EXPECT_TRUE(contains(report.err, "goal_xy (5, 3) snapped to state")) << report.err;

  const ToolRun goal = run(map, "--max-start-distance 10 --start-xy 1.0,1.0 --goal-xy 5.0,3.0,1.5 --print goal_state");
  EXPECT_EQ(goal.out, std::to_string(json["goal"]["state"].get<int>()));
  EXPECT_EQ(run(map, "--goal-xy 5.0,3.0,1.5 --print goal_theta").out, "1.5");
  EXPECT_EQ(run(map, "--goal-xy 5.0,3.0 --print goal_theta").out, "nan");
  EXPECT_TRUE(contains(run(map, "--goal-xy 5.0,3.0 --print goal_snap").out, "snapped to state"));
}

TEST_F(MapBundleTool, BadInputExitsOneWithTheReason)
{
  const std::string sealed = writeMapFiles(twoRoomMap(false), dir_.path().string(), "sealed");
  const ToolRun apart = run(sealed, "--max-start-distance 10 --start-xy 1.0,1.0 --goal-xy 5.0,3.0 --print goal_state");
  EXPECT_EQ(apart.exit_code, 1);
  EXPECT_EQ(apart.out, "");
  EXPECT_TRUE(contains(apart.err, "is unreachable from start state")) << apart.err;
  EXPECT_TRUE(contains(apart.err, "the goal lies in the free-space region")) << apart.err;

  const ToolRun wall = run(sealed, "--start-xy 3.0,2.0");
  EXPECT_EQ(wall.exit_code, 1);
  EXPECT_TRUE(contains(wall.err, "start_xy (3, 2) is not in free space")) << wall.err;
  const ToolRun text = run(sealed, "--goal-xy 5.0,north");
  EXPECT_EQ(text.exit_code, 1);
  EXPECT_TRUE(contains(text.err, "--goal-xy '5.0,north': 'north' is not a finite number")) << text.err;

  const ToolRun markers = runTool("map_bundle", "--map " + sealed + " --roadmap '' --markers " + kMaps +
                                                    "paper_room_markers.yaml --cache-dir " + dir_.file("generated"));
  EXPECT_EQ(markers.exit_code, 1);
  EXPECT_TRUE(contains(markers.err, "marker_map_file '" + kMaps + "paper_room_markers.yaml' does not fit map_file"))
      << markers.err;
  const ToolRun far = run(sealed, "--start-xy 1.0,1.0 --max-start-distance 0.01");
  EXPECT_EQ(far.exit_code, 1);
  EXPECT_TRUE(contains(far.err, "more than --max-start-distance 0.01 m")) << far.err;
  const ToolRun field = run(sealed, "--print start_state");
  EXPECT_EQ(field.exit_code, 1);
  EXPECT_TRUE(contains(field.err, "--print start_state needs --start or --start-xy")) << field.err;
}

TEST_F(MapBundleTool, WithAMapTopicTheFilesPassThroughAndNoneIsGenerated)
{
  const std::string markers = kMaps + "paper_room_markers.yaml";
  const std::string roadmap = kMaps + "paper_room_roadmap.yaml";
  const std::string topic = "--map '' --map-topic /map --cache-dir " + dir_.file("generated") + " ";
  const ToolRun built = runTool("map_bundle", topic + "--roadmap '' --markers " + markers + " --print roadmap_file");
  ASSERT_EQ(built.exit_code, 0) << built.err;
  EXPECT_EQ(built.out, "");  // roadmap_builder builds it on the received map
  EXPECT_FALSE(std::filesystem::exists(dir_.file("generated")));
  const ToolRun kept = runTool("map_bundle", topic + "--roadmap '' --markers " + markers + " --print marker_map_file");
  EXPECT_EQ(kept.out, markers);
  const ToolRun goal =
      runTool("map_bundle", topic + "--roadmap '' --markers " + markers + " --goal 7 --print goal_state");
  ASSERT_EQ(goal.exit_code, 0) << goal.err;
  EXPECT_EQ(goal.out, "7");
  EXPECT_EQ(runTool("map_bundle", topic + "--roadmap '' --markers " + markers + " --goal 7 --print goal_snap").out,
            "goal state 7");

  const ToolRun report = runTool("map_bundle", topic + "--roadmap " + roadmap + " --markers " + markers + " --start 0");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const nlohmann::json json = nlohmann::json::parse(report.out);
  EXPECT_EQ(json["map_file"], "");
  EXPECT_EQ(json["map_topic"], "/map");
  EXPECT_EQ(json["roadmap_file"], roadmap);
  EXPECT_GT(json["roadmap_states"].get<int>(), 10);
  EXPECT_GT(json["markers"].get<int>(), 10);
  EXPECT_EQ(json["start"]["state"], 0);
}

TEST_F(MapBundleTool, WithAMapTopicMissingMarkersAndPointsAreRefused)
{
  const std::string topic = "--map-topic /map --roadmap '' ";
  const ToolRun no_markers = runTool("map_bundle", topic + "--markers '' --print marker_map_file");
  EXPECT_EQ(no_markers.exit_code, 1);
  EXPECT_TRUE(contains(no_markers.err, "--markers must be given with --map-topic '/map'")) << no_markers.err;
  const std::string markers = "--markers " + kMaps + "paper_room_markers.yaml ";
  const ToolRun point = runTool("map_bundle", topic + markers + "--goal-xy 1,2 --print goal_state");
  EXPECT_EQ(point.exit_code, 1);
  EXPECT_TRUE(contains(point.err, "--goal-xy needs a map file with --map-topic")) << point.err;
  const ToolRun start = runTool("map_bundle", topic + markers + "--start-xy 0.4,1.1 --goal 3 --print goal_state");
  ASSERT_EQ(start.exit_code, 0) << start.err;  // the simulator and the EKF start there
  EXPECT_EQ(start.out, "3");
  const ToolRun start_state = runTool("map_bundle", topic + markers + "--start-xy 0.4,1.1 --print start_state");
  EXPECT_EQ(start_state.exit_code, 1);
  EXPECT_TRUE(contains(start_state.err, "a point has no state before the map arrives")) << start_state.err;
  const ToolRun unknown = runTool("map_bundle", "--map-topic /map --roadmap " + kMaps + "paper_room_roadmap.yaml " +
                                                    markers + "--goal 100000 --print goal_state");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_TRUE(contains(unknown.err, "--goal 100000 is not a state of the roadmap")) << unknown.err;
  const ToolRun no_map = runTool("map_bundle", "--roadmap '' --markers ''");
  EXPECT_EQ(no_map.exit_code, 1);
  EXPECT_TRUE(contains(no_map.err, "--map is required")) << no_map.err;
}
