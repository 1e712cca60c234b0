#!/usr/bin/env python3
"""A mission on a map of the test's own, outside the package (issue 15 item 3): the test draws two rooms joined by a
door as a map_server PGM + YAML in a temporary directory and launches mission.launch with only map_file, start_xy
and goal_xy (ideal observations, few samples): the roadmap and markers are generated into the test's bundle_dir,
the drone starts exactly at start_xy and the mission arrives at the state goal_xy snapped to (the summary line).
Bad input ends the launch with the reason before any node starts: a goal in the other, sealed room; a marker map of
another map.

Needs the built workspace sourced (catkin's run_tests does it); by hand:
  source .ws/install/setup.bash && /usr/bin/python3 test/unit/tools/test_own_map_mission.py --text
Each launch runs its own master on a free port (ROS_MASTER_URI), ROS_HOME in the temporary directory.
"""
import json
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import unittest

import roslib.packages

PACKAGE = "uav_mdp_nav"
LAUNCH_TIMEOUT_S = 600.0  # wall-time guard; the mission runs on sim time
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def write_two_rooms(directory, name, door):
    """A 6 m x 4 m room (0.05 m cells, origin 0, 0), 0.1 m walls, split at x = 3 by a wall with a 1 m door at
    y in [1.5, 2.5] (door) or none; as test/support/map_files.h draws it. Returns the YAML path."""
    width, height = 120, 80
    rows = []
    for row in range(height):  # row 0 is the top of the image
        iy = height - 1 - row
        line = bytearray()
        for ix in range(width):
            outer = ix < 2 or ix >= width - 2 or iy < 2 or iy >= height - 2
            inner = ix in (59, 60) and not (door and 30 <= iy < 50)
            line.append(0 if outer or inner else 254)
        rows.append(bytes(line))
    with open(os.path.join(directory, name + ".pgm"), "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (width, height) + b"".join(rows))
    yaml = os.path.join(directory, name + ".yaml")
    with open(yaml, "w", encoding="utf-8") as f:
        f.write("image: %s.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
                "free_thresh: 0.196\nmode: trinary\n" % name)
    return yaml


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


class OwnMapMission(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="uav_mdp_nav_own_map_")
        self.dir = self.tmp.name
        self.bundle_dir = os.path.join(self.dir, "generated")
        self.env = dict(os.environ, ROS_HOME=os.path.join(self.dir, "ros"), ROS_LOG_DIR=os.path.join(self.dir, "log"))

    def tearDown(self):
        self.tmp.cleanup()

    def run_command(self, args, timeout_s=LAUNCH_TIMEOUT_S, extra_env=None):
        """Runs args in a session of its own (a timeout ends roslaunch and every node it started); returns (exit
        code, stdout and stderr)."""
        process = subprocess.Popen(args, env=dict(self.env, **(extra_env or {})), cwd=self.dir,
                                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                                   start_new_session=True)
        try:
            output, _ = process.communicate(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            output = process.communicate()[0] + "\n(timed out after %.0f s: %s)" % (timeout_s, " ".join(args))
        return process.returncode, output

    def launch(self, arguments):
        port = free_port()
        return self.run_command(["roslaunch", "--port", str(port), PACKAGE, "mission.launch",
                                 "bundle_dir:=" + self.bundle_dir] + arguments,
                                extra_env={"ROS_MASTER_URI": "http://localhost:%d" % port})

    def bundle(self, arguments):
        tool = roslib.packages.find_node(PACKAGE, "map_bundle")[0]  # the first of devel / install, as roslaunch
        code, output = self.run_command([tool, "--cache-dir", self.bundle_dir,
                                         "--roadmap", "", "--markers", ""] + arguments, timeout_s=120.0)
        self.assertEqual(code, 0, output)
        return json.loads(output[output.index("{"):])

    def test_the_drone_starts_at_start_xy_and_arrives_at_the_snapped_goal(self):
        map_file = write_two_rooms(self.dir, "rooms", door=True)
        # A start 5 cm east of the generated roadmap's first state, so that the executive attaches to it.
        report = self.bundle(["--map", map_file])
        with open(report["roadmap_file"], encoding="utf-8") as f:
            first = re.search(r"\{id: 0, x: ([-0-9.e]+), y: ([-0-9.e]+)\}", f.read())
        self.assertIsNotNone(first, report["roadmap_file"])
        start = (float(first.group(1)) + 0.05, float(first.group(2)))
        goal = (5.0, 3.0) if start[0] < 3.0 else (1.0, 1.0)  # the other room, through the door
        summary = os.path.join(self.dir, "summary.txt")
        code, output = self.launch([
            "map_file:=" + map_file, "start_xy:=%.3f,%.3f" % start, "goal_xy:=%.1f,%.1f" % goal,
            "ideal_observations:=true", "samples:=20", "use_cache:=false", "real_time_factor:=2.0",
            "result_timeout_s:=400.0", "summary_file:=" + summary])
        self.assertTrue(os.path.isfile(summary), output[-4000:])
        with open(summary, encoding="utf-8") as f:
            line = f.read().strip()
        snapped = self.bundle(["--map", map_file, "--goal-xy", "%.1f,%.1f" % goal])["goal"]
        self.assertRegex(line, r"^mission: SUCCESS \(\d+\) to state %d \(goal_xy \(%g, %g\) snapped to state %d " % (
            snapped["state"], goal[0], goal[1], snapped["state"]), output[-4000:])
        final = re.search(r"final error ([0-9.]+) m", line)
        self.assertIsNotNone(final, line)
        self.assertLess(float(final.group(1)), 0.3, line)
        sim_start = re.search(r"unicycle_sim: start \(([-0-9.]+), ([-0-9.]+),", output)
        self.assertIsNotNone(sim_start, output[-4000:])
        self.assertAlmostEqual(float(sim_start.group(1)), start[0], delta=0.006)
        self.assertAlmostEqual(float(sim_start.group(2)), start[1], delta=0.006)
        self.assertEqual(code, 0, output[-4000:])

    def test_a_goal_in_the_sealed_room_ends_the_launch_with_the_reason(self):
        map_file = write_two_rooms(self.dir, "sealed", door=False)
        start_room = self.bundle(["--map", map_file, "--start", "0"])["start"]
        goal = "5.0,3.0" if start_room["x"] < 3.0 else "1.0,1.0"  # the room state 0 is not in
        code, output = self.launch(["map_file:=" + map_file, "start:=0", "goal_xy:=" + goal,
                                    "ideal_observations:=true"])
        self.assertNotEqual(code, 0, output[-4000:])
        self.assertIn("is unreachable from start state 0", output)
        self.assertIn("the goal lies in the free-space region", output)
        self.assertNotIn("mission_executive", output)  # no node started

    def test_a_marker_map_of_another_map_ends_the_launch_naming_it(self):
        map_file = write_two_rooms(self.dir, "rooms", door=True)
        markers = os.path.join(REPO, "maps", "paper_room_markers.yaml")
        code, output = self.launch(["map_file:=" + map_file, "marker_map_file:=" + markers, "goal_xy:=5.0,3.0",
                                    "ideal_observations:=true"])
        self.assertNotEqual(code, 0, output[-4000:])
        self.assertIn("marker_map_file '%s' does not fit map_file '%s'" % (markers, map_file), output)
        self.assertNotIn("mission_executive", output)


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.argv.remove("--text")
        unittest.main(verbosity=2)
    else:
        import rosunit

        rosunit.unitrun(PACKAGE, "test_own_map_mission", OwnMapMission)
