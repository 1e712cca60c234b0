#!/usr/bin/env python3
"""rostest: the map comes from /map, published here (latched) after the nodes started: roadmap_builder builds its
roadmap on those cells and serves them on static_map (nav_msgs/GetMap) and map_metadata, mdp_planner estimates on
them and plans through the door; a roadmap_builder whose map topic never comes says it waits, within a second; a
marker map of another map stops the planner (belief_model ekf) naming the file."""
import os
import sys
import unittest

import rospy
import rostest
from nav_msgs.msg import MapMetaData, OccupancyGrid
from nav_msgs.srv import GetMap
from uav_mdp_nav.msg import Roadmap
from uav_mdp_nav.srv import Plan

from rostest_helpers import run_node, start_node_briefly, wait_for

MAPS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "maps")
WIDTH, HEIGHT, RESOLUTION = 120, 80, 0.05


def two_rooms():
    """A 6 m x 4 m room, 0.1 m walls, split at x = 3 by a wall with a 1 m door at y in [1.5, 2.5] (row 0 at the
    bottom, as nav_msgs/OccupancyGrid)."""
    grid = OccupancyGrid()
    grid.header.frame_id = "map"
    grid.info.width, grid.info.height, grid.info.resolution = WIDTH, HEIGHT, RESOLUTION
    grid.info.origin.orientation.w = 1.0
    data = []
    for iy in range(HEIGHT):
        for ix in range(WIDTH):
            outer = ix < 2 or ix >= WIDTH - 2 or iy < 2 or iy >= HEIGHT - 2
            inner = ix in (59, 60) and not 30 <= iy < 50
            data.append(100 if outer or inner else 0)
    grid.data = data
    return grid


class MapTopicTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_map_topic")
        cls.grid = two_rooms()
        cls.map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        cls.map_pub.publish(cls.grid)
        cls.roadmap = None
        cls.metadata = None
        rospy.Subscriber("/roadmap", Roadmap, lambda m: setattr(cls, "roadmap", m))
        rospy.Subscriber("/map_metadata", MapMetaData, lambda m: setattr(cls, "metadata", m))
        assert wait_for(lambda: cls.roadmap is not None, 120), "no /roadmap"

    def test_the_roadmap_lies_in_the_free_cells_of_the_topic_map(self):
        self.assertGreaterEqual(len(self.roadmap.nodes), 30)
        for node in self.roadmap.nodes:
            ix, iy = int(node.x / RESOLUTION), int(node.y / RESOLUTION)
            self.assertEqual(self.grid.data[iy * WIDTH + ix], 0, "state %d at (%.2f, %.2f)" % (node.id, node.x, node.y))
        east = [n for n in self.roadmap.nodes if n.x > 3.1]
        west = [n for n in self.roadmap.nodes if n.x < 2.9]
        self.assertTrue(east and west)

    def test_static_map_and_map_metadata_serve_the_grid(self):
        rospy.wait_for_service("/static_map", timeout=30)
        served = rospy.ServiceProxy("/static_map", GetMap)().map
        self.assertEqual((served.info.width, served.info.height), (WIDTH, HEIGHT))
        self.assertAlmostEqual(served.info.resolution, RESOLUTION, places=6)
        self.assertEqual(list(served.data), list(self.grid.data))
        self.assertEqual(served.header.frame_id, "map")
        self.assertTrue(wait_for(lambda: self.metadata is not None, 10), "no /map_metadata")
        self.assertEqual((self.metadata.width, self.metadata.height), (WIDTH, HEIGHT))

    def test_the_planner_plans_through_the_door_on_the_topic_map(self):
        rospy.wait_for_service("/plan", timeout=120)
        plan = rospy.ServiceProxy("/plan", Plan)
        west = min(self.roadmap.nodes, key=lambda n: n.x)
        east = max(self.roadmap.nodes, key=lambda n: n.x)

        def answer():
            reply = plan(start_state=west.id, goal_state=east.id, algorithm="astar", use_start_heading=False,
                         start_heading_rad=0.0)
            return reply if "not ready" not in reply.message else None

        reply = wait_for(answer, 240, poll_s=0.5)
        self.assertIsNotNone(reply, "the estimate never became ready")
        self.assertTrue(reply.success, reply.message)
        self.assertEqual(reply.path[0], west.id)
        self.assertEqual(reply.path[-1], east.id)

    def test_a_marker_map_of_another_map_stops_the_planner_naming_it(self):
        # paper_room's markers are not on the walls of the two rooms published on /map.
        markers = os.path.join(MAPS, "paper_room_markers.yaml")
        code, output = run_node("mdp_planner", ("map_topic", "map"), ("belief_model", "ekf"),
                                ("marker_map_file", markers))
        self.assertNotEqual(code, 0)
        self.assertIn("marker_map_file '%s' does not fit the map on topic /map: " % markers, output)
        self.assertIn("markers are not on its walls", output)

    def test_a_map_that_never_comes_is_waited_for_with_a_message(self):
        output = start_node_briefly("roadmap_builder", "waiting for the map on", ("map_topic", "never_map"),
                                    timeout_s=20.0)
        self.assertIn("roadmap_builder: waiting for the map on /never_map (nav_msgs/OccupancyGrid", output)
        self.assertNotIn("FATAL", output)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "map_topic_test", MapTopicTest, sys.argv)
