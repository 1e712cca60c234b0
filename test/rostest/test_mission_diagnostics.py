#!/usr/bin/env python3
"""rostest: every node of the simulated mission publishes its status on /diagnostics (diagnostic_updater), all OK
while a mission flies; a stopped camera turns the detector's camera rate ERROR within a few seconds of sim time;
the aggregator groups them on /diagnostics_agg."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from std_msgs.msg import Float64
from uav_mdp_nav.msg import NavigateToStateGoal

from mission_helpers import MissionObserver
from rostest_helpers import wait_for

NODES = ("unicycle_sim", "aruco_detector", "ekf_localization", "roadmap_builder", "mdp_planner",
         "switching_controller", "cmd_vel_watchdog", "mission_executive")
CAMERA_RATE = "aruco_detector: camera/image_raw rate"
# The rate window is 5 updates of 1 s: no image for 5 s is ERROR; 3 s of margin for the update period and receipt.
ERROR_WITHIN_S = 8.0


class MissionDiagnosticsTest(unittest.TestCase):
    observer = None

    @classmethod
    def setUpClass(cls):
        cls.lock = threading.Lock()
        cls.latest = {}  # status name -> (sim stamp, DiagnosticStatus)
        cls.aggregated = []
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics, queue_size=100)
        rospy.Subscriber("/diagnostics_agg", DiagnosticArray, lambda m: cls.aggregated.append(m), queue_size=10)
        cls.camera_stop = rospy.Publisher("/sim/camera_stop", Float64, queue_size=1)
        cls.observer = MissionObserver()
        cls.observer.wait_ready()

    @classmethod
    def on_diagnostics(cls, msg):
        with cls.lock:
            for status in msg.status:
                cls.latest[status.name] = (msg.header.stamp.to_sec(), status)

    def statuses_since(self, sim_s):
        with self.lock:
            return {name: s for name, (stamp, s) in self.latest.items() if stamp >= sim_s}

    def test_1_every_node_is_ok_in_flight_then_a_stopped_camera_is_an_error(self):
        o = self.observer
        o.send_navigate(6, heading=0.0, algorithm="astar")
        self.assertTrue(o.wait_phase(("HOPPING",), 600.0), o.phases)
        # Two updates within the flight: every status published since then, from every node, is OK.
        flying_s = rospy.get_rostime().to_sec()
        self.assertTrue(wait_for(lambda: rospy.get_rostime().to_sec() > flying_s + 2.5, 30.0))
        statuses = self.statuses_since(flying_s)
        for node in NODES:
            self.assertTrue(any(name.startswith(node + ": ") for name in statuses), (node, sorted(statuses)))
        not_ok = {name: (s.level, s.message) for name, s in statuses.items() if s.level != DiagnosticStatus.OK}
        self.assertEqual(not_ok, {}, o.phases)
        self.assertIn(CAMERA_RATE, statuses)
        self.assertTrue(any(s.name == "/Localization" for m in self.aggregated for s in m.status),
                        "no Localization group on /diagnostics_agg")

        self.assertTrue(wait_for(lambda: self.camera_stop.get_num_connections() > 0, 30.0))
        stop_s = rospy.get_rostime().to_sec()
        self.camera_stop.publish(Float64(600.0))

        def camera_error():
            status = self.statuses_since(stop_s).get(CAMERA_RATE)
            return status is not None and status.level == DiagnosticStatus.ERROR

        self.assertTrue(wait_for(camera_error, 60.0), self.statuses_since(stop_s).get(CAMERA_RATE))
        with self.lock:
            error_s = self.latest[CAMERA_RATE][0]
        self.assertLessEqual(error_s - stop_s, ERROR_WITHIN_S)
        sim_camera = self.statuses_since(stop_s).get("unicycle_sim: camera rate")
        self.assertIsNotNone(sim_camera)
        self.assertEqual(sim_camera.level, DiagnosticStatus.ERROR, sim_camera.message)


if __name__ == "__main__":
    rospy.init_node("test_mission_diagnostics")
    rostest.rosrun("uav_mdp_nav", "mission_diagnostics", MissionDiagnosticsTest, sys.argv)
