#!/usr/bin/env python3
"""rostest: mdp_planner with transitions_file plans with the file's estimates instead of estimating: a learned
posterior's failing hop is avoided, the answer's hop probabilities are the file's, and the node logs "transitions
from FILE (84 hops, learned from 7 attempts)"; a file whose roadmap moved a state is refused, naming the file; a
missing file stops the node naming the parameter."""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import roslib.packages
import rospkg
import rospy
import rostest
import yaml
from uav_mdp_nav.srv import Plan, PlanResponse

from rostest_helpers import run_node, start_node_briefly, wait_for

MAPS = os.path.join(rospkg.RosPack().get_path("uav_mdp_nav"), "maps")
MAP = os.path.join(MAPS, "paper_room.yaml")
HOP_LINE = re.compile(r"^  - \{from: (\d+), to: (\d+), probability: ")  # a transitions entry, not an edge
ATTEMPTS = 7


def write_estimate(path):
    """The plan tool's transitions file of paper_room (few samples: quick) and its MDP-R1 path 0 -> 15."""
    plan = roslib.packages.find_node("uav_mdp_nav", "plan")[0]
    done = subprocess.run([plan, "--map", MAP, "--roadmap", os.path.join(MAPS, "paper_room_roadmap.yaml"),
                           "--samples", "10", "--belief-model", "gauss_markov", "--no-cache", "--quiet", "--start",
                           "0", "--goal", "15", "--algorithm", "mdp_r1", "--json", "--write-transitions", path],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
    assert done.returncode == 0, done.stderr.decode()
    return yaml.safe_load(done.stdout)["path"]


def rewrite(source, target, edit_line):
    with open(source) as f:
        lines = f.read().split("\n")
    with open(target, "w") as f:
        f.write("\n".join(edit_line(line) for line in lines))


def failing(hop):
    """The hop's transitions line with 1 success in 20 flights (every failure a collision)."""
    def edit(line):
        match = HOP_LINE.match(line)
        if not match or (int(match.group(1)), int(match.group(2))) != hop:
            return line
        entry = yaml.safe_load(line[4:])
        entry.update(probability=0.05, samples=20, ci95=[0.01, 0.2], successes=1, collisions=19, misses=0,
                     lost_localization=0, timeouts=0, reattached=[])
        return "  - " + yaml.safe_dump(entry, default_flow_style=True, width=100000).strip()
    return edit


def probabilities(path):
    with open(path) as f:
        return {(t["from"], t["to"]): t["probability"] for t in yaml.safe_load(f)["transitions"]}


class PlannerTransitionsFileTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_planner_transitions_file")
        cls.dir = tempfile.mkdtemp(prefix="planner_transitions_")
        cls.estimated = os.path.join(cls.dir, "estimated.yaml")
        cls.path = write_estimate(cls.estimated)
        assert len(cls.path) >= 3, cls.path

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_a_learned_file_is_planned_with(self):
        hop = (self.path[0], self.path[1])
        learned = os.path.join(self.dir, "learned.yaml")
        rewrite(self.estimated, learned, failing(hop))
        with open(learned, "a") as f:
            f.write("# Posterior: a Beta prior of the Monte Carlo estimates of '%s' weighted as 20 flights, updated "
                    "by %d hop attempts flown in:\n#   flight.bag\n" % (self.estimated, ATTEMPTS))
        binary = roslib.packages.find_node("uav_mdp_nav", "mdp_planner")[0]
        process = subprocess.Popen([binary, "__name:=mdp_planner_learned", "_map_file:=" + MAP,
                                    "_transitions_file:=" + learned, "_belief_model:=gauss_markov",
                                    "_use_cache:=false"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        output = []
        reader = threading.Thread(target=lambda: output.extend(iter(process.stdout.readline, b"")), daemon=True)
        reader.start()
        try:
            rospy.wait_for_service("/plan", timeout=60)
            proxy = rospy.ServiceProxy("/plan", Plan)
            plan = lambda: proxy(start_state=0, goal_state=15, algorithm="mdp_r1")
            # No rollouts: ready as soon as the roadmap arrives.
            self.assertTrue(wait_for(lambda: "not ready" not in plan().message, 30, poll_s=0.2))
            answer = plan()
        finally:
            process.send_signal(signal.SIGINT)  # a clean shutdown flushes the node's buffered stdout
            try:
                process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
            reader.join(timeout=5)
        log = b"".join(output).decode(errors="replace")
        self.assertTrue(answer.success, answer.message)
        self.assertEqual(answer.status, PlanResponse.OK)
        self.assertEqual((answer.path[0], answer.path[-1]), (0, 15))
        hops = list(zip(answer.path, answer.path[1:]))
        self.assertNotIn(hop, hops, "the hop the flights found failing is still flown")
        file_p = probabilities(learned)
        for k, h in enumerate(hops):
            self.assertAlmostEqual(answer.hop_probabilities[k], file_p[h], places=12)
        self.assertIn("transitions from %s (84 hops, learned from %d attempts)" % (learned, ATTEMPTS), log)
        self.assertNotIn("estimating", log)

    def test_a_file_of_another_roadmap_is_refused_naming_it(self):
        moved = os.path.join(self.dir, "moved.yaml")
        rewrite(self.estimated, moved, lambda line: re.sub(r"\{id: 3, x: 2\.6,", "{id: 3, x: 2.603,", line))
        with open(moved) as f:
            self.assertIn("{id: 3, x: 2.603,", f.read())
        output = start_node_briefly("mdp_planner", "transition estimate failed", ("map_file", MAP),
                                    ("transitions_file", moved), ("belief_model", "gauss_markov"),
                                    ("use_cache", "false"))
        self.assertIn("transitions file '%s' is for another roadmap: it has state 3 at (2.603" % moved, output)


    def test_a_missing_file_stops_the_node_naming_the_parameter(self):
        missing = os.path.join(self.dir, "none.yaml")
        code, output = run_node("mdp_planner", ("map_file", MAP), ("transitions_file", missing),
                                ("belief_model", "gauss_markov"))
        self.assertNotEqual(code, 0)
        self.assertIn("'transitions_file': no file '%s'" % missing, output)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "planner_transitions_file_test", PlannerTransitionsFileTest, sys.argv)
