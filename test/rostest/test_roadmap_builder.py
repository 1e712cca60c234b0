#!/usr/bin/env python3
"""rostest: roadmap_builder publishes the map, the roadmap and its markers (latched), builds a PRM on request,
and refuses bad maps and roadmaps with an error naming the file and field."""
import os
import sys
import tempfile
import unittest

import rospkg
import rospy
import rostest
import yaml
from nav_msgs.msg import OccupancyGrid
from uav_mdp_nav.msg import Roadmap
from visualization_msgs.msg import MarkerArray

from rostest_helpers import run_node

MAPS = os.path.join(rospkg.RosPack().get_path("uav_mdp_nav"), "maps")


class RoadmapBuilderTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_roadmap_builder")

    def test_paper_room_map_is_published(self):
        grid = rospy.wait_for_message("/map", OccupancyGrid, timeout=60)
        with open(os.path.join(MAPS, "paper_room.yaml")) as f:
            spec = yaml.safe_load(f)
        self.assertEqual(grid.header.frame_id, "map")
        self.assertAlmostEqual(grid.info.resolution, spec["resolution"], places=6)
        self.assertAlmostEqual(grid.info.origin.position.x, spec["origin"][0])
        self.assertAlmostEqual(grid.info.width * grid.info.resolution, 6.0, places=6)   # a 6 x 8 m room
        self.assertAlmostEqual(grid.info.height * grid.info.resolution, 8.0, places=6)
        occupied = sum(1 for v in grid.data if v == 100)
        free = sum(1 for v in grid.data if v == 0)
        self.assertGreater(occupied, 0)
        self.assertGreater(free, occupied)
        # The outer wall: the bottom-left cell is occupied, the start (0, 0) is free.
        self.assertEqual(grid.data[0], 100)
        col = int((0.0 - grid.info.origin.position.x) / grid.info.resolution)
        row = int((0.0 - grid.info.origin.position.y) / grid.info.resolution)
        self.assertEqual(grid.data[row * grid.info.width + col], 0)

    def test_shipped_roadmap_is_published_unchanged(self):
        roadmap = rospy.wait_for_message("/roadmap", Roadmap, timeout=60)
        with open(os.path.join(MAPS, "paper_room_roadmap.yaml")) as f:
            spec = yaml.safe_load(f)
        self.assertEqual(sorted(n.id for n in roadmap.nodes), sorted(n["id"] for n in spec["nodes"]))
        self.assertEqual(len(roadmap.edges), len(spec["edges"]))
        by_id = {n["id"]: n for n in spec["nodes"]}
        for node in roadmap.nodes:
            self.assertAlmostEqual(node.x, by_id[node.id]["x"])
            self.assertAlmostEqual(node.y, by_id[node.id]["y"])
        self.assertAlmostEqual(roadmap.footprint_radius_m, 0.25)

    def test_markers_show_states_ids_and_edges(self):
        markers = rospy.wait_for_message("/roadmap/markers", MarkerArray, timeout=60)
        by_ns = {}
        for m in markers.markers:
            by_ns.setdefault(m.ns, []).append(m)
        self.assertEqual(len(by_ns["ids"]), 28)
        self.assertEqual(sorted(int(m.text) for m in by_ns["ids"]), list(range(28)))
        self.assertEqual(len(by_ns["states"][0].points), 28)
        self.assertEqual(len(by_ns["edges"][0].points), 2 * len(rospy.wait_for_message("/roadmap", Roadmap).edges))

    def test_prm_is_built_when_no_roadmap_file_is_given(self):
        roadmap = rospy.wait_for_message("/prm/roadmap", Roadmap, timeout=120)
        self.assertEqual(len(roadmap.nodes), 150)
        self.assertGreater(len(roadmap.edges), 150)
        for edge in roadmap.edges:
            self.assertGreater(edge.length_m, 0.0)

    def test_bad_input_is_refused_naming_the_file_and_field(self):
        code, output = run_node("roadmap_builder", ("map_file", "/nonexistent/room.yaml"))
        self.assertNotEqual(code, 0)
        self.assertIn("/nonexistent/room.yaml", output)
        code, output = run_node("roadmap_builder", ("roadmap_file", os.path.join(MAPS, "paper_room_roadmap.yaml")))
        self.assertNotEqual(code, 0)
        self.assertIn("map_file", output)

        with tempfile.TemporaryDirectory() as tmp:
            # A state inside the central obstacle block of paper_room.
            bad_roadmap = os.path.join(tmp, "bad_roadmap.yaml")
            with open(bad_roadmap, "w") as f:
                yaml.safe_dump({"frame_id": "map",
                                "nodes": [{"id": 0, "x": 0.0, "y": 0.0}, {"id": 7, "x": 0.5, "y": 3.0}],
                                "edges": [{"from": 0, "to": 7, "length_m": 3.04}]}, f)
            code, output = run_node("roadmap_builder", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                    ("roadmap_file", bad_roadmap))
            self.assertNotEqual(code, 0)
            self.assertIn("bad_roadmap.yaml", output)
            self.assertIn("7", output)

            bad_map = os.path.join(tmp, "bad_map.yaml")
            with open(bad_map, "w") as f:
                f.write("image: %s\nresolution: -0.05\norigin: [0, 0, 0]\n" % os.path.join(MAPS, "paper_room.pgm"))
            code, output = run_node("roadmap_builder", ("map_file", bad_map))
            self.assertNotEqual(code, 0)
            self.assertIn("resolution", output)

            # A 5 x 1-pixel image: the 0.25 m disc fits nowhere; refused before any sampling.
            with open(os.path.join(tmp, "sliver.pgm"), "wb") as f:
                f.write(b"P5\n5 1\n255\n" + bytes([254] * 5))
            sliver = os.path.join(tmp, "sliver.yaml")
            with open(sliver, "w") as f:
                f.write("image: sliver.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
            code, output = run_node("roadmap_builder", ("map_file", sliver))
            self.assertNotEqual(code, 0)
            self.assertIn("sliver.yaml: no free space for the footprint", output)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "roadmap_builder_test", RoadmapBuilderTest, sys.argv)
