#!/usr/bin/env python3
"""rostest: the executive's three inputs fly the drone to the goal (rviz's move_base_simple/goal, the navigate
action with feedback, move_base_msgs/MoveBase), and a cancel stops the drone at once (zero cmd_vel, ground truth
still, outcome CANCELED): also a move_base_simple/goal, relayed into the move_base action server, cancelled on
move_base/cancel."""
import math
import sys
import time
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalID, GoalStatus, GoalStatusArray

from mission_helpers import MissionObserver, outcome_name
from rostest_helpers import wait_for

REACHED_M = 0.2  # ideal observations: the belief is within a few cm; this bounds belief + controller tolerance
# These tests check that each input flies a mission to its goal; a mission's accuracy (0.15 m / 0.1 rad by ground
# truth) is mission_sim.test's. The heading bound is looser because state 2 facing south has no marker in view: its
# final turn is dead-reckoned, and a belief at the goal heading can be a tenth of a radian off by ground truth.
HEADING_RAD = 0.2
STOP_WITHIN_S = 0.5  # sim time from a cancel on move_base/cancel to zero cmd_vel and a drone at rest (issue 16)


class MissionInterfacesTest(unittest.TestCase):
    observer = None

    @classmethod
    def setUpClass(cls):
        cls.observer = MissionObserver()
        cls.observer.wait_ready()

    def test_1_rviz_nav_goal_on_move_base_simple(self):
        o = self.observer
        x, y = o.roadmap[6]
        o.send_simple_goal(x + 0.1, y - 0.1, 0.0)  # near state 6: taken to it
        self.assertTrue(o.wait_phase(("PLANNING", "TURNING", "HOPPING"), 60.0), o.phases)
        self.assertTrue(o.wait_phase(("SUCCEEDED", "ABORTED", "CANCELED"), 300.0), o.phases)
        self.assertEqual(o.status.phase_name, "SUCCEEDED", o.status.message)
        self.assertIn("arrived at state 6 (0.14 m from the requested pose)", o.status.message)
        self.assertEqual(o.status.goal_state, 6)
        distance, heading_error = o.error_to(6, 0.0)
        self.assertLess(distance, REACHED_M, o.describe())
        self.assertLess(abs(heading_error), HEADING_RAD, o.describe())

    def test_2_navigate_action_with_feedback(self):
        o = self.observer
        feedback = []
        from uav_mdp_nav.msg import NavigateToStateGoal
        o.navigate.send_goal(NavigateToStateGoal(goal_state=9, goal_heading_rad=math.pi, algorithm="astar"),
                             feedback_cb=feedback.append)
        state = o.wait_done(o.navigate, 300.0)
        result = o.navigate.get_result()
        self.assertEqual(state, GoalStatus.SUCCEEDED, o.navigate.get_goal_status_text())
        self.assertEqual(outcome_name(result), "SUCCESS")
        self.assertEqual(result.final_state, 9)
        self.assertEqual(o.status.algorithm, "astar")
        distance, heading_error = o.error_to(9, math.pi)
        self.assertLess(distance, REACHED_M, o.describe())
        self.assertLess(abs(heading_error), HEADING_RAD, o.describe())
        hops = [f for f in feedback if f.phase == "HOPPING"]
        self.assertTrue(hops, "no HOPPING feedback")
        self.assertTrue(all(0.0 < f.predicted_success_probability <= 1.0 and f.estimated_time_left_s > 0.0
                            for f in hops))
        self.assertEqual(feedback[-1].next_state, -1)

    def test_3_move_base_action(self):
        o = self.observer
        x, y = o.roadmap[2]
        o.send_move_base(x, y, -math.pi / 2)
        state = o.wait_done(o.move_base, 300.0)
        self.assertEqual(state, GoalStatus.SUCCEEDED, o.move_base.get_goal_status_text())
        self.assertIn("SUCCESS", o.move_base.get_goal_status_text())
        distance, heading_error = o.error_to(2, -math.pi / 2)
        self.assertLess(distance, REACHED_M, o.describe())
        self.assertLess(abs(heading_error), HEADING_RAD, o.describe())

    def test_4_cancel_stops_the_drone(self):
        o = self.observer
        from uav_mdp_nav.msg import NavigateToStateGoal
        o.navigate.send_goal(NavigateToStateGoal(goal_state=24, goal_heading_rad=0.0))
        self.assertTrue(o.wait_phase(("HOPPING",), 200.0), o.phases)
        time.sleep(2.0)  # well into the hop: flying at speed
        moving = o.commands_since(time.time() - 1.0)
        self.assertTrue(any(abs(v) > 0.05 for _, v, _ in moving), "not flying before the cancel")
        o.navigate.cancel_goal()
        state = o.wait_done(o.navigate, 30.0)
        self.assertEqual(state, GoalStatus.PREEMPTED)
        self.assertEqual(outcome_name(o.navigate.get_result()), "CANCELED")
        time.sleep(1.0)  # the stop reached the controller and the simulator
        since = time.time()
        time.sleep(3.0)
        commands = o.commands_since(since)
        self.assertGreater(len(commands), 10)
        self.assertTrue(all(v == 0.0 and w == 0.0 for _, v, w in commands), commands[:5])
        self.assertLess(o.moved_since(since), 0.1)  # hover noise only: flying would be 1.2 m
        self.assertEqual(o.status.phase_name, "CANCELED")

    def test_5_cancel_of_a_move_base_simple_goal_stops_the_drone(self):
        o = self.observer
        statuses = []
        status_sub = rospy.Subscriber("/move_base/status", GoalStatusArray, statuses.append, queue_size=50)
        cancel_pub = rospy.Publisher("/move_base/cancel", GoalID, queue_size=1)
        x, y = o.roadmap[24]
        o.send_simple_goal(x, y, 0.0)

        def active_goal():
            for array in statuses[-3:]:
                for s in array.status_list:
                    if s.status == GoalStatus.ACTIVE:
                        return s.goal_id
            return None

        self.assertTrue(wait_for(lambda: active_goal() is not None, 60.0), "no ACTIVE goal on /move_base/status")
        self.assertTrue(o.wait_phase(("HOPPING",), 200.0), o.phases)
        time.sleep(2.0)  # well into the hop: flying at speed
        moving = o.commands_since(time.time() - 1.0)
        self.assertTrue(any(abs(v) > 0.05 for _, v, _ in moving), "not flying before the cancel")
        self.assertTrue(wait_for(lambda: cancel_pub.get_num_connections() > 0, 30.0), "no move_base/cancel subscriber")
        goal_id = active_goal()
        cancel_sim_s = rospy.get_rostime().to_sec()
        cancel_pub.publish(GoalID(id=goal_id.id))

        def final_status():
            for s in (statuses[-1].status_list if statuses else []):
                if s.goal_id.id == goal_id.id and s.status not in (GoalStatus.ACTIVE, GoalStatus.PREEMPTING):
                    return s
            return None

        self.assertTrue(wait_for(lambda: final_status() is not None, 30.0), "the goal stayed active after the cancel")
        self.assertEqual(final_status().status, GoalStatus.PREEMPTED, final_status().text)
        self.assertIn("CANCELED", final_status().text)
        self.assertTrue(wait_for(lambda: rospy.get_rostime().to_sec() > cancel_sim_s + STOP_WITHIN_S + 3.0, 30.0))
        status_sub.unregister()
        commands, truth = o.sim_logs_since(cancel_sim_s)
        stopped_s = cancel_sim_s + STOP_WITHIN_S
        first_zero = next((t for t, v, w in commands if v == 0.0 and w == 0.0), None)
        self.assertIsNotNone(first_zero, "no zero cmd_vel after the cancel")
        rospy.loginfo("move_base/cancel at %.2f s of sim time: first zero cmd_vel %.2f s later", cancel_sim_s,
                      first_zero - cancel_sim_s)
        self.assertLessEqual(first_zero, stopped_s, "first zero cmd_vel %.2f s after the cancel" %
                             (first_zero - cancel_sim_s))
        late = [c for c in commands if c[0] >= stopped_s]
        self.assertGreater(len(late), 10)
        self.assertTrue(all(v == 0.0 and w == 0.0 for _, v, w in late), late[:5])
        at_rest = [t for t in truth if t[0] >= stopped_s]
        self.assertGreater(len(at_rest), 10)
        self.assertTrue(all(v == 0.0 and w == 0.0 for _, _, _, v, w in at_rest), at_rest[:5])  # flying nothing
        moved = max(math.hypot(t[1] - at_rest[0][1], t[2] - at_rest[0][2]) for t in at_rest)
        self.assertLess(moved, 0.1)  # hover noise only over 3 s: flying would be over 1 m
        self.assertEqual(o.status.phase_name, "CANCELED")


if __name__ == "__main__":
    rospy.init_node("test_mission_interfaces")
    rostest.rosrun("uav_mdp_nav", "mission_interfaces", MissionInterfacesTest, sys.argv)
