#!/usr/bin/env python3
"""rostest: a mission waits for the drone's flight phase (flight_phase_topic) to say `airborne` before its first
target: with `on_ground` the executive stays in PLANNING and logs what it waits for, naming the topic and the phase;
once `airborne` is published the mission turns or hops."""
import sys
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log
from std_msgs.msg import String

from mission_helpers import MissionObserver
from recorder import Recorder
from rostest_helpers import wait_for

TOPIC = "/test/flight_phase"


class MissionFlightPhaseTest(unittest.TestCase):
    def test_the_first_target_waits_for_airborne(self):
        o = MissionObserver()
        logs = Recorder("/rosout", Log)
        phase_pub = rospy.Publisher(TOPIC, String, queue_size=1, latch=True)
        phase_pub.publish(String(data="on_ground"))
        o.wait_ready()
        self.assertTrue(wait_for(lambda: phase_pub.get_num_connections() > 0, 60.0), "executive not subscribed")

        o.send_navigate(6, heading=0.0, algorithm="astar")
        waiting = "the drone airborne (%s: on_ground)" % TOPIC
        self.assertTrue(wait_for(lambda: any(m.name == "/mission_executive" and waiting in m.msg
                                             for m in logs.values()), 120.0), o.phases)
        self.assertEqual(o.status.phase_name, "PLANNING", o.phases)
        self.assertFalse(any(p in ("TURNING", "HOPPING", "FINAL_ALIGN") for p in o.phases), o.phases)

        phase_pub.publish(String(data="airborne"))
        self.assertTrue(o.wait_phase(("TURNING", "HOPPING"), 300.0), o.phases)
        o.navigate.cancel_all_goals()
        time.sleep(1.0)


if __name__ == "__main__":
    rospy.init_node("test_mission_flight_phase")
    rostest.rosrun("uav_mdp_nav", "mission_flight_phase", MissionFlightPhaseTest, sys.argv)
