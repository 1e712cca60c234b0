#!/usr/bin/env python3
"""rostest: navigation nodes killed mid-hop (`rosnode kill`, as an operator or a crash would). The switching
controller: within node_loss_timeout_s (1 s) + slack of sim time the executive HOLDS naming it, the drone's flown
command is zero, and after the respawn the mission SUCCEEDS. The planner and the roadmap builder: the flight in hand
goes on to SUCCESS and, once they are respawned, the next goal plans and SUCCEEDS. The executive (last: it is not
respawned): cmd_vel_watchdog zeroes the drone's command within heartbeat_timeout_s + slack. The measured numbers are
logged (docs/node_loss.md)."""
import math
import subprocess
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from uav_mdp_nav.msg import MissionStatus, NavigateToStateGoal

from mission_helpers import MissionObserver, outcome_name
from rostest_helpers import wait_for

REACHED_M = 0.2
NODE_LOSS_TIMEOUT_S = 1.0  # config/mission_executive.yaml
DETECTION_SLACK_S = 1.0  # the executive's step and the status's rate, in sim time
STOP_SLACK_S = 1.0  # the simulator's cmd_vel_timeout_s (0.5 s) and its odometry period
STATUS_PERIOD_S = 0.3  # mission/status at 5 Hz, and the executive's step


def kill(node):
    """rosnode kill: the node shuts down (and roslaunch respawns it where navigation.launch says so). Returns the
    sim times before and after the call: the node died in between."""
    before = rospy.get_rostime().to_sec()
    subprocess.run(["rosnode", "kill", node], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=30)
    return before, rospy.get_rostime().to_sec()


def node_up(node):
    try:
        rosgraph.Master("/test_mission_node_loss").lookupNode(node)
        return True
    except (rosgraph.MasterError, OSError):
        return False


