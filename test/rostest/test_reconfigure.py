#!/usr/bin/env python3
"""rostest: dynamic_reconfigure through dynamic_reconfigure.client. An accepted value takes effect (the
executive's startup_timeout_s in its NOT_READY result, the watchdog's heartbeat_timeout_s on /diagnostics, the
parameter server and parameter_updates); a bad value is rejected, the old one kept, and the log names the field; a
parameter that enters the transition estimate is not offered at all."""
import sys
import time
import unittest

import actionlib
import dynamic_reconfigure.client
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Log

from recorder import Recorder
from rostest_helpers import wait_for
from uav_mdp_nav.msg import NavigateToStateAction, NavigateToStateGoal, NavigateToStateResult


def client(node):
    return dynamic_reconfigure.client.Client(node, timeout=60)


class ReconfigureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_reconfigure")
        cls.logs = Recorder("/rosout", Log)
        cls.diagnostics = Recorder("/diagnostics", DiagnosticArray)
        # The nodes' log messages only reach the test once it is connected to each node's /rosout publisher.
        assert wait_for(lambda: cls.logs.sub.get_num_connections() >= 3, 60.0), "not connected to the nodes' logs"
        cls.executive = client("/mission_executive")
        cls.detector = client("/aruco_detector")
        cls.watchdog = client("/cmd_vel_watchdog")

    def logged(self, node, *words):
        return any(log.name == node and all(w in log.msg for w in words) for log in self.logs.values())

    def test_accepted_timeout_takes_effect_on_the_next_mission(self):
        config = self.executive.update_configuration({"startup_timeout_s": 1.5})
        self.assertAlmostEqual(config["startup_timeout_s"], 1.5)
        self.assertAlmostEqual(rospy.get_param("/mission_executive/startup_timeout_s"), 1.5)
        self.assertTrue(wait_for(lambda: abs(self.executive.get_configuration(timeout=5)["startup_timeout_s"] - 1.5)
                                 < 1e-9, 10.0), "parameter_updates does not carry the change")
        # Nothing else runs: the mission waits for the roadmap and gives up after the new timeout, not the file's.
        navigate = actionlib.SimpleActionClient("navigate", NavigateToStateAction)
        self.assertTrue(navigate.wait_for_server(rospy.Duration(60.0)))
        start = time.time()
        navigate.send_goal(NavigateToStateGoal(goal_state=3, algorithm="astar", goal_heading_rad=float("nan")))
        self.assertTrue(navigate.wait_for_result(rospy.Duration(60.0)))
        waited_s = time.time() - start
        result = navigate.get_result()
        self.assertEqual(result.outcome, NavigateToStateResult.NOT_READY, result.message)
        self.assertIn("startup_timeout_s (1.500000 s)", result.message)
        self.assertLess(waited_s, 30.0)  # the file's 120 s would not end it

    def test_bad_value_is_rejected_naming_the_field(self):
        before = self.executive.get_configuration(timeout=5)["xy_goal_tolerance_m"]
        config = self.executive.update_configuration({"xy_goal_tolerance_m": -0.3})
        self.assertAlmostEqual(config["xy_goal_tolerance_m"], before)
        self.assertTrue(wait_for(lambda: self.logged("/mission_executive", "rejected", "xy_goal_tolerance_m"), 10.0),
                        "no log naming the field")
        self.assertAlmostEqual(rospy.get_param("/mission_executive/xy_goal_tolerance_m"), before)

        # The detector's cross-field rule: the largest threshold window may not be below the smallest.
        window = self.detector.get_configuration(timeout=5)["threshold_window_max_px"]
        config = self.detector.update_configuration({"threshold_window_max_px": 3})
        self.assertEqual(config["threshold_window_max_px"], window)
        self.assertTrue(wait_for(lambda: self.logged("/aruco_detector", "rejected", "threshold_window_max_px"),
                                 10.0), "no log naming the field")
        config = self.detector.update_configuration({"threshold_window_max_px": window + 10})
        self.assertEqual(config["threshold_window_max_px"], window + 10)

    def test_estimate_parameters_are_not_offered(self):
        offered = {p["name"] for p in self.detector.get_parameter_descriptions(timeout=5)}
        self.assertIn("threshold_window_min_px", offered)
        self.assertNotIn("max_range_m", offered)  # enters the estimate: changes only on restart
        with self.assertRaises(dynamic_reconfigure.DynamicReconfigureParameterException):
            self.detector.update_configuration({"max_range_m": 2.0})

    def test_watchdog_timeout_takes_effect(self):
        def reported_timeout():
            for msg in reversed(self.diagnostics.values()):
                for status in msg.status:
                    if status.name.endswith("cmd_vel_watchdog: link"):
                        return {v.key: v.value for v in status.values}.get("heartbeat_timeout_s")
            return None

        self.assertTrue(wait_for(lambda: reported_timeout() is not None, 30.0), "no link diagnostics")
        self.assertAlmostEqual(float(reported_timeout()), 0.5)
        config = self.watchdog.update_configuration({"heartbeat_timeout_s": 2.5})
        self.assertAlmostEqual(config["heartbeat_timeout_s"], 2.5)
        self.assertTrue(wait_for(lambda: float(reported_timeout()) == 2.5, 30.0),
                        "diagnostics still report %s" % reported_timeout())


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "reconfigure", ReconfigureTest, sys.argv)
