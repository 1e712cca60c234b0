#!/usr/bin/python3
"""mission_client: sends one NavigateToState goal to mission_executive once it is up, waits for the result, prints
ONE summary line (outcome, flight time, final position and heading error against ground truth, the bag) and writes
it to ~summary_file too, then exits (0 on SUCCESS, 1 otherwise). mission.launch starts it with goal >= 0, with
required="true" so the launch ends with it.

Parameters (private): goal_state (int, required), goal_heading_rad (float, NaN = keep the heading), algorithm
('' = the executive's default), goal_snap (how a goal point was taken to goal_state, shown in the summary; ''),
bag (shown in the summary), summary_file, result_timeout_s (wall time, 900), server_timeout_s (wall time, 120)."""
import math
import sys
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from nav_msgs.msg import Odometry

from uav_mdp_nav.msg import NavigateToStateAction, NavigateToStateGoal, NavigateToStateResult, Roadmap

OUTCOME_NAMES = {getattr(NavigateToStateResult, n): n for n in dir(NavigateToStateResult)
                 if n.isupper() and isinstance(getattr(NavigateToStateResult, n), int)}


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(angle):
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


class Latest:
    def __init__(self):
        self.msg = None
        self.wall = 0.0

    def __call__(self, msg):
        self.msg = msg
        self.wall = time.time()


def main():
    rospy.init_node("mission_client")
    goal_state = int(rospy.get_param("~goal_state"))
    heading = float(rospy.get_param("~goal_heading_rad", float("nan")))
    algorithm = rospy.get_param("~algorithm", "")
    goal_snap = str(rospy.get_param("~goal_snap", ""))
    bag = rospy.get_param("~bag", "")
    summary_file = rospy.get_param("~summary_file", "")
    result_timeout_s = float(rospy.get_param("~result_timeout_s", 900.0))
    server_timeout_s = float(rospy.get_param("~server_timeout_s", 120.0))

    truth, roadmap = Latest(), Latest()
    rospy.Subscriber("ground_truth/odom", Odometry, truth)
    rospy.Subscriber("roadmap", Roadmap, roadmap)
    client = actionlib.SimpleActionClient("navigate", NavigateToStateAction)
    wall_start = time.time()
    while not client.wait_for_server(rospy.Duration(0.5)):
        if rospy.is_shutdown() or time.time() - wall_start > server_timeout_s:
            return finish("mission: NOT_READY: no navigate action server after %.0f s" % server_timeout_s,
                          summary_file, False)
    goal = NavigateToStateGoal(goal_state=goal_state, algorithm=algorithm, goal_heading_rad=heading)
    rospy.loginfo("mission_client: goal state %d (heading %s), algorithm '%s'%s", goal_state, heading, algorithm,
                  " (" + goal_snap + ")" if goal_snap else "")
    client.send_goal(goal)
    wall_goal = time.time()
    while client.get_state() in (GoalStatus.PENDING, GoalStatus.ACTIVE):
        if rospy.is_shutdown() or time.time() - wall_goal > result_timeout_s:
            client.cancel_goal()
            return finish("mission: TIMEOUT: no result after %.0f s of wall time" % result_timeout_s,
                          summary_file, False)
        time.sleep(0.05)
    result = client.get_result()
    wall_s = time.time() - wall_start
    if result is None:
        return finish("mission: FAILURE: no result (action state %d: %s)" % (client.get_state(),
                      client.get_goal_status_text()), summary_file, False)
    # The ground truth a moment after the result: where the drone really ended.
    after = time.time()
    while truth.wall < after + 0.2 and time.time() < after + 3.0:
        time.sleep(0.02)
    error = "no ground truth"
    if truth.msg is not None and roadmap.msg is not None:
        nodes = {n.id: n for n in roadmap.msg.nodes}
        if goal_state in nodes:
            p = truth.msg.pose.pose
            dist = math.hypot(p.position.x - nodes[goal_state].x, p.position.y - nodes[goal_state].y)
            head = wrap(yaw_of(p.orientation) - heading) if not math.isnan(heading) else float("nan")
            error = "final error %.3f m / %.3f rad (ground truth at (%.3f, %.3f, %.3f))" % (
                dist, head, p.position.x, p.position.y, yaw_of(p.orientation))
    name = OUTCOME_NAMES.get(result.outcome, str(result.outcome))
    line = "mission: %s (%d) to state %d%s%s, flight %.1f s sim (%.0f s wall), %s, re-attachments %d, bag %s" % (
        name, result.outcome, goal_state, " (" + goal_snap + ")" if goal_snap.startswith("goal_xy") else "",
        "" if not result.message else " [" + result.message + "]",
        result.flight_time_s, wall_s, error, result.reattachments, bag if bag else "none")
    return finish(line, summary_file, result.outcome == NavigateToStateResult.SUCCESS)


def finish(line, summary_file, ok):
    print(line, flush=True)
    if summary_file:
        with open(summary_file, "w") as f:
            f.write(line + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
