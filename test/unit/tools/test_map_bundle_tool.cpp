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
