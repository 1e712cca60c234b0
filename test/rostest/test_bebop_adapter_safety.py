#!/usr/bin/env python3
"""rostest: bebop_adapter's safety rules against a fake bebop_autonomy driver (this node: the driver's latched
flying state and battery reports, advertised under bebop_msgs' type names, and what it receives on bebop/cmd_vel,
bebop/land, bebop/takeoff). The navigation stack's cmd_vel streams at 20 Hz throughout. Asserted, in order: only
zero commands until the driver reports hovering or flying, then the scaled command; teleop/cmd_vel beats cmd_vel
and gives way once silent for teleop_timeout_s; a battery report at land_battery_percent lands once with an ERROR
naming both; the e-stop lands within 0.2 s and holds the zero command, a reset is refused while airborne and
accepted once landed; with land_at_mission_end, mission/status turning from a flight to SUCCEEDED lands;
/diagnostics shows the flight."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Log
from std_msgs.msg import Empty, String
from uav_mdp_nav.msg import Ardrone3PilotingStateFlyingStateChanged as FlyingState
from uav_mdp_nav.msg import CommonCommonStateBatteryStateChanged as BatteryState
from uav_mdp_nav.msg import MissionStatus

from recorder import Recorder
from rostest_helpers import wait_for

NODE = "/bebop_adapter"


class DriverFlyingState(FlyingState):
    """The vendored message advertised under the driver's own type, as bebop_driver publishes it: the adapter's
    subscription connects because the md5sums are equal (ROS compares those, not the type names)."""
    _type = "bebop_msgs/Ardrone3PilotingStateFlyingStateChanged"


class DriverBatteryState(BatteryState):
    _type = "bebop_msgs/CommonCommonStateBatteryStateChanged"


def twist(v, w=0.0):
    t = Twist()
    t.linear.x = v
    t.angular.z = w
    return t


class CommandStream:
    """Publishes a Twist at 20 Hz on a topic while `value` is not None (the navigation stack's or an operator's)."""

    def __init__(self, topic):
        self.pub = rospy.Publisher(topic, Twist, queue_size=10)
        self.value = None
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not rospy.is_shutdown():
            value = self.value
            if value is not None:
                self.pub.publish(twist(value))
            time.sleep(0.05)


class BebopAdapterSafetyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_bebop_adapter_safety")
        cls.full_tilt_mps = rospy.get_param(NODE + "/max_tilt_deg") * rospy.get_param(
            NODE + "/speed_per_tilt_mps_per_deg")
        cls.land_percent = int(rospy.get_param(NODE + "/land_battery_percent"))
        cls.logs = Recorder("/rosout", Log)
        cls.bebop_cmd = Recorder("/bebop/cmd_vel", Twist)
        cls.lands = Recorder("/bebop/land", Empty, convert=lambda _: time.time())  # each landing's receipt time
        cls.takeoffs = Recorder("/bebop/takeoff", Empty)
        cls.phases = Recorder("/bebop/flight_phase", String, convert=lambda m: m.data)
        cls.diagnostics = Recorder("/diagnostics", DiagnosticArray)
        cls.flying_state_pub = rospy.Publisher("/bebop/states/ardrone3/PilotingState/FlyingStateChanged",
                                               DriverFlyingState, queue_size=1, latch=True)
        cls.battery_pub = rospy.Publisher("/bebop/states/common/CommonState/BatteryStateChanged",
                                          DriverBatteryState, queue_size=1, latch=True)
        cls.estop_pub = rospy.Publisher("/estop", Empty, queue_size=1)
        cls.estop_reset_pub = rospy.Publisher("/estop_reset", Empty, queue_size=1)
        cls.mission_pub = rospy.Publisher("/mission/status", MissionStatus, queue_size=10)
        cls.autonomy = CommandStream("/cmd_vel")
        cls.teleop = CommandStream("/teleop/cmd_vel")
        publishers = [cls.flying_state_pub, cls.battery_pub, cls.estop_pub, cls.estop_reset_pub, cls.mission_pub,
                      cls.autonomy.pub, cls.teleop.pub]
        assert wait_for(lambda: all(p.get_num_connections() > 0 for p in publishers), 30.0), "adapter not subscribed"
        assert wait_for(lambda: cls.bebop_cmd.count() > 0 and cls.lands.sub.get_num_connections() > 0, 30.0), \
            "no bebop/cmd_vel"
        assert wait_for(lambda: cls.logs.sub.get_num_connections() >= 1, 30.0), "not connected to the logs"

    def logged(self, level, *words):
        return any(m.name == NODE and m.level == level and all(w in m.msg for w in words)
                   for m in self.logs.since(0.0))

    def report(self, state):
        self.flying_state_pub.publish(DriverFlyingState(state=state))

    def normalized(self, fraction_of_full_tilt):
        return fraction_of_full_tilt * self.full_tilt_mps

    def wait_for_command(self, forward, timeout_s=10.0):
        return wait_for(lambda: self.bebop_cmd.latest() is not None and
                        abs(self.bebop_cmd.latest().linear.x - forward) < 1e-9, timeout_s)

    def assert_only_zero_for(self, duration_s):
        start = time.time()
        time.sleep(duration_s)
        sent = self.bebop_cmd.since(start)
        self.assertGreater(len(sent), 10 * duration_s)  # streamed at 20 Hz
        for c in sent:
            self.assertEqual((c.linear.x, c.angular.z), (0.0, 0.0))

    def wait_for_phase(self, phase):
        self.assertTrue(wait_for(lambda: self.phases.latest() == phase, 10.0),
                        "bebop/flight_phase %s, not %s" % (self.phases.latest(), phase))

    def test_1_zero_until_the_driver_reports_airborne(self):
        self.autonomy.value = self.normalized(0.5)
        self.wait_for_phase("waiting_for_driver")
        self.assert_only_zero_for(1.5)  # no report yet
        self.report(FlyingState.state_landed)
        self.wait_for_phase("on_ground")
        self.assert_only_zero_for(1.0)
        self.report(FlyingState.state_takingoff)
        self.wait_for_phase("taking_off")
        self.assert_only_zero_for(1.0)
        self.assertTrue(self.logged(Log.INFO, "the driver reports taking_off", "zero command"))

        self.report(FlyingState.state_hovering)
        self.assertTrue(self.wait_for_command(0.5), "no command once hovering")
        self.wait_for_phase("airborne")
        self.report(FlyingState.state_flying)
        start = time.time()
        time.sleep(1.0)
        sent = self.bebop_cmd.since(start)
        self.assertGreater(len(sent), 10)
        for c in sent:
            self.assertAlmostEqual(c.linear.x, 0.5, places=9)
        self.assertEqual(self.takeoffs.count(), 0)  # auto_takeoff is off in the shipped config

    def test_2_teleop_beats_cmd_vel_until_it_times_out(self):
        self.assertTrue(self.wait_for_command(0.5))
        self.teleop.value = self.normalized(-0.3)
        self.assertTrue(self.wait_for_command(-0.3), "teleop/cmd_vel not sent")
        start = time.time()
        time.sleep(1.0)
        sent = self.bebop_cmd.since(start)
        self.assertGreater(len(sent), 10)
        for c in sent:
            self.assertAlmostEqual(c.linear.x, -0.3, places=9)  # cmd_vel (0.5) streams on beside it
        self.assertTrue(wait_for(lambda: self.logged(Log.WARN, "commands from teleop"), 10.0))

        self.teleop.value = None
        self.assertTrue(self.wait_for_command(0.5), "cmd_vel not resumed after teleop fell silent")
        self.assertTrue(wait_for(lambda: self.logged(Log.WARN, "commands from autonomy", "timed out"), 10.0))

    def test_3_low_battery_lands_once(self):
        self.battery_pub.publish(DriverBatteryState(percent=80))
        time.sleep(1.0)
        self.assertEqual(self.lands.count(), 0)
        self.battery_pub.publish(DriverBatteryState(percent=self.land_percent))
        self.assertTrue(wait_for(lambda: self.lands.count() == 1, 10.0), "no bebop/land at land_battery_percent")
        self.assertTrue(wait_for(lambda: self.logged(Log.ERROR, "battery at %d%%" % self.land_percent,
                                                     "land_battery_percent"), 10.0))
        self.wait_for_phase("landing (low battery)")
        self.battery_pub.publish(DriverBatteryState(percent=self.land_percent - 5))
        time.sleep(1.0)
        self.assertEqual(self.lands.count(), 1)  # once

        self.report(FlyingState.state_landing)
        self.assert_only_zero_for(1.0)
        self.report(FlyingState.state_landed)
        self.wait_for_phase("landed (low battery)")
        # The operator takes off again by hand: commands pass once the drone hovers.
        self.report(FlyingState.state_hovering)
        self.assertTrue(self.wait_for_command(0.5))
        self.wait_for_phase("airborne")

    def test_4_estop_lands_at_once_and_latches(self):
        self.assertTrue(self.wait_for_command(0.5))
        lands_before = self.lands.count()
        sent_s = time.time()
        self.estop_pub.publish(Empty())
        self.assertTrue(wait_for(lambda: self.lands.count() > lands_before, 5.0), "no bebop/land on the e-stop")
        delay_s = self.lands.values()[lands_before] - sent_s
        self.assertLess(delay_s, 0.2, "bebop/land %.3f s after the e-stop" % delay_s)
        self.assertTrue(wait_for(lambda: self.logged(Log.ERROR, "e-stop", "estop_reset"), 10.0))

        # Latched: zero although the driver says hovering and both inputs stream.
        self.teleop.value = self.normalized(0.2)
        self.assert_only_zero_for(1.5)
        self.teleop.value = None
        self.estop_reset_pub.publish(Empty())
        self.assertTrue(wait_for(lambda: self.logged(Log.ERROR, "e-stop reset refused", "hovering"), 10.0))
        self.assert_only_zero_for(1.0)

        self.report(FlyingState.state_landing)
        self.report(FlyingState.state_landed)
        self.wait_for_phase("landed (e-stop)")
        self.estop_reset_pub.publish(Empty())
        self.assertTrue(wait_for(lambda: self.logged(Log.WARN, "e-stop released"), 10.0))
        self.assert_only_zero_for(0.5)  # still landed
        self.report(FlyingState.state_hovering)
        self.assertTrue(self.wait_for_command(0.5), "no command after the reset and a new take-off")

    def test_5_mission_end_lands(self):
        self.assertTrue(self.wait_for_command(0.5))
        lands_before = self.lands.count()
        self.mission_pub.publish(MissionStatus(phase=MissionStatus.SUCCEEDED, phase_name="SUCCEEDED"))
        time.sleep(1.0)
        self.assertEqual(self.lands.count(), lands_before)  # no flight ended: nothing to do
        self.mission_pub.publish(MissionStatus(phase=MissionStatus.HOPPING, phase_name="HOPPING"))
        time.sleep(0.3)
        self.mission_pub.publish(MissionStatus(phase=MissionStatus.SUCCEEDED, phase_name="SUCCEEDED",
                                               message="goal reached"))
        self.assertTrue(wait_for(lambda: self.lands.count() == lands_before + 1, 10.0), "no landing at the end")
        self.wait_for_phase("landing (mission end)")
        self.assertTrue(wait_for(lambda: self.logged(Log.WARN, "the mission ended", "goal reached"), 10.0))
        self.mission_pub.publish(MissionStatus(phase=MissionStatus.SUCCEEDED, phase_name="SUCCEEDED"))
        time.sleep(0.5)
        self.assertEqual(self.lands.count(), lands_before + 1)  # once per mission

    def test_6_diagnostics_show_the_flight(self):
        def flight_status():
            for array in reversed(self.diagnostics.values()):
                for status in array.status:
                    if "bebop_adapter" in status.name and "flight" in status.name:
                        return status
            return None

        start = time.time()
        self.assertTrue(wait_for(lambda: self.diagnostics.since(start + 1.0), 10.0))
        status = flight_status()
        self.assertIsNotNone(status, "no flight status on /diagnostics")
        values = {v.key: v.value for v in status.values}
        self.assertEqual(values["flying state"], "hovering")
        self.assertEqual(values["battery percent"], str(self.land_percent - 5))
        self.assertEqual(values["flight phase"], "landing (mission end)")
        self.assertEqual(values["command source"], "autonomy")
        self.assertEqual(values["e-stop"], "released")
        self.assertEqual(status.level, 1)  # WARN: low battery
        self.assertIn("low battery", status.message)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "bebop_adapter_safety", BebopAdapterSafetyTest, sys.argv)
