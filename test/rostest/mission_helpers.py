"""Shared by the mission rostests: one observer of the mission graph (ground truth, commands, statuses, roadmap)
and helpers to send goals through the executive's three inputs and wait for results on wall-clock deadlines."""
import math
import threading
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped, Twist
from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
from nav_msgs.msg import Odometry
from uav_mdp_nav.msg import (ControllerStatus, MissionStatus, NavigateToStateAction, NavigateToStateGoal,
                             NavigateToStateResult, Roadmap)

from rostest_helpers import target_pose, wait_for, wrap, yaw_of

OUTCOME_NAMES = {getattr(NavigateToStateResult, n): n for n in dir(NavigateToStateResult)
                 if n.isupper() and isinstance(getattr(NavigateToStateResult, n), int)}
ACTIVE = (GoalStatus.PENDING, GoalStatus.ACTIVE, GoalStatus.PREEMPTING, GoalStatus.RECALLING)


class MissionObserver:
    def __init__(self):
        self.lock = threading.Lock()
        self.truth = None  # (x, y, theta)
        self.truth_stamp = None  # sim time of self.truth
        self.truth_log = []  # (wall time, x, y, theta)
        self.cmd_log = []  # (wall time, v, w)
        self.cmd_sim_log = []  # (sim time of receipt, v, w): Twist has no stamp
        self.truth_sim_log = []  # (stamp, x, y, commanded v, commanded w): the simulator's twist is the command flown
        self.phases = []  # phase names in order of change
        self.status = None
        self.roadmap = None
        rospy.Subscriber("/ground_truth/odom", Odometry, self.on_truth, queue_size=50)
        rospy.Subscriber("/cmd_vel", Twist, self.on_cmd, queue_size=50)
        rospy.Subscriber("/mission/status", MissionStatus, self.on_status, queue_size=50)
        rospy.Subscriber("/roadmap", Roadmap, self.on_roadmap)
        self.belief = None  # (x, y, theta): for the failure messages
        rospy.Subscriber("/belief", PoseWithCovarianceStamped, self.on_belief, queue_size=10)
        self.navigate = actionlib.SimpleActionClient("/navigate", NavigateToStateAction)
        self.move_base = actionlib.SimpleActionClient("/move_base", MoveBaseAction)
        self.simple_goal = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=1)

    def on_truth(self, msg):
        p = msg.pose.pose
        with self.lock:
            self.truth = (p.position.x, p.position.y, yaw_of(p.orientation))
            self.truth_stamp = msg.header.stamp.to_sec()
            self.truth_log.append((time.time(),) + self.truth)
            self.truth_sim_log.append((self.truth_stamp, p.position.x, p.position.y, msg.twist.twist.linear.x,
                                       msg.twist.twist.angular.z))

    def on_belief(self, msg):
        p = msg.pose.pose
        with self.lock:
            self.belief = (p.position.x, p.position.y, yaw_of(p.orientation))

    def describe(self):
        """Truth and belief now, for an assertion's message."""
        with self.lock:
            return "truth %s, belief %s, phases %s" % (self.truth, self.belief, self.phases[-6:])

    def on_cmd(self, msg):
        with self.lock:
            self.cmd_log.append((time.time(), msg.linear.x, msg.angular.z))
            self.cmd_sim_log.append((rospy.get_rostime().to_sec(), msg.linear.x, msg.angular.z))

    def on_status(self, msg):
        with self.lock:
            self.status = msg
            if not self.phases or self.phases[-1] != msg.phase_name:
                self.phases.append(msg.phase_name)

    def on_roadmap(self, msg):
        self.roadmap = {n.id: (n.x, n.y) for n in msg.nodes}

    def wait_ready(self, timeout_s=120.0):
        ok = wait_for(lambda: self.truth is not None and self.roadmap is not None and self.status is not None,
                      timeout_s)
        assert ok, "no ground truth, roadmap or mission/status"
        assert self.wait_server(self.navigate, timeout_s), "no navigate server"
        assert self.wait_server(self.move_base, timeout_s), "no move_base server"

    @staticmethod
    def wait_server(client, timeout_s):
        deadline = time.time() + timeout_s
        while time.time() < deadline and not rospy.is_shutdown():
            if client.wait_for_server(rospy.Duration(0.5)):
                return True
        return False

    def send_navigate(self, goal_state, heading=float("nan"), algorithm="", pose=None):
        goal = NavigateToStateGoal(goal_state=goal_state, goal_heading_rad=heading, algorithm=algorithm)
        if pose is not None:
            goal.target_pose = pose
        self.navigate.send_goal(goal)

    def send_move_base(self, x, y, theta):
        self.move_base.send_goal(MoveBaseGoal(target_pose=target_pose(x, y, theta)))

    def send_simple_goal(self, x, y, theta):
        wait_for(lambda: self.simple_goal.get_num_connections() > 0, 30.0)
        self.simple_goal.publish(target_pose(x, y, theta))

    @staticmethod
    def wait_done(client, timeout_s):
        """Waits (wall time) until the goal is no longer active; returns its final actionlib state."""
        wait_for(lambda: client.get_state() not in ACTIVE, timeout_s, poll_s=0.1)
        # The result comes on its own topic and may arrive after the status that ended the goal.
        wait_for(lambda: client.get_result() is not None, 5.0, poll_s=0.05)
        return client.get_state()

    def wait_phase(self, names, timeout_s):
        return wait_for(lambda: self.status is not None and self.status.phase_name in names, timeout_s, poll_s=0.05)

    def error_to(self, state, heading=float("nan"), timeout_s=30.0):
        """Ground-truth distance to a roadmap state and heading error (NaN: not asked), from a ground truth stamped
        at or after the last mission/status: each topic's callback runs on its own thread, so the pose at hand can
        be older than the status that ended the mission."""
        with self.lock:
            status_stamp = self.status.header.stamp.to_sec()
            asked_stamp = self.truth_stamp
        fresh = wait_for(lambda: self.truth_stamp >= status_stamp, timeout_s)
        with self.lock:
            x, y, theta = self.truth
            rospy.loginfo("error_to(%d): status at %.2f s; ground truth at %.2f s %s (when asked: %.2f s), belief %s",
                          state, status_stamp, self.truth_stamp, self.truth, asked_stamp, self.belief)
        assert fresh, "no ground truth stamped after the mission status at %.2f s (last at %.2f s)" % (
            status_stamp, self.truth_stamp)
        sx, sy = self.roadmap[state]
        return math.hypot(x - sx, y - sy), (wrap(theta - heading) if not math.isnan(heading) else 0.0)

    def moved_since(self, wall_start):
        """Largest ground-truth distance from the first pose after a wall time (the hover noise of eq. 4 makes
        a path length meaningless for a drone held still)."""
        with self.lock:
            log = [p for p in self.truth_log if p[0] >= wall_start]
        return max((math.hypot(p[1] - log[0][1], p[2] - log[0][2]) for p in log), default=0.0)

    def sim_logs_since(self, sim_start):
        """cmd_vel and ground truth entries at or after a sim time."""
        with self.lock:
            return ([c for c in self.cmd_sim_log if c[0] >= sim_start],
                    [t for t in self.truth_sim_log if t[0] >= sim_start])

    def commands_since(self, wall_start):
        with self.lock:
            return [c for c in self.cmd_log if c[0] >= wall_start]


def outcome_name(result):
    return OUTCOME_NAMES.get(result.outcome, str(result.outcome)) if result is not None else "none"
