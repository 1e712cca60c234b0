#!/usr/bin/env python3
"""rostest: goals and initialpose in any frame (docs/frames.md). The tf tree is REP-105's (map -> odom from
ekf_localization, odom -> base_link from unicycle_sim, map -> base_link at the belief); a move_base goal given in odom
arrives at the map state it names; a goal in a frame tf does not know is INVALID_GOAL naming both frames; an
initialpose given in odom resets the belief to its pose in map."""
import math
import sys
import time
import unittest

import rospy
import rostest
import tf2_ros
import yaml
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseWithCovarianceStamped

from mission_helpers import MissionObserver
from rostest_helpers import target_pose, wait_for, wrap, yaw_of

REACHED_M = 0.2  # ideal observations: belief within a few cm; this bounds belief + controller tolerance
HEADING_RAD = 0.2
SETTLED_S = 3.0  # sim time (s) by which every node has heard the tf tree
GOAL_STATE = 6  # (1.2, 1.0): 1.4 m ahead of the start (state 2 facing north), i.e. (1.4, 0) in odom


def planar(transform):
    """(x, y, yaw) of a geometry_msgs/TransformStamped."""
    t = transform.transform
    return t.translation.x, t.translation.y, yaw_of(t.rotation)


def apply(frame, x, y, theta):
    """The pose (x, y, theta) given in a frame's child, expressed in its parent (frame = parent -> child)."""
    fx, fy, fyaw = frame
    c, s = math.cos(fyaw), math.sin(fyaw)
    return fx + c * x - s * y, fy + s * x + c * y, wrap(fyaw + theta)


