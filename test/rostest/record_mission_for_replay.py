#!/usr/bin/python3
"""Flies a short planned mission for the replay test's bag (replay_record.launch): asks /plan for start_state ->
goal_state (private params, default 0 -> 9, mdp_r1) and sends the path's states one by one to the switching
controller, each facing the next, waiting for ARRIVED; stops after the last state or max_sim_s (40) of sim time,
whichever comes first. Exits 0 (the launch then ends)."""
import math
import sys
import time

import rospy
from uav_mdp_nav.msg import ControllerStatus, Roadmap
from uav_mdp_nav.srv import Plan
from geometry_msgs.msg import PoseStamped

from rostest_helpers import target_pose, wait_for



def main():
    rospy.init_node("record_mission_for_replay")
    start = rospy.get_param("~start_state", 0)
    goal = rospy.get_param("~goal_state", 9)
    max_sim_s = rospy.get_param("~max_sim_s", 40.0)
    roadmap = rospy.wait_for_message("/roadmap", Roadmap, timeout=120)
    nodes = {n.id: (n.x, n.y) for n in roadmap.nodes}
    rospy.wait_for_service("/plan", timeout=120)
    plan = rospy.ServiceProxy("/plan", Plan)
    answer = wait_for(lambda: (lambda a: a if a.success else None)(plan(start_state=start, goal_state=goal, algorithm="mdp_r1")), 240, poll_s=0.5)
    if not answer:
        rospy.logerr("record_mission_for_replay: no plan %d -> %d", start, goal)
        return 1
    rospy.loginfo("record_mission_for_replay: path %s", list(answer.path))
    status = {"msg": None}
    rospy.Subscriber("/controller/status", ControllerStatus, lambda m: status.update(msg=m), queue_size=10)
    target_pub = rospy.Publisher("/controller/target", PoseStamped, queue_size=1, latch=True)
    wait_for(lambda: status["msg"] is not None, 60)
    t_start = rospy.Time.now().to_sec()
    path = list(answer.path)
    heading = 0.0
    for i, state in enumerate(path[1:], start=1):
        x, y = nodes[state]
        if i + 1 < len(path):
            nx, ny = nodes[path[i + 1]]
            heading = math.atan2(ny - y, nx - x)
        else:
            px, py = nodes[path[i - 1]]
            heading = math.atan2(y - py, x - px)
        target_pub.publish(target_pose(x, y, heading))

        def arrived():
            m = status["msg"]
            return (m.mode == ControllerStatus.ARRIVED and abs(m.target.x - x) < 1e-6 and abs(m.target.y - y) < 1e-6
                    ) or rospy.Time.now().to_sec() - t_start > max_sim_s
        wait_for(arrived, 300, poll_s=0.05)
        rospy.loginfo("record_mission_for_replay: state %d at sim %.1f s", state, rospy.Time.now().to_sec() - t_start)
        if rospy.Time.now().to_sec() - t_start > max_sim_s:
            break
    time.sleep(1.0)  # the last messages reach the recorder
    return 0


if __name__ == "__main__":
    sys.exit(main())
