#!/usr/bin/env python3
"""rostest: mission.launch with map_topic:=/map. Until the map comes, roadmap_builder and mdp_planner say on their
/rosout that they wait for it and no roadmap is published; then this node publishes paper_room's grid on /map
(latched), the roadmap is built on those cells, and a pose goal across the room's central wall flies to SUCCESS."""
import math
import os
import sys
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Log
from uav_mdp_nav.msg import NavigateToStateResult

from mission_helpers import MissionObserver
from rostest_helpers import target_pose, wait_for

MAPS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "maps")
START = (0.4, 1.1)  # mission_map_topic.test's start_xy


def read_map_server_yaml(path):
    """A map_server map (a binary PGM with negate 0, 'trinary' mode) as a nav_msgs/OccupancyGrid."""
    fields = {}
    with open(path) as f:
        for line in f:
            if ":" in line and not line.lstrip().startswith("#"):
                key, value = line.split("#")[0].split(":", 1)
                fields[key.strip()] = value.strip()
    with open(os.path.join(os.path.dirname(path), fields["image"]), "rb") as f:
        raw = f.read()
    tokens, pos = [], 0
    while len(tokens) < 4:  # magic, width, height, maxval; '#' comments between them
        while raw[pos:pos + 1].isspace():
            pos += 1
        if raw[pos:pos + 1] == b"#":
            pos = raw.index(b"\n", pos) + 1
            continue
        end = pos
        while not raw[end:end + 1].isspace():
            end += 1
        tokens.append(raw[pos:end])
        pos = end
    assert tokens[0] == b"P5" and fields.get("negate", "0") == "0", path
    width, height = int(tokens[1]), int(tokens[2])
    pixels = raw[pos + 1:pos + 1 + width * height]
    occupied, free = float(fields["occupied_thresh"]), float(fields["free_thresh"])
    grid = OccupancyGrid()
    grid.header.frame_id = "map"
    grid.info.width, grid.info.height, grid.info.resolution = width, height, float(fields["resolution"])
    origin = [float(v) for v in fields["origin"].strip("[]").split(",")]
    grid.info.origin.position.x, grid.info.origin.position.y = origin[0], origin[1]
    grid.info.origin.orientation.w = 1.0
    data = []
    for iy in range(height):  # grid row 0 is the image's bottom row
        row = pixels[(height - 1 - iy) * width:(height - iy) * width]
        for value in row:
            occ = (255 - value) / 255.0
            data.append(100 if occ > occupied else 0 if occ < free else -1)
    grid.data = data
    return grid


class MissionMapTopicTest(unittest.TestCase):
    def test_the_mission_flies_on_the_map_from_the_topic(self):
        rospy.init_node("test_mission_map_topic")
        waiting = set()

        def on_log(msg):
            if "waiting for the map on /map" in msg.msg:
                waiting.add(msg.name.lstrip("/"))

        # Each node's own /rosout publisher (rostest starts no rosout node); they repeat the line every 5 s.
        rospy.Subscriber("/rosout", Log, on_log, queue_size=100)
        observer = MissionObserver()
        self.assertTrue(wait_for(lambda: {"roadmap_builder", "mdp_planner"} <= waiting, 60.0), waiting)
        self.assertIsNone(observer.roadmap, "a roadmap before any map")

        grid = read_map_server_yaml(os.path.join(MAPS, "paper_room.yaml"))
        map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        map_pub.publish(grid)
        observer.wait_ready(timeout_s=180.0)
        res, ox, oy = grid.info.resolution, grid.info.origin.position.x, grid.info.origin.position.y
        for state, (x, y) in observer.roadmap.items():
            cell = int((y - oy) / res) * grid.info.width + int((x - ox) / res)
            self.assertEqual(grid.data[cell], 0, "state %d at (%.2f, %.2f) is not a free cell of /map" % (state, x, y))

        # A goal north of the central wall (y = 3 m): the flight passes one of its gaps.
        north = [(s, p) for s, p in observer.roadmap.items() if p[1] > 3.6]
        self.assertTrue(north, "no roadmap state north of the wall")
        goal_state, (gx, gy) = min(north, key=lambda sp: math.hypot(sp[1][0] - START[0], sp[1][1] - START[1]))
        result = None
        for _ in range(60):  # NOT_READY until the planner's estimate on the received map is done
            observer.send_navigate(-1, pose=target_pose(gx, gy, math.pi / 2))
            self.assertNotEqual(observer.wait_done(observer.navigate, 400.0), GoalStatus.ACTIVE)
            result = observer.navigate.get_result()
            if result is None or result.outcome != NavigateToStateResult.NOT_READY:
                break
            rospy.sleep(rospy.Duration(2.0))
        self.assertIsNotNone(result)
        self.assertEqual(result.outcome, NavigateToStateResult.SUCCESS, "%s; %s" % (result.message,
                                                                                    observer.describe()))
        self.assertEqual(result.final_state, goal_state)
        distance, _ = observer.error_to(goal_state)
        self.assertLess(distance, 0.3, observer.describe())


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "mission_map_topic_test", MissionMapTopicTest, sys.argv)
