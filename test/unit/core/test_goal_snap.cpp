// snapGoalToState: a pose goal is taken to the nearest roadmap state, and refused inside an obstacle (paper_room's
// central wall, FCL), too far from every state, non-finite, or on an empty roadmap.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/roadmap/goal_snap.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace
{
using namespace uav_mdp_nav::core;
const std::string kMaps = std::string(UAV_SOURCE_DIR) + "/maps/";

bool contains(const std::string& text, const std::string& fragment)
{
  return text.find(fragment) != std::string::npos;
}
}  // namespace

TEST(GoalSnap, NearestStateWithinTheRadius)
{
  Roadmap roadmap;
  roadmap.addNode(4, 0.0, 0.0);
  roadmap.addNode(7, 2.0, 0.0);
  const GoalSnap snap = snapGoalToState(roadmap, nullptr, 1.6, 0.3, 1.0);
  EXPECT_EQ(snap.state, 7);
  EXPECT_NEAR(snap.distance_m, 0.5, 1e-12);
  EXPECT_TRUE(snap.error.empty());
  EXPECT_EQ(snapGoalToState(roadmap, nullptr, 1.0, 0.0, 1.0).state, 4);  // a tie: the smaller id
  const GoalSnap far = snapGoalToState(roadmap, nullptr, 1.0, 3.0, 1.0);
  EXPECT_EQ(far.state, -1);
  EXPECT_TRUE(contains(far.error, "from the nearest roadmap state 4")) << far.error;
  EXPECT_EQ(snapGoalToState(roadmap, nullptr, std::nan(""), 0.0, 1.0).state, -1);
  EXPECT_TRUE(contains(snapGoalToState(Roadmap(), nullptr, 0.0, 0.0, 1.0).error, "no states"));
}

TEST(GoalSnap, InsideTheCentralWallOfPaperRoomIsRefused)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(kMaps + "paper_room.yaml");
  const FclCollisionChecker checker(map, 0.25);
  const Roadmap roadmap = Roadmap::load(kMaps + "paper_room_roadmap.yaml");
  const GoalSnap wall = snapGoalToState(roadmap, &checker, 0.6, 3.0, 1.0);
  EXPECT_EQ(wall.state, -1);
  EXPECT_TRUE(contains(wall.error, "inside an obstacle")) << wall.error;
  // Beside state 15 (1, 4) in free space: taken to it.
  EXPECT_EQ(snapGoalToState(roadmap, &checker, 1.1, 4.1, 1.0).state, 15);
}
