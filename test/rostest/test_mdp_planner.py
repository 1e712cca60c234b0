#!/usr/bin/env python3
"""rostest: mdp_planner estimates the shipped paper_room roadmap and answers plan requests for astar, mdp_r1 and
mdp_r2; /policy and /plan/path are published; bad requests and bad parameters get messages naming the field."""
import math
import os
import sys
import unittest

import rospkg
import rospy
import rostest
from nav_msgs.msg import Path
from uav_mdp_nav.msg import Policy
from uav_mdp_nav.srv import Plan, PlanResponse
from visualization_msgs.msg import MarkerArray

from rostest_helpers import run_node, wait_for

MAPS = os.path.join(rospkg.RosPack().get_path("uav_mdp_nav"), "maps")


def plan_client(service):
    """plan(start, goal, algorithm, heading=None) on the service; a heading prices the first turn in place."""
    proxy = rospy.ServiceProxy(service, Plan)
    return lambda start, goal, algorithm, heading=None: proxy(
        start_state=start, goal_state=goal, algorithm=algorithm, use_start_heading=heading is not None,
        start_heading_rad=0.0 if heading is None else heading)
ROADMAP_STATES = 28


class MdpPlannerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_mdp_planner")
        rospy.wait_for_service("/plan", timeout=120)
        cls.plan = staticmethod(plan_client("/plan"))
        cls.first_answer = cls.plan(0, 15, "astar")
        # Before the estimate is done the service says so; then it answers.
        ready = wait_for(lambda: "not ready" not in cls.plan(0, 15, "astar").message, 240, poll_s=0.5)
        assert ready, "the transition estimate never became ready"

    def test_not_ready_message_or_a_plan(self):
        answer = self.first_answer
        if not answer.success:
            self.assertRegex(answer.message, r"transition estimate not ready \(\d+% done\)")
            self.assertEqual(answer.status, PlanResponse.NOT_READY)
        else:
            self.assertEqual(answer.status, PlanResponse.OK)

    def check_plan(self, answer, start, goal):
        self.assertTrue(answer.success, answer.message)
        self.assertEqual(answer.status, PlanResponse.OK)
        # Per policy state the hop's nominal time and the turn before it (the executive's hop timeouts).
        self.assertEqual(len(answer.policy_hop_time_s), len(answer.policy_states))
        self.assertEqual(len(answer.policy_turn_time_s), len(answer.policy_states))
        at_start = list(answer.policy_states).index(start)
        self.assertGreater(answer.policy_hop_time_s[at_start], 0.0)
        self.assertGreaterEqual(answer.policy_turn_time_s[at_start], 0.0)
        self.assertEqual(answer.path[0], start)
        self.assertEqual(answer.path[-1], goal)
        self.assertEqual(len(answer.hop_probabilities), len(answer.path) - 1)
        product = 1.0
        for p in answer.hop_probabilities:
            self.assertGreaterEqual(p, 0.0)
            self.assertLessEqual(p, 1.0)
            product *= p
        self.assertAlmostEqual(answer.path_success_probability, product, places=9)
        self.assertGreater(answer.path_nominal_time_s, 0.0)
        self.assertEqual(len(answer.policy_states), ROADMAP_STATES)
        self.assertEqual(len(answer.policy_next), ROADMAP_STATES)
        policy = dict(zip(answer.policy_states, answer.policy_next))
        self.assertEqual(policy[goal], -1)
        for a, b in zip(answer.path, answer.path[1:]):  # the policy agrees with the path
            self.assertEqual(policy[a], b)

    def test_astar_mdp_r1_and_mdp_r2_answer(self):
        answers = {}
        for algorithm in ("astar", "mdp_r1", "mdp_r2"):
            answers[algorithm] = self.plan(10, 14, algorithm)
            self.check_plan(answers[algorithm], 10, 14)
        # R1 maximises the success probability; A* minimises the hop + turn time; on that one clock R2 lies
        # between them in both (docs/mdp.md).
        astar, r1, r2 = answers["astar"], answers["mdp_r1"], answers["mdp_r2"]
        self.assertGreaterEqual(r1.path_success_probability, astar.path_success_probability - 1e-12)
        self.assertGreaterEqual(r1.path_success_probability, r2.path_success_probability - 1e-12)
        self.assertLessEqual(astar.predicted_time_s, r2.predicted_time_s + 1e-9)
        self.assertLessEqual(r2.predicted_time_s, r1.predicted_time_s + 1e-9)
        self.assertGreaterEqual(r2.predicted_success_probability, astar.predicted_success_probability - 1e-12)
        self.assertLessEqual(r2.predicted_success_probability, r1.predicted_success_probability + 1e-12)
        self.assertAlmostEqual(r1.value, r1.path_success_probability, places=9)

    def test_turns_in_place_are_priced(self):
        unknown = self.plan(0, 15, "mdp_r2")
        self.check_plan(unknown, 0, 15)
        policy = dict(zip(unknown.policy_states, unknown.policy_time_to_goal_s))
        # Time left at the start: the hops and the turns between them (the first turn is the drone's heading's).
        self.assertGreater(unknown.path_turn_time_s, 1.0)  # paper_room's routes have corners
        self.assertAlmostEqual(policy[0], unknown.path_nominal_time_s + unknown.path_turn_time_s, places=6)
        # Facing away from the first hop, that first turn is priced too.
        first = unknown.path[1]
        away = self.plan(0, 15, "mdp_r2", heading=math.atan2(*reversed(self.hop_vector(0, first))) + math.pi)
        self.assertTrue(away.success, away.message)
        if list(away.path) == list(unknown.path):
            self.assertGreater(away.path_turn_time_s, unknown.path_turn_time_s + 5.0)  # about half a turn

    def hop_vector(self, a, b):
        nodes = {n.id: (n.x, n.y) for n in self.roadmap_nodes()}
        return nodes[b][0] - nodes[a][0], nodes[b][1] - nodes[a][1]

    def roadmap_nodes(self):
        from uav_mdp_nav.msg import Roadmap
        return rospy.wait_for_message("/roadmap", Roadmap, timeout=60).nodes

    def test_policy_and_path_are_published(self):
        answer = self.plan(0, 15, "mdp_r1")
        self.check_plan(answer, 0, 15)
        got = {}

        def keep(name):
            return lambda msg: got.__setitem__(name, msg)

        subs = [rospy.Subscriber("/policy", Policy, keep("policy")),
                rospy.Subscriber("/plan/path", Path, keep("path")),
                rospy.Subscriber("/plan/markers", MarkerArray, keep("markers"))]
        # Latched; a later answer from another test may arrive first, so wait for this one.
        self.assertTrue(wait_for(lambda: "policy" in got and got["policy"].goal_state == 15
                                 and got["policy"].algorithm == "mdp_r1", 30))
        self.assertTrue(wait_for(lambda: "path" in got and "markers" in got, 30))
        policy = got["policy"]
        self.assertEqual(policy.header.frame_id, "map")
        self.assertEqual(len(policy.states), ROADMAP_STATES)
        self.assertEqual(len(policy.next_states), ROADMAP_STATES)
        self.assertEqual(len(policy.values), ROADMAP_STATES)
        path = got["path"]
        self.assertEqual(path.header.frame_id, "map")
        self.assertEqual(len(path.poses), len(answer.path))
        self.assertAlmostEqual(path.poses[0].pose.position.x, 0.0)
        self.assertAlmostEqual(path.poses[-1].pose.position.x, 1.0)
        self.assertAlmostEqual(path.poses[-1].pose.position.y, 4.0)
        hops = [m for m in got["markers"].markers if m.ns == "hops"][0]
        self.assertEqual(len(hops.points), 2 * 2 * 42)  # every directed hop of the 42 edges
        self.assertEqual(len(hops.colors), len(hops.points))
        for sub in subs:
            sub.unregister()

    def test_bad_requests_name_the_field(self):
        answer = self.plan(0, 15, "dijkstra")
        self.assertFalse(answer.success)
        self.assertIn("algorithm", answer.message)
        self.assertIn("dijkstra", answer.message)
        self.assertEqual(answer.status, PlanResponse.BAD_ALGORITHM)
        answer = self.plan(99, 15, "astar")
        self.assertFalse(answer.success)
        self.assertIn("start_state", answer.message)
        self.assertIn("99", answer.message)
        self.assertEqual(answer.status, PlanResponse.BAD_START)
        answer = self.plan(0, -3, "mdp_r2")
        self.assertFalse(answer.success)
        self.assertEqual(answer.status, PlanResponse.BAD_GOAL)
        self.assertIn("goal_state", answer.message)
        self.assertIn("-3", answer.message)
        answer = self.plan(0, 15, "astar", float("inf"))
        self.assertFalse(answer.success)
        self.assertIn("start heading must be finite", answer.message)
        self.assertEqual(answer.status, PlanResponse.BAD_START)

    def test_hop_overrides_resolve_without_the_overridden_hop(self):
        proxy = rospy.ServiceProxy("/plan", Plan)
        first = self.plan(10, 14, "mdp_r2")
        self.check_plan(first, 10, 14)
        # The response names each policy hop's probability: the first hop's is the path's first.
        at_start = list(first.policy_states).index(10)
        self.assertAlmostEqual(first.policy_hop_probability[at_start], first.hop_probabilities[0], places=12)
        hop = (first.path[0], first.path[1])
        # Live re-planning: the first hop planned as never arriving; the planner re-solves around it.
        again = proxy(start_state=10, goal_state=14, algorithm="mdp_r2", override_from=[hop[0]],
                      override_to=[hop[1]], override_p=[0.0])
        if again.status == PlanResponse.UNREACHABLE:
            self.assertIn("unreachable", again.message)
        else:
            self.check_plan(again, 10, 14)
            self.assertNotEqual((again.path[0], again.path[1]), hop)
            self.assertLess(again.predicted_success_probability, first.predicted_success_probability + 1e-12)
            policy = dict(zip(again.policy_states, again.policy_hop_probability))
            self.assertNotEqual(dict(zip(again.policy_states, again.policy_next))[10], hop[1])
            self.assertGreater(policy[10], 0.0)
        # Bad overrides are refused naming the field or the hop; nothing is planned.
        answer = proxy(start_state=10, goal_state=14, algorithm="mdp_r2", override_from=[hop[0]], override_to=[],
                       override_p=[0.5])
        self.assertEqual(answer.status, PlanResponse.BAD_OVERRIDE)
        self.assertIn("override_to", answer.message)
        answer = proxy(start_state=10, goal_state=14, algorithm="mdp_r2", override_from=[10], override_to=[10],
                       override_p=[0.5])
        self.assertEqual(answer.status, PlanResponse.BAD_OVERRIDE)
        self.assertIn("hop override 10->10: not an estimated hop", answer.message)
        answer = proxy(start_state=10, goal_state=14, algorithm="mdp_r2", override_from=[hop[0]],
                       override_to=[hop[1]], override_p=[1.5])
        self.assertEqual(answer.status, PlanResponse.BAD_OVERRIDE)
        self.assertIn("override_p[0]", answer.message)

    def test_bad_parameters_stop_the_node_naming_them(self):
        code, output = run_node("mdp_planner", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                ("samples", "0"))
        self.assertNotEqual(code, 0)
        self.assertIn("samples", output)
        code, output = run_node("mdp_planner", ("map_file", "/nonexistent/room.yaml"))
        self.assertNotEqual(code, 0)
        self.assertIn("/nonexistent/room.yaml", output)
        code, output = run_node("mdp_planner", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                ("belief_position_std_m", "-0.1"))
        self.assertNotEqual(code, 0)
        self.assertIn("position_std_m", output)
        code, output = run_node("mdp_planner", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                ("belief_model", "kalman"))
        self.assertNotEqual(code, 0)
        self.assertIn("belief_model", output)
        code, output = run_node("mdp_planner", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                ("belief_model", "ekf"))
        self.assertNotEqual(code, 0)
        self.assertIn("marker_map_file", output)
        code, output = run_node("mdp_planner", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                ("belief_model", "ekf"),
                                ("marker_map_file", os.path.join(MAPS, "paper_room_markers.yaml")),
                                ("ekf_camera_rate_hz", "0.0"))
        self.assertNotEqual(code, 0)
        self.assertIn("ekf_camera_rate_hz", output)
        code, output = run_node("mdp_planner", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                ("belief_model", "ekf"),
                                ("marker_map_file", os.path.join(MAPS, "paper_room_markers.yaml")),
                                ("ekf_hop_start", "calibrated"))
        self.assertNotEqual(code, 0)
        self.assertIn("ekf_hop_start", output)
        code, output = run_node("mdp_planner", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                ("belief_model", "ekf"),
                                ("marker_map_file", os.path.join(MAPS, "paper_room_markers.yaml")),
                                ("ekf_start_offset_position_std_m", "-0.01"))
        self.assertNotEqual(code, 0)
        self.assertIn("start_offset_position_std_m", output)

    def test_the_flown_nodes_settings_are_read_from_their_namespaces(self):
        # The rollouts' controller is read under controller/ (switching_controller.yaml), the EKF's under ekf/
        # (ekf_localization.yaml): an invalid value there stops the planner, naming it.
        code, output = run_node("mdp_planner", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                ("controller/kp1", "-0.3"))
        self.assertNotEqual(code, 0, output)
        self.assertIn("'kp1'", output)
        code, output = run_node("mdp_planner", ("map_file", os.path.join(MAPS, "paper_room.yaml")),
                                ("belief_model", "ekf"),
                                ("marker_map_file", os.path.join(MAPS, "paper_room_markers.yaml")),
                                ("ekf/gate_chi2", "0.0"))
        self.assertNotEqual(code, 0, output)
        self.assertIn("'gate_chi2'", output)

    def test_ekf_belief_model_plans(self):
        rospy.wait_for_service("/ekf/plan", timeout=120)
        plan = plan_client("/ekf/plan")
        self.assertTrue(wait_for(lambda: "not ready" not in plan(10, 14, "mdp_r1").message, 240, poll_s=0.5),
                        "the EKF transition estimate never became ready")
        answer = plan(10, 14, "mdp_r1")
        self.check_plan(answer, 10, 14)
        self.assertGreater(answer.path_success_probability, 0.9)  # the markers keep the belief close


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "mdp_planner_test", MdpPlannerTest, sys.argv)
