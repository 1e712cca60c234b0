#!/usr/bin/env python3
"""rostest: a pose goal off its roadmap state flies a final approach to the exact pose (issue 16 item 3). Free:
SUCCESS within xy_goal_tolerance_m of the request by ground truth, the APPROACH phase on mission/status, the result's
goal_distance_m, and the planner's predicted success multiplied by the approach's estimate. Blocked: the drone flies
to the state and the goal ends OUTSIDE_GOAL_TOLERANCE, the result saying the distance and why no approach flew."""
import math
import sys
import unittest

import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from uav_mdp_nav.srv import Plan, PlanRequest

from mission_helpers import MissionObserver, outcome_name
from rostest_helpers import target_pose, wait_for

XY_GOAL_TOLERANCE_M = 0.2  # config/mission_executive.yaml
REACHED_M = 0.2  # ideal observations: the belief is within a few cm; this bounds belief + controller tolerance
FREE_GOAL = (1.2, 1.4, math.pi / 2)  # 0.4 m north of state 6 (1.2, 1.0), open space
BLOCKED_GOAL = (0.0, 1.7, 0.0)  # 0.58 m from state 8 (-0.5, 2.0), which is 0.45 m from the west wall


class MissionApproachTest(unittest.TestCase):
    observer = None

    @classmethod
    def setUpClass(cls):
        cls.observer = MissionObserver()
        cls.observer.wait_ready()

    def truth_distance_to(self, x, y):
        o = self.observer
        o.error_to(0)  # waits for a ground truth newer than the last status
        with o.lock:
            tx, ty, _ = o.truth
        return math.hypot(tx - x, ty - y)

    def test_1_free_approach_succeeds_at_the_request(self):
        o = self.observer
        x, y, theta = FREE_GOAL
        o.send_navigate(-1, pose=target_pose(x, y, theta))
        self.assertTrue(o.wait_phase(("APPROACH",), 300.0), o.phases)
        state = o.wait_done(o.navigate, 300.0)
        result = o.navigate.get_result()
        self.assertEqual(state, GoalStatus.SUCCEEDED, o.navigate.get_goal_status_text())
        self.assertEqual(outcome_name(result), "SUCCESS", result.message)
        self.assertIn("flew the approach to the requested pose from state 6 (0.40 m", result.message)
        self.assertEqual(result.final_state, 6)
        self.assertLess(result.goal_distance_m, XY_GOAL_TOLERANCE_M, result.message)
        self.assertLess(abs(result.goal_yaw_error_rad), 0.1, result.message)
        distance = self.truth_distance_to(x, y)
        rospy.loginfo("free approach: %.3f m from the request by ground truth (belief %.3f m)", distance,
                      result.goal_distance_m)
        self.assertLess(distance, XY_GOAL_TOLERANCE_M, o.describe())
        sx, sy = o.roadmap[6]
        self.assertGreater(self.truth_distance_to(sx, sy), 0.25, o.describe())  # not left at the state

    def test_2_the_planner_prices_the_approach_like_a_hop(self):
        rospy.wait_for_service("/plan", timeout=60)
        plan = rospy.ServiceProxy("/plan", Plan)
        without = plan(PlanRequest(start_state=0, goal_state=6, algorithm="mdp_r1"))
        self.assertTrue(without.success, without.message)
        self.assertTrue(math.isnan(without.approach_success_probability))
        x, y, _ = FREE_GOAL
        with_approach = plan(PlanRequest(start_state=0, goal_state=6, algorithm="mdp_r1", has_approach=True,
                                         approach_x=x, approach_y=y))
        self.assertTrue(with_approach.success, with_approach.message)
        p = with_approach.approach_success_probability
        self.assertGreater(p, 0.9)  # 0.4 m of open space
        self.assertLessEqual(p, 1.0)
        self.assertAlmostEqual(with_approach.predicted_success_probability,
                               without.predicted_success_probability * p, places=9)
        self.assertGreater(with_approach.approach_nominal_time_s, 0.4 / 0.4)
        self.assertGreater(with_approach.predicted_time_s, without.predicted_time_s)
        bad = plan(PlanRequest(start_state=0, goal_state=6, algorithm="mdp_r1", has_approach=True,
                               approach_x=float("nan"), approach_y=y))
        self.assertFalse(bad.success)
        self.assertEqual(bad.status, bad.BAD_GOAL)
        self.assertIn("approach_x", bad.message)

    def test_3_blocked_approach_stays_at_the_state_and_reports_the_distance(self):
        o = self.observer
        x, y, theta = BLOCKED_GOAL
        first_phase = len(o.phases)
        o.send_navigate(-1, pose=target_pose(x, y, theta))
        state = o.wait_done(o.navigate, 300.0)
        result = o.navigate.get_result()
        self.assertEqual(state, GoalStatus.ABORTED, o.navigate.get_goal_status_text())
        self.assertEqual(outcome_name(result), "OUTSIDE_GOAL_TOLERANCE", result.message)
        self.assertIn("arrived at state 8 (0.58 m from the requested pose)", result.message)
        self.assertIn("no approach: the approach from state 8", result.message)
        self.assertIn("blocked", result.message)
        self.assertEqual(result.final_state, 8)
        self.assertAlmostEqual(result.goal_distance_m, 0.58, delta=0.1)
        distance, _ = o.error_to(8)
        self.assertLess(distance, REACHED_M, o.describe())
        self.assertNotIn("APPROACH", o.phases[first_phase:])
        self.assertIn("FINAL_ALIGN", o.phases[first_phase:])


if __name__ == "__main__":
    rospy.init_node("test_mission_approach")
    rostest.rosrun("uav_mdp_nav", "mission_approach", MissionApproachTest, sys.argv)
