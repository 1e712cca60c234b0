#!/usr/bin/env python3
"""rostest: /clock jumps back from 15 s to 3 s of sim time mid-flight (as a looping bag replay does). Asserts every
node alive with the same pid, the EKF and the controller logging the jump, no non-zero command from the controller
or the watchdog after the jump until a fresh target, and a fresh target (with fresh heartbeats) flown again."""
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock, Log
from std_msgs.msg import Header

from rostest_helpers import node_pid, wait_for

NODES = ("/ekf_localization", "/switching_controller", "/cmd_vel_watchdog")
STEP_S = 0.01  # sim time per /clock message
RATE_HZ = 200.0  # /clock messages per wall second: sim time at 2x
JUMP_FROM_S = 15.0
JUMP_TO_S = 3.0
IN_FLIGHT_S = 0.3  # wall time after the jump for commands published before it to arrive
HEARTBEAT_PAUSE_S = 2.0  # wall time without heartbeats after the jump


def moving(twist):
    return abs(twist.linear.x) > 1e-9 or abs(twist.linear.y) > 1e-9 or abs(twist.angular.z) > 1e-9


class ClockJumpTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_clock_jump")
        self.lock = threading.Lock()
        self.sim_s = 0.0
        self.beating = True
        self.commands = {"controller": [], "watchdog": []}  # (wall receipt time, moving)
        self.logs = []
        self.beliefs = 0
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=10)
        self.heartbeat_pub = rospy.Publisher("/heartbeat", Header, queue_size=10)
        self.target_pub = rospy.Publisher("/controller/target", PoseStamped, queue_size=1)
        rospy.Subscriber("/controller/cmd_vel", Twist, lambda m: self.on_command("controller", m), queue_size=100)
        rospy.Subscriber("/watchdog/cmd_vel", Twist, lambda m: self.on_command("watchdog", m), queue_size=100)
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=100)
        rospy.Subscriber("/belief", PoseWithCovarianceStamped, self.on_belief, queue_size=10)
        self.running = True
        self.clock_thread = threading.Thread(target=self.play_clock, daemon=True)
        self.clock_thread.start()

    def tearDown(self):
        self.running = False
        self.clock_thread.join(2.0)

    def on_command(self, source, msg):
        with self.lock:
            self.commands[source].append((time.time(), moving(msg)))

    def on_log(self, msg):
        with self.lock:
            self.logs.append((msg.name, msg.msg))

    def on_belief(self, msg):
        with self.lock:
            self.beliefs += 1

    def play_clock(self):
        """Sim time at 2x; odom (standing still) at 10 Hz and heartbeats at 10 Hz of sim time."""
        n = 0
        next_time = time.time()
        while self.running and not rospy.is_shutdown():
            with self.lock:
                self.sim_s += STEP_S
                stamp = rospy.Time.from_sec(self.sim_s)
            self.clock_pub.publish(Clock(clock=stamp))
            if n % 10 == 0:
                odom = Odometry()
                odom.header.stamp = stamp
                odom.header.frame_id = "odom"
                odom.child_frame_id = "base_link"
                odom.pose.pose.orientation.w = 1.0
                self.odom_pub.publish(odom)
                if self.beating:
                    self.heartbeat_pub.publish(Header(stamp=stamp))
            n += 1
            next_time += 1.0 / RATE_HZ
            delay = next_time - time.time()
            if delay > 0:
                time.sleep(delay)

    def send_target(self):
        target = PoseStamped()
        target.header.frame_id = "map"
        target.header.stamp = rospy.Time.from_sec(self.sim_s)
        target.pose.position.x = 2.2
        target.pose.position.y = 1.0
        target.pose.orientation.w = 1.0
        self.target_pub.publish(target)

    def moving_since(self, source, since):
        with self.lock:
            return [t for t, m in self.commands[source] if t >= since and m]

    def test_clock_jump(self):
        self.assertTrue(wait_for(lambda: self.beliefs > 0, 60.0), "no belief")
        self.assertTrue(wait_for(lambda: self.target_pub.get_num_connections() > 0, 30.0), "no controller")
        pids = {name: node_pid(name, "/test_clock_jump") for name in NODES}
        start = time.time()
        self.send_target()
        self.assertTrue(wait_for(lambda: self.moving_since("watchdog", start), 30.0),
                        "the target is not flown before the jump")
        self.assertTrue(wait_for(lambda: self.sim_s >= JUMP_FROM_S, 60.0), "sim time does not reach the jump")

        self.beating = False
        with self.lock:
            self.sim_s = JUMP_TO_S
        jump = time.time()
        time.sleep(HEARTBEAT_PAUSE_S)
        self.beating = True
        time.sleep(3.0)  # fresh heartbeats, no fresh target: the watchdog passes the controller's zero commands
        settled = jump + IN_FLIGHT_S
        self.assertEqual(self.moving_since("controller", settled), [],
                         "the controller moved after the jump without a fresh target")
        self.assertEqual(self.moving_since("watchdog", settled), [],
                         "the watchdog passed a non-zero command after the jump without a fresh target")
        with self.lock:
            after = [t for t, _ in self.commands["watchdog"] if t >= settled]
        self.assertGreater(len(after), 10, "the watchdog fell silent after the jump")
        with self.lock:
            logs = list(self.logs)
        for node, words in (("/ekf_localization", "time jumped back"), ("/switching_controller", "time jumped back"),
                            ("/cmd_vel_watchdog", "the clock went back")):
            self.assertTrue(any(name == node and words in text for name, text in logs),
                            "%s did not log '%s'" % (node, words))

        fresh = time.time()
        self.send_target()
        self.assertTrue(wait_for(lambda: self.moving_since("watchdog", fresh), 30.0),
                        "a fresh target after the jump is not flown")
        for name, pid in pids.items():
            self.assertTrue(os.path.exists("/proc/%d" % pid), "%s died" % name)
            self.assertEqual(node_pid(name, "/test_clock_jump"), pid, "%s was restarted" % name)
        print("clock_jump: no command moved the drone from %.1f s after the jump until the fresh target; "
              "%d watchdog commands in between" % (IN_FLIGHT_S, len(after)))


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "clock_jump", ClockJumpTest, sys.argv)
