#!/usr/bin/env python3
"""rostest: cmd_vel_watchdog holds the drone (zero cmd_vel) until the first heartbeat, passes the controller's
commands while heartbeats arrive, holds again within heartbeat_timeout_s of sim time once they stop (ERROR on
/diagnostics), passes again when they return, and refuses an invalid timeout naming it."""
import sys
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Twist
from std_msgs.msg import Header

from rostest_helpers import run_node, wait_for

TIMEOUT_S = 0.5  # config/cmd_vel_watchdog.yaml's heartbeat_timeout_s
SLACK_S = 0.25  # sim time for the last heartbeat and command in flight, and the stop timer's period
LINK = "cmd_vel_watchdog: link"


class CmdVelWatchdogTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_cmd_vel_watchdog")
        cls.lock = threading.Lock()
        cls.out = []  # (sim receipt time, linear.x, angular.z)
        cls.link = []  # (sim receipt time, level)
        cls.beating = False
        cls.last_beat_s = None
        cls.heartbeat_pub = rospy.Publisher("/heartbeat", Header, queue_size=10)
        cls.cmd_pub = rospy.Publisher("/controller/cmd_vel", Twist, queue_size=10)
        rospy.Subscriber("/watchdog/cmd_vel", Twist, cls.on_out, queue_size=100)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics, queue_size=10)
        assert wait_for(lambda: rospy.get_rostime().to_sec() > 0.0, 60.0), "no /clock"
        assert wait_for(lambda: cls.cmd_pub.get_num_connections() > 0 and cls.heartbeat_pub.get_num_connections() > 0,
                        60.0), "the watchdog does not subscribe"
        cls.timers = [rospy.Timer(rospy.Duration(0.1), cls.beat), rospy.Timer(rospy.Duration(0.05), cls.command)]

    @classmethod
    def beat(cls, _event):
        if cls.beating:
            cls.heartbeat_pub.publish(Header(stamp=rospy.Time.now()))
            with cls.lock:
                cls.last_beat_s = rospy.get_rostime().to_sec()

    @classmethod
    def command(cls, _event):
        cmd = Twist()
        cmd.linear.x = 0.3
        cmd.angular.z = -0.2
        cls.cmd_pub.publish(cmd)

    @classmethod
    def on_out(cls, msg):
        with cls.lock:
            cls.out.append((rospy.get_rostime().to_sec(), msg.linear.x, msg.angular.z))

    @classmethod
    def on_diagnostics(cls, msg):
        for status in msg.status:
            if status.name.endswith(LINK):
                with cls.lock:
                    cls.link.append((rospy.get_rostime().to_sec(), status.level))

    def since(self, sim_s):
        with self.lock:
            return [o for o in self.out if o[0] >= sim_s]

    def link_since(self, sim_s):
        with self.lock:
            return [level for stamp, level in self.link if stamp >= sim_s]

    def wait_sim(self, seconds):
        until = rospy.get_rostime().to_sec() + seconds
        self.assertTrue(wait_for(lambda: rospy.get_rostime().to_sec() >= until, 60.0))

    def test_1_heartbeats_gate_the_commands(self):
        # No heartbeat yet: zero velocity, at stop_rate_hz (20 Hz: >= 10 in a second of sim time), WARN.
        start_s = rospy.get_rostime().to_sec()
        self.wait_sim(1.5)
        held = self.since(start_s)
        self.assertGreaterEqual(len(held), 10)
        self.assertTrue(all(o[1:] == (0.0, 0.0) for o in held), held[:5])
        self.assertTrue(wait_for(lambda: DiagnosticStatus.WARN in self.link_since(start_s), 30.0), self.link)

        # Heartbeats: the controller's commands pass unchanged, OK.
        CmdVelWatchdogTest.beating = True
        beat_s = rospy.get_rostime().to_sec()
        self.assertTrue(wait_for(lambda: any(o[1:] == (0.3, -0.2) for o in self.since(beat_s)), 30.0))
        self.wait_sim(2.5)
        passing = [o for o in self.since(beat_s) if o[0] > beat_s + 0.5]
        self.assertGreaterEqual(len(passing), 20)
        self.assertTrue(all(o[1:] == (0.3, -0.2) for o in passing), [o for o in passing if o[1:] != (0.3, -0.2)])
        ok_s = rospy.get_rostime().to_sec()
        self.assertTrue(wait_for(lambda: DiagnosticStatus.OK in self.link_since(ok_s), 30.0), self.link[-3:])

        # The heartbeats stop: within heartbeat_timeout_s (+ slack) of the last one, only zero velocity.
        CmdVelWatchdogTest.beating = False
        rospy.sleep(0.2)  # a beat in progress finishes
        with self.lock:
            last_beat_s = self.last_beat_s
        self.wait_sim(3.0)
        after = self.since(last_beat_s)
        moving = [o for o in after if o[1:] != (0.0, 0.0)]
        held = [o for o in after if o[1:] == (0.0, 0.0)]
        self.assertTrue(moving == [] or moving[-1][0] <= last_beat_s + TIMEOUT_S + SLACK_S,
                        "commands passed %.3f s after the last heartbeat" % (moving[-1][0] - last_beat_s))
        self.assertGreaterEqual(len(held), 40)  # 20 Hz over the last ~2.5 s
        self.assertLessEqual(held[0][0], last_beat_s + TIMEOUT_S + SLACK_S)
        self.assertTrue(wait_for(lambda: DiagnosticStatus.ERROR in self.link_since(last_beat_s + TIMEOUT_S), 30.0),
                        self.link[-3:])

        # They return: the commands pass again.
        CmdVelWatchdogTest.beating = True
        back_s = rospy.get_rostime().to_sec()
        self.assertTrue(wait_for(lambda: any(o[1:] == (0.3, -0.2) for o in self.since(back_s)), 30.0))
        first_pass_s = next(o[0] for o in self.since(back_s) if o[1:] == (0.3, -0.2))
        self.assertLess(first_pass_s - back_s, 1.0)

    def test_2_an_invalid_timeout_is_named(self):
        code, output = run_node("cmd_vel_watchdog", ("heartbeat_timeout_s", "-1.0"))
        self.assertEqual(code, 1, output)
        self.assertIn("heartbeat_timeout_s", output)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "cmd_vel_watchdog_contract", CmdVelWatchdogTest, sys.argv)
