// mission_visualizer's messages (no master): trajectory paths, ArUco marker cubes facing their normal with their
// ids, policy arrows with a DELETEALL first and the goal highlighted.
#include <cmath>

#include <gtest/gtest.h>

#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/visualization_conversions.h"

namespace
{
using namespace uav_mdp_nav;

TEST(VisualizationConversions, TrajectoryPath)
{
  std::deque<core::StampedPose2D> poses = {{1.5, {0.0, 1.0, 0.5}}, {2.25, {1.0, 2.0, -1.0}}};
  const nav_msgs::Path path = trajectoryToPathMsg(poses, "map");
  EXPECT_EQ(path.header.frame_id, "map");
  ASSERT_EQ(path.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(path.header.stamp.toSec(), 2.25);
  EXPECT_DOUBLE_EQ(path.poses[0].header.stamp.toSec(), 1.5);
  EXPECT_EQ(path.poses[1].pose.position.x, 1.0);
  EXPECT_EQ(path.poses[1].pose.position.y, 2.0);
  EXPECT_NEAR(yawFromQuaternion(path.poses[1].pose.orientation), -1.0, 1e-12);
  EXPECT_TRUE(trajectoryToPathMsg({}, "odom").poses.empty());
}

TEST(VisualizationConversions, ArucoMarkersFaceTheirNormal)
{
  core::MarkerPose a;
  a.id = 3;
  a.x = 1.0;
  a.y = -0.9;
  a.yaw = M_PI / 2;
  a.size_m = 0.2;
  core::MarkerPose b = a;
  b.id = 8;
  b.z = 1.4;
  const core::MarkerMap map("DICT_4X4_50", {a, b});
  const visualization_msgs::MarkerArray array = arucoMarkersMsg(map, "map", 1.0, 0.02);
  ASSERT_EQ(array.markers.size(), 4u);  // cube + id text per marker
  const visualization_msgs::Marker& cube = array.markers[0];
  EXPECT_EQ(cube.ns, "aruco");
  EXPECT_EQ(cube.id, 3);
  EXPECT_EQ(cube.type, visualization_msgs::Marker::CUBE);
  EXPECT_EQ(cube.header.frame_id, "map");
  EXPECT_EQ(cube.pose.position.x, 1.0);
  EXPECT_EQ(cube.pose.position.z, 1.0);  // no z: the default height
  EXPECT_NEAR(yawFromQuaternion(cube.pose.orientation), M_PI / 2, 1e-12);
  EXPECT_EQ(cube.scale.x, 0.02);  // thin along the normal
  EXPECT_EQ(cube.scale.y, 0.2);
  EXPECT_EQ(cube.scale.z, 0.2);
  EXPECT_GT(cube.color.a, 0.0f);
  const visualization_msgs::Marker& text = array.markers[1];
  EXPECT_EQ(text.ns, "aruco_ids");
  EXPECT_EQ(text.type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(text.text, "3");
  EXPECT_GT(text.pose.position.z, cube.pose.position.z);
  EXPECT_EQ(array.markers[2].pose.position.z, 1.4);  // its own z
  EXPECT_EQ(array.markers[3].text, "8");
}

TEST(VisualizationConversions, PolicyArrowsAndGoal)
{
  core::PolicyArrows arrows;
  arrows.arrows.push_back({4, 7, 0.0, 0.0, 2.0, 0.0});
  arrows.arrows.push_back({7, 9, 2.0, 0.0, 2.0, 2.0});
  arrows.has_goal = true;
  arrows.goal_x = 2.0;
  arrows.goal_y = 2.0;
  const visualization_msgs::MarkerArray array = policyMarkersMsg(arrows, "map", 0.05);
  ASSERT_EQ(array.markers.size(), 5u);
  EXPECT_EQ(array.markers[0].action, visualization_msgs::Marker::DELETEALL);
  const visualization_msgs::Marker& arrow = array.markers[2];
  EXPECT_EQ(arrow.ns, "policy");
  EXPECT_EQ(arrow.type, visualization_msgs::Marker::ARROW);
  ASSERT_EQ(arrow.points.size(), 2u);
  EXPECT_EQ(arrow.points[0].x, 2.0);
  EXPECT_EQ(arrow.points[1].y, 2.0);
  EXPECT_EQ(arrow.points[1].z, 0.05);
  EXPECT_NE(array.markers[1].id, array.markers[2].id);
  EXPECT_EQ(array.markers[3].ns, "goal");
  EXPECT_EQ(array.markers[3].pose.position.x, 2.0);
  EXPECT_EQ(array.markers[4].text, "goal");

  arrows.has_goal = false;
  EXPECT_EQ(policyMarkersMsg(arrows, "map").markers.size(), 3u);
}

}  // namespace
