#!/usr/bin/python3
"""mission_client: sends one NavigateToState goal to mission_executive once it is up, waits for the result, prints
ONE summary line (outcome, flight time, final position and heading error against ground truth, the bag) and writes
it to ~summary_file too, then exits (0 on SUCCESS, 1 otherwise). mission.launch starts it with goal >= 0, with
required="true" so the launch ends with it.

Parameters (private): goal_state (int, required without goal_xy), goal_heading_rad (float, NaN = keep the heading), algorithm
('' = the executive's default), goal_snap (how a goal point was taken to goal_state, shown in the summary; ''),
bag (shown in the summary), summary_file, result_timeout_s (wall time, 900), server_timeout_s (wall time, 120),
goal_xy ('x,y[,theta]' in the map frame; '' = none): sent as a pose goal instead of goal_state (mission.launch does
so with map_topic, where the roadmap is built only when the map arrives; the executive takes it to the nearest
state, and the summary's error is against the point)."""
import math
import sys
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped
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


def pose_goal(text):
    """'x,y[,theta]' as a PoseStamped in the map frame; without theta a zero quaternion (keep the last hop's
    heading, as the navigate action reads it)."""
    values = [float(v) for v in text.split(",")]
    if len(values) not in (2, 3) or not all(math.isfinite(v) for v in values):
        raise ValueError("~goal_xy '%s': expected x,y or x,y,theta (finite numbers)" % text)
    pose = PoseStamped()
    pose.header.frame_id = "map"
    pose.pose.position.x, pose.pose.position.y = values[0], values[1]
    if len(values) == 3:
        pose.pose.orientation.z, pose.pose.orientation.w = math.sin(values[2] / 2.0), math.cos(values[2] / 2.0)
    return pose


def main():
    rospy.init_node("mission_client")
    goal_xy = str(rospy.get_param("~goal_xy", ""))
    goal_state = -1 if goal_xy else int(rospy.get_param("~goal_state"))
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
    if goal_xy:
        goal.target_pose = pose_goal(goal_xy)
        goal_snap = "goal_xy (%s) as a pose goal" % goal_xy
    rospy.loginfo("mission_client: goal %s (heading %s), algorithm '%s'%s",
                  "pose " + goal_xy if goal_xy else "state %d" % goal_state, heading, algorithm,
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
        target = goal.target_pose.pose.position if goal_xy else nodes.get(goal_state)
        if target is not None:
            p = truth.msg.pose.pose
            dist = math.hypot(p.position.x - target.x, p.position.y - target.y)
            head = wrap(yaw_of(p.orientation) - heading) if not math.isnan(heading) else float("nan")
            error = "final error %.3f m / %.3f rad (ground truth at (%.3f, %.3f, %.3f))" % (
                dist, head, p.position.x, p.position.y, yaw_of(p.orientation))
    name = OUTCOME_NAMES.get(result.outcome, str(result.outcome))
    line = "mission: %s (%d) to state %d%s%s, flight %.1f s sim (%.0f s wall), %s, re-attachments %d, bag %s" % (
        name, result.outcome, goal_state if goal_state >= 0 else result.final_state, " (" + goal_snap + ")" if goal_snap.startswith("goal_xy") else "",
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