class MissionGoalFramesTest(unittest.TestCase):
    observer = None
    tf_buffer = None

    @classmethod
    def setUpClass(cls):
        cls.observer = MissionObserver()
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.observer.wait_ready()

    def lookup(self, target, source):
        ok = wait_for(lambda: self.tf_buffer.can_transform(target, source, rospy.Time(0)), 60.0)
        self.assertTrue(ok, "no tf %s -> %s: %s" % (target, source, self.tf_buffer.all_frames_as_yaml()))
        return self.tf_buffer.lookup_transform(target, source, rospy.Time(0))

    def test_1_rep105_tree(self):
        o = self.observer
        def frames_now():
            return yaml.safe_load(self.tf_buffer.all_frames_as_yaml()) or {}

        # Every child frame of the tree heard from (static camera_link first, the others once the sim runs).
        wait_for(lambda: all(f in frames_now() for f in ("base_link", "odom", "camera_link")), 60.0)
        frames = frames_now()
        self.assertEqual(frames["base_link"]["parent"], "odom", frames)
        self.assertEqual(frames["base_link"]["broadcaster"], "/unicycle_sim", frames)
        self.assertEqual(frames["odom"]["parent"], "map", frames)
        self.assertEqual(frames["odom"]["broadcaster"], "/ekf_localization", frames)
        self.assertEqual(frames["camera_link"]["parent"], "base_link", frames)  # navigation.launch's camera mount
        # map -> odom is the start pose (the dead reckoning starts at zero there), up to the odometry's drift.
        mx, my, myaw = planar(self.lookup("map", "odom"))
        self.assertLess(math.hypot(mx - 1.2, my + 0.4), 0.1, (mx, my, myaw))
        self.assertLess(abs(wrap(myaw - math.pi / 2)), 0.1, (mx, my, myaw))
        # map -> base_link through odom is the belief.
        self.assertTrue(wait_for(lambda: o.belief is not None, 30.0), "no belief")
        bx, by, byaw = planar(self.lookup("map", "base_link"))
        self.assertLess(math.hypot(bx - o.belief[0], by - o.belief[1]), 0.05, (bx, by, byaw, o.belief))
        self.assertLess(abs(wrap(byaw - o.belief[2])), 0.05, (bx, by, byaw, o.belief))

    def test_2_goal_in_odom_arrives(self):
        o = self.observer
        map_in_odom = planar(self.lookup("odom", "map"))  # odom -> map
        sx, sy = o.roadmap[GOAL_STATE]
        x, y, theta = apply(map_in_odom, sx, sy, 0.0)
        rospy.loginfo("state %d (%.2f, %.2f) in map is (%.2f, %.2f, %.2f) in odom", GOAL_STATE, sx, sy, x, y, theta)
        self.assertGreater(math.hypot(x - sx, y - sy), 1.0, "odom too close to map for the test to tell them apart")
        from move_base_msgs.msg import MoveBaseGoal
        # The goal is stamped now and transformed at its stamp: on a loaded machine the executive's tf listener may
        # have started after the test's, with no map -> odom yet at a stamp of the first second (a flake in 1 of 26
        # runs of scripts/fault_suite.sh --long). Sim time past the executive's start first.
        self.assertTrue(wait_for(lambda: rospy.get_rostime().to_sec() > SETTLED_S, 60.0), "sim time stands still")
        o.move_base.send_goal(MoveBaseGoal(target_pose=target_pose(x, y, theta, frame="odom")))
        state = o.wait_done(o.move_base, 300.0)
        text = o.move_base.get_goal_status_text()
        self.assertEqual(state, GoalStatus.SUCCEEDED, text)
        self.assertIn("arrived at state %d" % GOAL_STATE, text)
        distance, heading_error = o.error_to(GOAL_STATE, 0.0)
        self.assertLess(distance, REACHED_M, o.describe())
        self.assertLess(abs(heading_error), HEADING_RAD, o.describe())

    def test_3_goal_in_unknown_frame_is_invalid(self):
        o = self.observer
        from move_base_msgs.msg import MoveBaseGoal
        o.move_base.send_goal(MoveBaseGoal(target_pose=target_pose(1.0, 1.0, 0.0, frame="nowhere")))
        state = o.wait_done(o.move_base, 60.0)
        text = o.move_base.get_goal_status_text()
        self.assertEqual(state, GoalStatus.ABORTED, text)
        self.assertIn("INVALID_GOAL", text)
        self.assertIn("no transform from frame 'nowhere' to 'map'", text)

    def test_4_initialpose_in_odom(self):
        o = self.observer
        odom_in_map = planar(self.lookup("map", "odom"))
        map_in_odom = planar(self.lookup("odom", "map"))
        self.assertTrue(wait_for(lambda: o.truth is not None, 30.0))
        # 0.5 m east of the drone in map, given in odom.
        wanted = (o.truth[0] + 0.5, o.truth[1], o.truth[2])
        x, y, theta = apply(map_in_odom, *wanted)
        pose = PoseWithCovarianceStamped()
        pose.header.frame_id = "odom"
        pose.header.stamp = rospy.Time(0)
        pose.pose.pose = target_pose(x, y, theta).pose
        for i, sigma in ((0, 0.05), (7, 0.05), (35, 0.05)):
            pose.pose.covariance[i] = sigma * sigma
        publisher = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=1)
        self.assertTrue(wait_for(lambda: publisher.get_num_connections() > 0, 30.0), "no initialpose subscriber")
        published = time.time()
        publisher.publish(pose)
        rospy.loginfo("initialpose (%.2f, %.2f, %.2f) in odom for (%.2f, %.2f, %.2f) in map (map -> odom %s)", x, y,
                      theta, wanted[0], wanted[1], wanted[2], odom_in_map)

        def near_wanted():
            b = o.belief
            return b is not None and math.hypot(b[0] - wanted[0], b[1] - wanted[1]) < 0.1

        self.assertTrue(wait_for(near_wanted, 10.0), "belief %s, wanted %s (published %.1f s ago)" % (
            o.belief, wanted, time.time() - published))
        self.assertLess(abs(wrap(o.belief[2] - wanted[2])), 0.1, (o.belief, wanted))


if __name__ == "__main__":
    rospy.init_node("test_mission_goal_frames")
    rostest.rosrun("uav_mdp_nav", "mission_goal_frames", MissionGoalFramesTest, sys.argv)