class MissionNodeLossTest(unittest.TestCase):
    observer = None

    @classmethod
    def setUpClass(cls):
        cls.observer = MissionObserver()
        cls.observer.wait_ready()
        cls.lock = threading.Lock()
        cls.statuses = []  # (stamp, phase name, message)
        rospy.Subscriber("/mission/status", MissionStatus, cls.on_status, queue_size=50)

    @classmethod
    def on_status(cls, msg):
        with cls.lock:
            cls.statuses.append((msg.header.stamp.to_sec(), msg.phase_name, msg.message))

    def statuses_since(self, sim_start):
        with self.lock:
            return [s for s in self.statuses if s[0] >= sim_start]

    def start_hopping(self, goal_state, heading):
        o = self.observer
        o.navigate.send_goal(NavigateToStateGoal(goal_state=goal_state, goal_heading_rad=heading))
        self.assertTrue(o.wait_phase(("HOPPING",), 300.0), o.phases)
        time.sleep(1.0)  # mid-hop

    def flown_speeds(self, sim_from, sim_to):
        """The simulator's flown (commanded) linear speeds stamped in [sim_from, sim_to]."""
        _, truth = self.observer.sim_logs_since(sim_from)
        return [abs(t[3]) for t in truth if t[0] <= sim_to]

    def zero_from(self, sim_from, sim_to):
        """The sim time after sim_from from which every flown speed up to sim_to is zero (None: never)."""
        _, truth = self.observer.sim_logs_since(sim_from)
        window = [t for t in truth if t[0] <= sim_to]
        moving = [t[0] for t in window if abs(t[3]) >= 1e-6]
        later = [t[0] for t in window if not moving or t[0] > moving[-1]]
        return later[0] if later else None

    def wait_sim(self, sim_time, timeout_s=60.0):
        self.assertTrue(wait_for(lambda: rospy.get_rostime().to_sec() >= sim_time, timeout_s))

    def wait_success(self, state):
        o = self.observer
        result_state = o.wait_done(o.navigate, 400.0)
        result = o.navigate.get_result()
        self.assertEqual(result_state, GoalStatus.SUCCEEDED, o.navigate.get_goal_status_text())
        self.assertEqual(outcome_name(result), "SUCCESS", result.message)
        self.assertLess(o.error_to(state)[0], REACHED_M, o.describe())
        return result

    def test_1_controller_killed_mid_hop_holds_naming_it_then_succeeds(self):
        self.start_hopping(15, math.pi / 2)
        killed, killed_by = kill("/switching_controller")

        def holds():
            return [s for s in self.statuses_since(killed) if s[1] == "HOLDING"]

        self.assertTrue(wait_for(lambda: holds(), 60.0), "no HOLDING: %s" % self.statuses_since(killed))
        detected_s = holds()[0][0] - killed
        held = holds()[0]
        rospy.loginfo("node loss: switching_controller HOLDING %.2f s (sim) after the kill (%.2f s after rosnode "
                      "kill returned): %s", detected_s, held[0] - killed_by, held[2])
        self.assertIn("switching_controller: no status for", held[2])
        self.assertLess(detected_s, NODE_LOSS_TIMEOUT_S + DETECTION_SLACK_S)

        def resumptions():
            return [s for s in self.statuses_since(held[0]) if s[1] != "HOLDING"]

        # Held until the respawned controller is heard: the flown command is zero from the kill + 1 s + slack on.
        self.assertTrue(wait_for(lambda: resumptions(), 60.0), "never resumed: %s" % self.observer.describe())
        resumed = resumptions()[0][0]
        stopped_from = killed_by + NODE_LOSS_TIMEOUT_S + STOP_SLACK_S
        speeds = self.flown_speeds(stopped_from, resumed - STATUS_PERIOD_S)  # the resumed target flies at once
        rospy.loginfo("node loss: switching_controller held %.2f s (sim), flown speeds from kill + %.1f s: max %s "
                      "over %d", resumed - held[0], stopped_from - killed, max(speeds, default=None), len(speeds))
        self.assertTrue(all(v < 1e-6 for v in speeds), speeds)
        zero = self.zero_from(killed, resumed - STATUS_PERIOD_S)
        rospy.loginfo("node loss: switching_controller: flown command zero from %.2f s after the kill",
                      zero - killed if zero is not None else float("nan"))
        result = self.wait_success(15)
        self.assertGreaterEqual(result.reattachments, 1)  # the resumption after HOLDING

    def test_2_planner_and_roadmap_builder_killed_mid_hop_are_respawned(self):
        self.start_hopping(0, 0.0)
        killed, _ = kill("/mdp_planner")
        kill("/roadmap_builder")
        self.wait_success(0)  # the policy in hand flies on
        self.assertFalse([s for s in self.statuses_since(killed) if s[1] == "HOLDING"])
        # Respawned: the next goal is planned again.
        rospy.wait_for_service("/plan", timeout=120.0)
        self.assertTrue(wait_for(lambda: node_up("/roadmap_builder"), 60.0))
        self.start_hopping(15, math.pi / 2)
        self.wait_success(15)

    def test_3_executive_killed_mid_hop_the_watchdog_stops_the_drone(self):
        self.start_hopping(0, 0.0)
        killed, killed_by = kill("/mission_executive")
        stopped_from = killed_by + 0.5 + STOP_SLACK_S  # cmd_vel_watchdog's heartbeat_timeout_s + slack
        self.wait_sim(stopped_from + 3.0)
        speeds = self.flown_speeds(stopped_from, stopped_from + 3.0)
        rospy.loginfo("node loss: mission_executive killed, flown speeds from kill + %.1f s: max %s",
                      stopped_from - killed, max(speeds, default=None))
        zero = self.zero_from(killed, stopped_from + 3.0)
        rospy.loginfo("node loss: mission_executive: flown command zero from %.2f s after the kill",
                      zero - killed if zero is not None else float("nan"))
        self.assertGreater(len(speeds), 3)
        self.assertTrue(all(v < 1e-6 for v in speeds), speeds)


if __name__ == "__main__":
    rospy.init_node("test_mission_node_loss")
    rostest.rosrun("uav_mdp_nav", "mission_node_loss", MissionNodeLossTest, sys.argv)
