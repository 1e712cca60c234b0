#!/usr/bin/env python3
"""rostest: NaN/inf in targets, poses and cmd_vel, wrong frames, and invalid parameters get a clear error that
names the value, and the drone is stopped; nothing crashes."""
import math
import sys
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry
from uav_mdp_nav.msg import ControllerStatus

from rostest_helpers import run_node, start_node_briefly, wait_for


def pose_stamped(x, y, frame="map"):
    msg = PoseStamped()
    msg.header.frame_id = frame
    msg.pose.position.x = x
    msg.pose.position.y = y
    msg.pose.orientation.w = 1.0
    return msg


class BadInputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_controller_bad_input")
        cls.lock = threading.Lock()
        cls.truth = None
        cls.status = None
        cls.ctrl_cmds = []
        cls.pose_override = None
        cls.pose_pub = rospy.Publisher("/test/pose", Odometry, queue_size=10)
        cls.target_pub = rospy.Publisher("/controller/target", PoseStamped, queue_size=1, latch=True)
        cls.sim_cmd_pub = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        rospy.Subscriber("/ground_truth/odom", Odometry, cls.on_truth)
        rospy.Subscriber("/controller/status", ControllerStatus, cls.on_status)
        rospy.Subscriber("/controller/cmd_vel", Twist, cls.on_ctrl_cmd)
        assert wait_for(lambda: cls.truth is not None and cls.status is not None, 60.0), "no sim or controller"

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth = msg
        relayed = msg if cls.pose_override is None else cls.pose_override(msg)
        cls.pose_pub.publish(relayed)

    @classmethod
    def on_status(cls, msg):
        with cls.lock:
            cls.status = msg

    @classmethod
    def on_ctrl_cmd(cls, msg):
        with cls.lock:
            cls.ctrl_cmds.append(msg)

    def wait_stopped_with(self, text):
        ok = wait_for(lambda: self.status.mode == ControllerStatus.STOPPED and text in self.status.reason, 30.0)
        self.assertTrue(ok, "expected STOPPED naming '%s'; last status %s" % (text, self.status))
        with self.lock:
            BadInputTest.ctrl_cmds = []
        self.assertTrue(wait_for(lambda: len(self.ctrl_cmds) >= 5, 30.0))
        with self.lock:
            for cmd in self.ctrl_cmds:
                self.assertEqual((cmd.linear.x, cmd.angular.z), (0.0, 0.0))

    def fly_towards(self, x, y):
        self.target_pub.publish(pose_stamped(x, y))
        self.assertTrue(wait_for(lambda: self.status.mode == ControllerStatus.DFL and self.status.target.x == x, 30.0),
                        "controller did not take a valid target; last status %s" % self.status)

    def test_nan_target_is_rejected_and_stops(self):
        self.fly_towards(2.0, 0.0)
        self.target_pub.publish(pose_stamped(float("nan"), 1.0))
        self.wait_stopped_with("position.x")

    def test_target_in_wrong_frame_is_rejected(self):
        self.fly_towards(2.5, 0.0)
        self.target_pub.publish(pose_stamped(1.0, 1.0, frame="base_link"))
        self.wait_stopped_with("frame 'base_link'")

    def test_inf_pose_stops_the_drone(self):
        self.fly_towards(3.0, 0.0)

        def corrupt(msg):
            bad = Odometry()
            bad.header = msg.header
            bad.pose.pose.position.x = msg.pose.pose.position.x
            bad.pose.pose.position.y = float("inf")
            bad.pose.pose.orientation = msg.pose.pose.orientation
            return bad

        BadInputTest.pose_override = corrupt
        try:
            self.wait_stopped_with("position.y")
        finally:
            BadInputTest.pose_override = None
        self.assertTrue(wait_for(lambda: self.status.mode == ControllerStatus.DFL, 30.0), "no recovery")

    def test_nan_cmd_vel_stops_the_simulator(self):
        go = Twist()
        go.linear.x = 0.3
        self.assertTrue(wait_for(lambda: (self.sim_cmd_pub.publish(go), self.truth.twist.twist.linear.x == 0.3)[1],
                                 30.0, poll_s=0.1))
        bad = Twist()
        bad.linear.x = float("nan")
        self.assertTrue(wait_for(lambda: (self.sim_cmd_pub.publish(bad), self.truth.twist.twist.linear.x == 0.0)[1],
                                 30.0, poll_s=0.1), "simulator kept flying after a NaN cmd_vel")
        self.assertTrue(math.isfinite(self.truth.pose.pose.position.x))

    def test_invalid_parameters_refuse_to_start_and_name_the_value(self):
        for node_type, param, value in [("switching_controller", "kp1", "-0.3"),
                                        ("switching_controller", "control_rate_hz", "0.0"),
                                        ("switching_controller", "pose_type", "laser"),
                                        ("unicycle_sim", "sim_rate_hz", "-5.0"),
                                        ("unicycle_sim", "noise_mode", "sometimes"),
                                        ("unicycle_sim", "sigma_v", "-1.0")]:
            code, output = run_node(node_type, (param, value))
            self.assertNotEqual(code, 0, "%s started with %s=%s" % (node_type, param, value))
            self.assertIn(param, output, "%s's error does not name %s: %s" % (node_type, param, output))

    def test_an_unknown_parameter_is_named_in_a_warning(self):
        # A misspelt gain would otherwise leave the default in place silently.
        output = start_node_briefly("switching_controller", "unknown parameter", ("kp_1", "0.3"), ("kp2", "0.5"))
        self.assertIn("unknown parameter", output, output)
        self.assertIn("kp_1'", output, output)
        self.assertIn("brief_switching_controller", output, output)  # the node
        self.assertNotIn("kp2'", output, output)  # a known key is not warned about


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "controller_bad_input", BadInputTest, sys.argv)
