#!/usr/bin/env python3
"""rostest: unicycle_sim's fault injection and collision truth. sim/camera_blackout = 2 s: the observation arrays
stamped in those 2 s are empty, the ones before and after are not. Flown west into the wall at 0.3 m/s:
ground_truth/collision goes true (latched; false before), the drone stops where its 0.25 m disc touches the wall face
(x = -0.9 + 0.25) and stays there whatever cmd_vel says."""
import sys
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool, Float64
from uav_mdp_nav.msg import MarkerObservationArray

from recorder import Recorder
from rostest_helpers import wait_for

WALL_FACE_X = -0.9
RADIUS_M = 0.25


class SimFaultsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_faults")
        # (stamp, number of observations) per array; the true position; the collision flags.
        cls.arrays = Recorder("/markers/observations", MarkerObservationArray,
                              lambda m: (m.header.stamp.to_sec(), len(m.observations)), queue_size=50)
        cls.truth = Recorder("/ground_truth/odom", Odometry, lambda m: m.pose.pose.position)
        cls.collision = Recorder("/ground_truth/collision", Bool, lambda m: m.data)
        cls.blackout = rospy.Publisher("/sim/camera_blackout", Float64, queue_size=1)
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        assert wait_for(lambda: cls.arrays.count() >= 10 and cls.truth.count() and cls.collision.count(), 120.0)

    def test_1_blackout_hides_every_marker_for_its_duration(self):
        self.assertTrue(wait_for(lambda: self.blackout.get_num_connections() > 0, 30.0))
        before = [n for _, n in self.arrays.values()]
        self.assertTrue(all(n >= 1 for n in before[-5:]), before[-5:])
        start = rospy.Time.now().to_sec()
        self.blackout.publish(Float64(2.0))
        self.assertTrue(wait_for(lambda: self.arrays.latest()[0] > start + 3.5, 60.0))
        arrays = self.arrays.values()
        during = [n for t, n in arrays if start + 0.3 < t < start + 1.9]
        after = [n for t, n in arrays if t > start + 2.3]
        self.assertGreaterEqual(len(during), 10)
        self.assertTrue(all(n == 0 for n in during), during)
        self.assertTrue(after and all(n >= 1 for n in after), after)

    def test_2_flying_into_the_wall_is_a_collision_and_the_drone_stays(self):
        self.assertEqual(self.collision.values()[0], False)
        self.assertTrue(wait_for(lambda: self.cmd.get_num_connections() > 0, 30.0))
        forward = Twist()
        forward.linear.x = 0.3
        deadline = time.time() + 60.0
        while not self.collision.latest() and time.time() < deadline:
            self.cmd.publish(forward)
            time.sleep(0.05)
        self.assertTrue(self.collision.latest(), "no collision reported")
        time.sleep(0.5)
        crash_x = self.truth.latest().x
        self.assertAlmostEqual(crash_x, WALL_FACE_X + RADIUS_M, delta=0.02)
        for _ in range(40):  # 2 s of wall time of commands: ignored
            self.cmd.publish(forward)
            time.sleep(0.05)
        self.assertAlmostEqual(self.truth.latest().x, crash_x, delta=1e-6)
        self.assertTrue(self.collision.latest())


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "sim_faults", SimFaultsTest, sys.argv)
