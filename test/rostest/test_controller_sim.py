#!/usr/bin/env python3
"""rostest: the simulated drone reaches a published target under the switching controller, and the controller
stops it when its pose stream stops."""
import math
import sys
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry
from uav_mdp_nav.msg import ControllerStatus

from rostest_helpers import target_pose, wait_for, wrap, yaw_of

EPSILON_M = 0.1
HEADING_TOLERANCE_RAD = 0.05


class ControllerSimTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_controller_sim")
        cls.lock = threading.Lock()
        cls.truth = None
        cls.status = None
        cls.last_cmd = None
        cls.cmds_since_mark = []
        cls.relay = True
        cls.pose_pub = rospy.Publisher("/test/pose", Odometry, queue_size=10)
        cls.target_pub = rospy.Publisher("/controller/target", PoseStamped, queue_size=1, latch=True)
        rospy.Subscriber("/ground_truth/odom", Odometry, cls.on_truth)
        rospy.Subscriber("/controller/status", ControllerStatus, cls.on_status)
        rospy.Subscriber("/cmd_vel", Twist, cls.on_cmd)
        assert wait_for(lambda: cls.truth is not None and cls.status is not None, 60.0), "no sim or controller"

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth = msg
        if cls.relay:
            cls.pose_pub.publish(msg)

    @classmethod
    def on_status(cls, msg):
        with cls.lock:
            cls.status = msg

    @classmethod
    def on_cmd(cls, msg):
        with cls.lock:
            cls.last_cmd = msg
            cls.cmds_since_mark.append(msg)

    def send_target(self, x, y, theta):
        self.target_pub.publish(target_pose(x, y, theta))

    def status_for(self, x, y, mode):
        s = self.status
        return s is not None and s.mode == mode and abs(s.target.x - x) < 1e-9 and abs(s.target.y - y) < 1e-9

    def test_1_reaches_target_within_epsilon(self):
        x, y, theta = 1.2, 1.6, -1.0
        self.send_target(x, y, theta)
        arrived = wait_for(lambda: self.status_for(x, y, ControllerStatus.ARRIVED), 300.0)
        with self.lock:
            truth = self.truth
            status = self.status
        self.assertTrue(arrived, "no ARRIVED; last status %s" % status)
        position_error = math.hypot(truth.pose.pose.position.x - x, truth.pose.pose.position.y - y)
        heading_error = abs(wrap(yaw_of(truth.pose.pose.orientation) - theta))
        self.assertLess(position_error, EPSILON_M)
        self.assertLess(heading_error, HEADING_TOLERANCE_RAD)
        self.assertEqual(status.command.linear.x, 0.0)
        self.assertEqual(status.command.angular.z, 0.0)

    def test_2_stale_pose_stops_the_drone(self):
        x, y = -1.5, 1.0
        self.send_target(x, y, 0.0)
        self.assertTrue(wait_for(lambda: self.status_for(x, y, ControllerStatus.DFL), 60.0))
        self.assertTrue(wait_for(lambda: self.last_cmd is not None and abs(self.last_cmd.linear.x) > 0.05, 60.0),
                        "the drone never got going")
        ControllerSimTest.relay = False
        stopped = wait_for(lambda: self.status is not None and self.status.mode == ControllerStatus.STOPPED, 30.0)
        self.assertTrue(stopped, "controller kept flying on a stale pose; last status %s" % self.status)
        self.assertIn("stale", self.status.reason)
        # From now on every command is zero.
        with self.lock:
            ControllerSimTest.cmds_since_mark = []
        self.assertTrue(wait_for(lambda: len(self.cmds_since_mark) >= 10, 30.0))
        with self.lock:
            cmds = list(self.cmds_since_mark)
        for cmd in cmds:
            self.assertEqual((cmd.linear.x, cmd.angular.z), (0.0, 0.0))
        # The simulator flies what it is told: zero.
        self.assertTrue(wait_for(lambda: self.truth.twist.twist.linear.x == 0.0, 10.0))

    def test_3_resumes_when_the_pose_returns(self):
        ControllerSimTest.relay = True
        resumed = wait_for(lambda: self.status is not None and self.status.mode == ControllerStatus.DFL, 30.0)
        self.assertTrue(resumed, "did not resume; last status %s" % self.status)
        self.assertEqual(self.status.reason, "")


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "controller_sim", ControllerSimTest, sys.argv)
