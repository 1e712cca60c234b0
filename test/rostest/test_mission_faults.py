#!/usr/bin/env python3
"""rostest: faults in the full mission. Refused goals (a pose inside the central wall, an unknown state, a state no
hop reaches) end INVALID_GOAL / NO_PLAN with a reason and the drone never moves; a second goal preempts the first
(PREEMPTED, then SUCCESS); the EKF killed mid-flight (it respawns at the start state) makes the executive HOLD the
drone, re-initialise the EKF at the last good belief and go on to SUCCESS; a 10 s marker blackout mid-flight still
ends in SUCCESS (the belief's growth stays below max_position_std_m, or the drone holds until markers return);
invalid executive parameters stop the node naming them; a collision report mid-flight aborts COLLISION, stops the
drone, and the crashed drone refuses the next goal."""
import math
import subprocess
import sys
import time
import unittest

import actionlib
import rospkg
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from std_msgs.msg import Bool, Float64
from uav_mdp_nav.msg import NavigateToStateAction, NavigateToStateGoal

from mission_helpers import MissionObserver, outcome_name
from rostest_helpers import run_node, start_node_briefly, target_pose, wait_for

REACHED_M = 0.2


class MissionFaultsTest(unittest.TestCase):
    observer = None

    @classmethod
    def setUpClass(cls):
        cls.observer = MissionObserver()
        cls.observer.wait_ready()
        cls.blackout = rospy.Publisher("/sim/camera_blackout", Float64, queue_size=1)

    def navigate(self, goal, timeout_s=300.0):
        o = self.observer
        o.navigate.send_goal(goal)
        state = o.wait_done(o.navigate, timeout_s)
        return state, o.navigate.get_result()

    def test_1_refused_goals_never_move_the_drone(self):
        o = self.observer
        since = time.time()
        # Inside the central wall (y in [2.5, 3.5]) between the west and middle gaps.
        state, result = self.navigate(NavigateToStateGoal(goal_state=-1, target_pose=target_pose(0.6, 3.0, 0.0)))
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(outcome_name(result), "INVALID_GOAL")
        self.assertIn("inside an obstacle", result.message)
        state, result = self.navigate(NavigateToStateGoal(goal_state=99))
        self.assertEqual(outcome_name(result), "INVALID_GOAL")
        self.assertIn("99 is not a roadmap state", result.message)
        state, result = self.navigate(NavigateToStateGoal(goal_state=28), timeout_s=400.0)  # isolated state
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(outcome_name(result), "NO_PLAN", result.message)
        self.assertIn("unreachable", result.message)
        state, result = self.navigate(NavigateToStateGoal(goal_state=6, algorithm="dijkstra"))
        self.assertEqual(outcome_name(result), "INVALID_GOAL")
        self.assertIn("dijkstra", result.message)
        self.assertLess(o.moved_since(since), 0.1)  # hover noise only
        self.assertTrue(all(v == 0.0 for _, v, _ in o.commands_since(since)))
        # mission/status arrives on its own subscriber thread, possibly after the action's result: wait for it.
        self.assertTrue(o.wait_phase(("ABORTED",), 10.0), o.status.phase_name)

    def test_2_second_goal_preempts_the_first(self):
        o = self.observer
        first = actionlib.SimpleActionClient("/navigate", NavigateToStateAction)
        self.assertTrue(o.wait_server(first, 30.0))
        first.send_goal(NavigateToStateGoal(goal_state=24, goal_heading_rad=0.0))
        self.assertTrue(o.wait_phase(("HOPPING",), 200.0), o.phases)
        o.navigate.send_goal(NavigateToStateGoal(goal_state=2, goal_heading_rad=0.0))
        self.assertEqual(o.wait_done(first, 60.0), GoalStatus.PREEMPTED)
        self.assertEqual(outcome_name(first.get_result()), "PREEMPTED")
        self.assertIn("preempted by a new goal", first.get_result().message)
        self.assertEqual(o.wait_done(o.navigate, 300.0), GoalStatus.SUCCEEDED, o.navigate.get_goal_status_text())
        self.assertEqual(outcome_name(o.navigate.get_result()), "SUCCESS")
        self.assertLess(o.error_to(2)[0], REACHED_M)

    def test_3_ekf_killed_mid_flight_holds_then_goes_on(self):
        o = self.observer
        o.navigate.send_goal(NavigateToStateGoal(goal_state=15, goal_heading_rad=math.pi / 2))
        self.assertTrue(o.wait_phase(("HOPPING",), 200.0), o.phases)
        time.sleep(1.0)
        subprocess.run(["rosnode", "kill", "/ekf_localization"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       timeout=30)
        self.assertTrue(o.wait_phase(("HOLDING",), 60.0), "no HOLDING after the EKF died: %s" % o.phases)
        self.assertIn("stale", o.status.message)
        held = time.time()
        time.sleep(0.5)
        self.assertTrue(all(v == 0.0 for _, v, _ in o.commands_since(held)) or o.status.phase_name != "HOLDING")
        state = o.wait_done(o.navigate, 400.0)
        result = o.navigate.get_result()
        self.assertEqual(state, GoalStatus.SUCCEEDED, o.navigate.get_goal_status_text())
        self.assertEqual(outcome_name(result), "SUCCESS")
        self.assertGreaterEqual(result.reattachments, 1)  # the resumption after HOLDING
        self.assertLess(o.error_to(15)[0], REACHED_M)

    def test_4_ten_second_blackout_mid_flight(self):
        o = self.observer
        o.navigate.send_goal(NavigateToStateGoal(goal_state=0, goal_heading_rad=0.0))
        self.assertTrue(o.wait_phase(("HOPPING",), 200.0), o.phases)
        wait_for(lambda: self.blackout.get_num_connections() > 0, 10.0)
        self.blackout.publish(Float64(10.0))
        state = o.wait_done(o.navigate, 400.0)
        result = o.navigate.get_result()
        self.assertEqual(state, GoalStatus.SUCCEEDED, o.navigate.get_goal_status_text())
        self.assertEqual(outcome_name(result), "SUCCESS", result.message)
        self.assertLess(o.error_to(0)[0], REACHED_M)

    def test_6_collision_aborts_and_the_crashed_drone_refuses_goals(self):
        # Last: after it the executive treats the drone as crashed. The simulator reports real contacts on this
        # topic (sim_faults.test); here the report is injected mid-flight, so the executive's side is what is tested.
        o = self.observer
        collision = rospy.Publisher("/ground_truth/collision", Bool, queue_size=1, latch=True)
        o.navigate.send_goal(NavigateToStateGoal(goal_state=6, goal_heading_rad=0.0))
        self.assertTrue(o.wait_phase(("HOPPING",), 200.0), o.phases)
        self.assertTrue(wait_for(lambda: collision.get_num_connections() > 0, 30.0))
        collision.publish(Bool(True))
        self.assertEqual(o.wait_done(o.navigate, 60.0), GoalStatus.ABORTED)
        self.assertEqual(outcome_name(o.navigate.get_result()), "COLLISION")
        time.sleep(1.0)
        since = time.time()
        time.sleep(2.0)
        self.assertTrue(all(v == 0.0 and w == 0.0 for _, v, w in o.commands_since(since)))
        state, result = self.navigate(NavigateToStateGoal(goal_state=2))
        self.assertEqual(outcome_name(result), "COLLISION")
        self.assertIn("crashed", result.message)

    def test_5_bad_parameters_stop_the_node_naming_them(self):
        for name, value in [("default_algorithm", "dijkstra"), ("update_rate_hz", "-1.0"),
                            ("max_position_std_m", "0.0"), ("max_reattachments", "-2"),
                            ("map_file", "/nonexistent/map.yaml")]:
            code, output = run_node("mission_executive", (name, value))
            self.assertNotEqual(code, 0, output)
            self.assertIn(name, output)
        # The launch files' start_state on the simulator and the EKF: no roadmap_file, an unknown state.
        maps = rospkg.RosPack().get_path("uav_mdp_nav") + "/maps/"
        code, output = run_node("unicycle_sim", ("start_state", "3"))
        self.assertNotEqual(code, 0, output)
        self.assertIn("roadmap_file", output)
        code, output = run_node("ekf_localization", ("marker_map_file", maps + "paper_room_markers.yaml"),
                                ("start_state", "99"), ("roadmap_file", maps + "paper_room_roadmap.yaml"))
        self.assertNotEqual(code, 0, output)
        self.assertIn("99 is not a state", output)

    def test_7_an_unknown_parameter_is_named_in_a_warning(self):
        # A misspelt supervision key would otherwise leave the default in place silently; the declared keys (the
        # follower's among them) and the node's own are read, so they are not warned about.
        output = start_node_briefly("mission_executive", "unknown parameter", ("attach_radius", "0.5"),
                                    ("attach_radius_m", "0.5"), ("min_hop_timeout_s", "20.0"),
                                    ("update_rate_hz", "10.0"))
        warned = [line for line in output.splitlines() if "unknown parameter" in line]
        self.assertEqual(len(warned), 1, output)
        self.assertIn("/attach_radius'", warned[0], output)


if __name__ == "__main__":
    rospy.init_node("test_mission_faults")
    rostest.rosrun("uav_mdp_nav", "mission_faults", MissionFaultsTest, sys.argv)
