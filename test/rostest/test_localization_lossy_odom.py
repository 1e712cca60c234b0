#!/usr/bin/env python3
"""rostest: ekf_localization on an odom stream that loses two readings of three, the switching controller turning the
drone in place on the belief with markers in view. A lost reading during a turn is unknown motion to the EKF: the
observations after it correct the heading, so each turn ends within 0.05 rad of its target by ground truth. (Taken
as the next reading's motion, the gap leaves the filter ~0.1 rad off and too sure to accept the observations.)"""
import math
import sys
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped, PoseStamped
from nav_msgs.msg import Odometry
from uav_mdp_nav.msg import ControllerStatus

from rostest_helpers import target_pose, wait_for, wrap, yaw_of

X, Y = 1.2, 1.0  # paper_room state 6: the east wall's markers 5-7 are 3.7-3.9 m away
HEADINGS = [0.6, -0.6, 0.0]
HEADING_TOLERANCE_RAD = 0.05
KEEP_EVERY = 3  # two readings of three lost: gaps of 0.5 s


class LossyOdomTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_localization_lossy_odom")
        cls.lock = threading.Lock()
        cls.truth = None  # (stamp, theta)
        cls.belief = None  # (stamp, theta, std)
        cls.status = None
        cls.relayed = cls.dropped = 0
        cls.lossy_pub = rospy.Publisher("/odom_lossy", Odometry, queue_size=20)
        cls.target_pub = rospy.Publisher("/controller/target", PoseStamped, queue_size=1, latch=True)
        rospy.Subscriber("/odom", Odometry, cls.on_odom, queue_size=20)
        rospy.Subscriber("/ground_truth/odom", Odometry, cls.on_truth, queue_size=100)
        rospy.Subscriber("/belief", PoseWithCovarianceStamped, cls.on_belief, queue_size=100)
        rospy.Subscriber("/controller/status", ControllerStatus, cls.on_status)
        assert wait_for(lambda: cls.truth and cls.belief and cls.status is not None, 90.0), "no sim, EKF or controller"

    @classmethod
    def on_odom(cls, msg):
        with cls.lock:
            n = cls.relayed + cls.dropped
            if n % KEEP_EVERY != 0:
                cls.dropped += 1
                return
            cls.relayed += 1
        cls.lossy_pub.publish(msg)

    @classmethod
    def on_truth(cls, msg):
        with cls.lock:
            cls.truth = (msg.header.stamp.to_sec(), yaw_of(msg.pose.pose.orientation))

    @classmethod
    def on_belief(cls, msg):
        with cls.lock:
            cls.belief = (msg.header.stamp.to_sec(), yaw_of(msg.pose.pose.orientation), math.sqrt(msg.pose.covariance[35]))

    @classmethod
    def on_status(cls, msg):
        with cls.lock:
            cls.status = msg

    def arrived_at(self, theta):
        s = self.status
        return s is not None and s.mode == ControllerStatus.ARRIVED and abs(s.target.theta - theta) < 1e-6

    def test_turns_end_at_their_heading_by_ground_truth(self):
        for theta in HEADINGS:
            self.target_pub.publish(target_pose(X, Y, theta))
            self.assertTrue(wait_for(lambda: self.arrived_at(theta), 120.0),
                            "heading %.2f not reached; last status %s" % (theta, self.status))
            # 2 s of sim time at rest: readings and observations settle the belief, the controller flies it out.
            settle_until = rospy.get_time() + 2.0
            wait_for(lambda: rospy.get_time() >= settle_until and self.arrived_at(theta), 60.0)
            stamp = rospy.get_time()
            self.assertTrue(wait_for(lambda: self.truth[0] >= stamp, 10.0), "no fresh ground truth")
            with self.lock:
                truth, belief = self.truth, self.belief
            rospy.loginfo("lossy odom: target %.2f, truth %.3f, belief %.3f (std %.3f), %d readings relayed, %d "
                          "dropped", theta, truth[1], belief[1], belief[2], self.relayed, self.dropped)
            self.assertLess(abs(wrap(truth[1] - theta)), HEADING_TOLERANCE_RAD,
                            "target %.2f: truth %.3f, belief %.3f (std %.3f)" % (theta, truth[1], belief[1],
                                                                                 belief[2]))
        self.assertGreater(self.dropped, 5)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "localization_lossy_odom", LossyOdomTest, sys.argv)
