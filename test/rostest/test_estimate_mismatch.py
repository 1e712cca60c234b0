#!/usr/bin/env python3
"""rostest: mdp_planner refuses to plan (ESTIMATE_MISMATCH, the node and the field named) while switching_controller
flies another gain than the estimate's, and plans once the controller's published parameters agree (as after a
restart with the planner's file)."""
import json
import sys
import unittest

import rospy
import rostest

from rostest_helpers import wait_for
from uav_mdp_nav.srv import Plan, PlanRequest, PlanResponse

FIELDS = "/switching_controller/estimate_fields"


class EstimateMismatchTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_estimate_mismatch")
        rospy.wait_for_service("/plan", timeout=120)
        cls.plan = rospy.ServiceProxy("/plan", Plan)
        assert wait_for(lambda: rospy.has_param(FIELDS), 60.0), "the controller publishes no estimate_fields"

    def ask(self):
        return self.plan(PlanRequest(start_state=0, goal_state=6, algorithm="mdp_r1"))

    def test_refuses_a_controller_with_another_gain_then_plans_when_it_agrees(self):
        published = json.loads(rospy.get_param(FIELDS))
        self.assertAlmostEqual(published["kp1"], 0.8)
        answer = self.ask()
        self.assertEqual(answer.status, PlanResponse.ESTIMATE_MISMATCH, answer.message)
        self.assertFalse(answer.success)
        self.assertIn("/switching_controller", answer.message)
        self.assertIn("'kp1' = 0.8", answer.message)
        self.assertIn("'controller/kp1' = 0.5", answer.message)
        self.assertEqual(len(answer.path), 0)

        # The controller restarted with the planner's gain: the same request is planned (once estimated).
        published["kp1"] = rospy.get_param("/mdp_planner/controller/kp1")
        rospy.set_param(FIELDS, json.dumps(published))
        answers = []

        def planned():
            answers.append(self.ask())
            return answers[-1].status != PlanResponse.NOT_READY

        self.assertTrue(wait_for(planned, 180.0, poll_s=1.0), "the estimate never became ready")
        self.assertEqual(answers[-1].status, PlanResponse.OK, answers[-1].message)
        self.assertEqual(answers[-1].path[0], 0)
        self.assertEqual(answers[-1].path[-1], 6)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "estimate_mismatch", EstimateMismatchTest, sys.argv)
