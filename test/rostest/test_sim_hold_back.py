#!/usr/bin/env python3
"""rostest: unicycle_sim with obstacles_hold_back. Flown west into the wall at 0.3 m/s for 12 s (6 s past the wall):
the drone is held where its 0.25 m disc meets the wall face (x = -0.9 + 0.25), ground_truth/collision stays false;
then it turns in place there (the heading changes, the position does not) and flies back east, away from the wall."""
import math
import sys
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool

from recorder import Recorder
from rostest_helpers import wait_for

WALL_FACE_X = -0.9
RADIUS_M = 0.25


def heading(pose):
    q = pose.orientation
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class SimHoldBackTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_hold_back")
        cls.truth = Recorder("/ground_truth/odom", Odometry, lambda m: m.pose.pose)
        cls.collision = Recorder("/ground_truth/collision", Bool, lambda m: m.data)
        cls.cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=1)
        assert wait_for(lambda: cls.truth.count() and cls.collision.count(), 60.0)
        assert wait_for(lambda: cls.cmd.get_num_connections() > 0, 30.0)

    def fly(self, linear, angular, sim_s):
        command = Twist()
        command.linear.x = linear
        command.angular.z = angular
        end = rospy.Time.now().to_sec() + sim_s
        deadline = time.time() + 60.0
        while rospy.Time.now().to_sec() < end and time.time() < deadline:
            self.cmd.publish(command)
            time.sleep(0.05)
        self.cmd.publish(Twist())
        time.sleep(0.5)

    def test_the_wall_holds_the_drone_back_without_a_crash(self):
        self.fly(0.3, 0.0, 12.0)
        held = self.truth.latest()
        self.assertAlmostEqual(held.position.x, WALL_FACE_X + RADIUS_M, delta=0.03)
        self.assertTrue(all(not c for c in self.collision.values()), self.collision.values())

        self.fly(0.0, 0.5, 6.0)  # about 3 rad: facing east again
        turned = self.truth.latest()
        self.assertAlmostEqual(turned.position.x, held.position.x, delta=0.05)
        self.assertGreater(abs(math.remainder(heading(turned) - heading(held), 2.0 * math.pi)), 1.5)

        self.fly(0.3 * math.copysign(1.0, math.cos(heading(turned))), 0.0, 4.0)
        self.assertGreater(self.truth.latest().position.x, held.position.x + 0.5)
        self.assertTrue(all(not c for c in self.collision.values()))


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "sim_hold_back", SimHoldBackTest, sys.argv)
