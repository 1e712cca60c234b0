#!/usr/bin/env python3
"""rostest: bebop_adapter against a fake bebop_autonomy driver (this node). The driver's 5 Hz odometry (body-frame
twist, angular left zero, yaw in the pose) comes out on odom with V and w; while the driver reports hovering,
cmd_vel is scaled to the driver's normalized bebop/cmd_vel (half the full-tilt speed -> 0.5, over-range -> clamped
to +-1 and logged, NaN -> zero naming the field), a missing cmd_vel turns into a streamed zero (hover) command;
Ctrl-C sends the zero command and bebop/land; auto_takeoff sends bebop/takeoff once; bad parameters stop the node
naming them."""
import math
import signal
import subprocess
import sys
import time
import unittest

import roslib.packages
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from std_msgs.msg import Empty
from uav_mdp_nav.msg import Ardrone3PilotingStateFlyingStateChanged as FlyingState

from recorder import Recorder
from rostest_helpers import run_node, wait_for, wrap, yaw_of

NODE = "/bebop_adapter"
FLYING_STATE_TOPIC = "bebop/states/ardrone3/PilotingState/FlyingStateChanged"


def flying_state_publisher(ns, state):
    """The driver's latched flying state under namespace ns, publishing `state`."""
    pub = rospy.Publisher(ns + "/" + FLYING_STATE_TOPIC, FlyingState, queue_size=1, latch=True)
    pub.publish(FlyingState(state=state))
    return pub


def twist(v, w):
    t = Twist()
    t.linear.x = v
    t.angular.z = w
    return t


def driver_odometry(stamp_s, x, y, yaw, vx, vy):
    """An odometry message as bebop_autonomy publishes it: odom -> base_link, body-frame linear twist, no angular."""
    m = Odometry()
    m.header.stamp = rospy.Time.from_sec(stamp_s)
    m.header.frame_id = "odom"
    m.child_frame_id = "base_link"
    m.pose.pose.position.x = x
    m.pose.pose.position.y = y
    m.pose.pose.position.z = 1.0
    m.pose.pose.orientation.z = math.sin(yaw / 2.0)
    m.pose.pose.orientation.w = math.cos(yaw / 2.0)
    m.twist.twist.linear.x = vx
    m.twist.twist.linear.y = vy
    return m


class BebopAdapterTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_bebop_adapter")
        cls.full_tilt_mps = rospy.get_param(NODE + "/max_tilt_deg") * rospy.get_param(
            NODE + "/speed_per_tilt_mps_per_deg")
        cls.max_yaw_radps = math.radians(rospy.get_param(NODE + "/max_rotation_speed_deg_s"))
        cls.logs = Recorder("/rosout", Log)
        cls.bebop_cmd = Recorder("/bebop/cmd_vel", Twist)
        cls.odom = Recorder("/odom", Odometry)
        cls.cmd_pub = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        cls.driver_odom_pub = rospy.Publisher("/bebop/odom", Odometry, queue_size=20)
        # The drone hovers: the adapter passes velocity commands only then (test_bebop_adapter_safety.py: before).
        cls.flying_state_pub = flying_state_publisher("", FlyingState.state_hovering)
        assert wait_for(lambda: cls.cmd_pub.get_num_connections() > 0 and
                        cls.driver_odom_pub.get_num_connections() > 0, 30.0), "adapter not subscribed"
        assert wait_for(lambda: cls.bebop_cmd.count() > 0, 30.0), "no bebop/cmd_vel"
        assert wait_for(lambda: cls.logs.sub.get_num_connections() >= 1, 30.0), "not connected to the logs"

    def logged(self, node, *words):
        return any(m.name == node and all(w in m.msg for w in words) for m in self.logs.since(0.0))

    def send(self, v, w, expect=None, hold_s=1.0):
        """Publishes cmd_vel (v, w) at 20 Hz until bebop/cmd_vel shows expect (linear.x, angular.z), then hold_s
        longer; returns the bebop/cmd_vel received during hold_s (the adapter settled on the command)."""
        matched = []

        def check():
            self.cmd_pub.publish(twist(v, w))
            time.sleep(0.05)
            last = self.bebop_cmd.since(time.time() - 0.2)
            if last and expect is not None and abs(last[-1].linear.x - expect[0]) < 1e-9 and \
                    abs(last[-1].angular.z - expect[1]) < 1e-9:
                matched.append(True)
            return matched

        self.assertTrue(wait_for(check, 20.0, poll_s=0.0), "bebop/cmd_vel never showed %s" % (expect,))
        start = time.time()
        while time.time() - start < hold_s:
            self.cmd_pub.publish(twist(v, w))
            time.sleep(0.05)
        return self.bebop_cmd.since(start)

    def test_1_odometry_at_5_hz_gives_v_and_w(self):
        # 0.3 m/s forward, 0.05 m/s drifting left, turning at 0.2 rad/s through +-pi; the pose integrated in the
        # driver's odom frame; stamps 0.2 s apart.
        t0, yaw0, v, w, dt = 1000.0, math.pi - 0.3, 0.3, 0.2, 0.2
        x, y, sent = 0.0, 0.0, []
        start = time.time()
        for k in range(16):
            yaw = wrap(yaw0 + w * dt * k)
            msg = driver_odometry(t0 + dt * k, x, y, yaw, v, 0.05)
            self.driver_odom_pub.publish(msg)
            sent.append(msg)
            x += v * dt * math.cos(yaw)
            y += v * dt * math.sin(yaw)
            time.sleep(dt)
        self.assertTrue(wait_for(lambda: len(self.odom.since(start)) >= 15, 10.0), "odom readings missing")
        out = self.odom.since(start)
        self.assertEqual(len(out), 15)  # the first message only starts the yaw-rate difference
        for reading, source in zip(out, sent[1:]):
            self.assertEqual(reading.header.stamp, source.header.stamp)
            self.assertEqual(reading.header.frame_id, "odom")
            self.assertEqual(reading.child_frame_id, "base_link")
            self.assertAlmostEqual(reading.twist.twist.linear.x, v, places=9)
            self.assertAlmostEqual(reading.twist.twist.angular.z, w, places=6)
            self.assertAlmostEqual(reading.twist.twist.linear.y, 0.05, places=9)
            self.assertAlmostEqual(reading.pose.pose.position.x, source.pose.pose.position.x, places=9)
            self.assertAlmostEqual(reading.pose.pose.position.y, source.pose.pose.position.y, places=9)
            self.assertEqual(reading.pose.pose.position.z, 0.0)  # planar
            self.assertAlmostEqual(wrap(yaw_of(reading.pose.pose.orientation) - yaw_of(source.pose.pose.orientation)),
                                   0.0, places=9)

        # A NaN twist is rejected naming the field; the next good message is used.
        bad = driver_odometry(t0 + dt * 16, x, y, 0.0, float("nan"), 0.0)
        self.driver_odom_pub.publish(bad)
        self.assertTrue(wait_for(lambda: self.logged(NODE, "rejected bebop/odom", "twist.twist.linear.x"), 10.0))

    def test_2_scaling_clamping_and_nan(self):
        # Half the full-tilt speed and a quarter of the max rotation speed.
        out = self.send(0.5 * self.full_tilt_mps, 0.25 * self.max_yaw_radps, (0.5, 0.25))
        self.assertGreater(len(out), 10)
        for c in out:
            self.assertAlmostEqual(c.linear.x, 0.5, places=9)
            self.assertAlmostEqual(c.angular.z, 0.25, places=9)
            self.assertEqual((c.linear.y, c.linear.z, c.angular.x, c.angular.y), (0.0, 0.0, 0.0, 0.0))

        # Backward and clockwise keep their signs.
        out = self.send(-0.2 * self.full_tilt_mps, -0.1 * self.max_yaw_radps, (-0.2, -0.1))
        self.assertAlmostEqual(out[-1].linear.x, -0.2, places=9)
        self.assertAlmostEqual(out[-1].angular.z, -0.1, places=9)

        # Over the range: clamped to +-1 and logged.
        out = self.send(3.0 * self.full_tilt_mps, -2.0 * self.max_yaw_radps, (1.0, -1.0), 1.5)
        self.assertGreater(len(out), 10)
        for c in out:
            self.assertEqual(c.linear.x, 1.0)
            self.assertEqual(c.angular.z, -1.0)
        self.assertTrue(wait_for(lambda: self.logged(NODE, "clamped"), 10.0))
        # The periodic line reports a non-zero saturated fraction.
        self.assertTrue(wait_for(lambda: any(
            m.name == NODE and "saturated (forward" in m.msg and not ", 0.0% saturated" in m.msg
            for m in self.logs.since(0.0)), 10.0))

        # NaN: the zero (hover) command and an error naming the field.
        out = self.send(float("nan"), 0.1, (0.0, 0.0))
        self.assertGreater(len(out), 5)
        for c in out:
            self.assertEqual((c.linear.x, c.angular.z), (0.0, 0.0))
        self.assertTrue(wait_for(lambda: self.logged(NODE, "non-finite linear.x", "hover"), 10.0))
        self.send(0.1 * self.full_tilt_mps, 0.0, (0.1, 0.0))
        out = self.send(0.1 * self.full_tilt_mps, float("inf"), (0.0, 0.0))
        self.assertTrue(all((c.linear.x, c.angular.z) == (0.0, 0.0) for c in out))
        self.assertTrue(wait_for(lambda: self.logged(NODE, "non-finite angular.z"), 10.0))

        # A good command afterwards flies again.
        out = self.send(0.1 * self.full_tilt_mps, 0.0, (0.1, 0.0))
        self.assertAlmostEqual(out[-1].linear.x, 0.1, places=9)

    def test_3_timeout_streams_hover(self):
        timeout_s = rospy.get_param(NODE + "/cmd_vel_timeout_s")
        self.send(0.3 * self.full_tilt_mps, 0.2 * self.max_yaw_radps, (0.3, 0.2))
        stopped = time.time()
        # The zero command once the timeout passed (waited for, not timed), then streamed on.
        self.assertTrue(wait_for(lambda: self.bebop_cmd.since(stopped + timeout_s) and
                                 self.bebop_cmd.since(stopped + timeout_s)[-1].linear.x == 0.0, 20.0))
        zero_from = time.time()
        time.sleep(1.5)
        after = self.bebop_cmd.since(zero_from)
        # Still streamed (the driver zeroes a command older than 0.2 s itself), and all zero.
        self.assertGreater(len(after), 10)
        for c in after:
            self.assertEqual((c.linear.x, c.angular.z), (0.0, 0.0))
        self.assertTrue(wait_for(lambda: self.logged(NODE, "no cmd_vel for", "hover"), 10.0))
        self.send(0.3 * self.full_tilt_mps, 0.0, (0.3, 0.0))
        self.assertTrue(wait_for(lambda: self.logged(NODE, "cmd_vel resumed"), 10.0))

    def test_4_ctrl_c_lands_and_auto_takeoff(self):
        ns = "/landing"
        takeoffs = Recorder(ns + "/bebop/takeoff", Empty)
        lands = Recorder(ns + "/bebop/land", Empty)
        commands = Recorder(ns + "/bebop/cmd_vel", Twist)
        cmd_pub = rospy.Publisher(ns + "/cmd_vel", Twist, queue_size=10)
        binary = roslib.packages.find_node("uav_mdp_nav", "bebop_adapter")[0]
        proc = subprocess.Popen([binary, "__name:=bebop_adapter_landing", "__ns:=" + ns, "_auto_takeoff:=true"],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        try:
            self.assertTrue(wait_for(lambda: takeoffs.count() > 0, 30.0), "no bebop/takeoff")
            flying_state = flying_state_publisher(ns, FlyingState.state_hovering)  # the driver: airborne
            self.assertTrue(wait_for(lambda: cmd_pub.get_num_connections() > 0, 30.0))
            for _ in range(30):
                cmd_pub.publish(twist(0.2, 0.0))
                time.sleep(0.05)
            self.assertTrue(wait_for(lambda: commands.count() and commands.latest().linear.x > 0.0, 10.0))
            self.assertEqual(lands.count(), 0)
            proc.send_signal(signal.SIGINT)  # what roslaunch sends on Ctrl-C
            output = proc.communicate(timeout=30)[0].decode(errors="replace")
        finally:
            if proc.poll() is None:
                proc.kill()
        self.assertEqual(proc.returncode, 0, output)
        self.assertTrue(wait_for(lambda: lands.count() > 0, 10.0), "no bebop/land: " + output)
        self.assertEqual(lands.count(), 1)
        self.assertEqual(takeoffs.count(), 1)
        last = commands.latest()
        self.assertEqual((last.linear.x, last.angular.z), (0.0, 0.0))
        self.assertIn("sent the zero command and " + ns + "/bebop/land", output)

    def test_5_bad_parameters_are_named(self):
        cases = [
            ("max_tilt_deg", "-5.0"),
            ("max_tilt_deg", "60.0"),
            ("speed_per_tilt_mps_per_deg", "0.0"),
            ("max_rotation_speed_deg_s", "-1.0"),
            ("odom_twist_frame", "sideways"),
            ("yaw_rate_source", "magic"),
            ("command_rate_hz", "0.0"),
            ("cmd_vel_timeout_s", "-1.0"),
            ("max_odom_gap_s", "0.0"),
            ("max_tilt_deg", "ten"),
            ("land_battery_percent", "150.0"),
            ("teleop_timeout_s", "0.0"),
        ]
        for name, value in cases:
            code, output = run_node("bebop_adapter", (name, value))
            self.assertNotEqual(code, 0, "%s=%s accepted:\n%s" % (name, value, output))
            # Quoted as the error names it ('max_tilt_deg' or '/node/max_tilt_deg'); the node's name contains it too.
            self.assertIn(name + "'", output, output)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "bebop_adapter_contract", BebopAdapterTest, sys.argv)
