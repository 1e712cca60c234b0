#!/usr/bin/env python3
"""rostest: floods of commands (1 kHz into unicycle_sim's cmd_vel and cmd_vel_watchdog's input) and images (100 Hz
into aruco_detector) for WARM_UP_S + MEASURE_S of wall time. Asserts every node alive, each node's VmRSS (from
/proc, the pid through the node's XML-RPC getPid) flat after the warm-up, and the backlog bounded: when the flood
stops, the watchdog passes the flood's last command and the detector its last image at once."""
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from sensor_msgs.msg import CameraInfo, Image
from std_msgs.msg import Header

from uav_mdp_nav.msg import MarkerObservationArray
from rostest_helpers import node_pid, paced, wait_for

NODES = ("/unicycle_sim", "/cmd_vel_watchdog", "/aruco_detector")
COMMAND_RATE_HZ = 1000.0
IMAGE_RATE_HZ = 100.0
WARM_UP_S = 10.0
MEASURE_S = 30.0
MAX_GROWTH_KB = 4096  # after the warm-up: allocator noise, not a queue growing with the flood's 30,000 messages
DRAIN_S = 3.0  # wall time for the flood's last message to come through a bounded backlog on 2 loaded cores


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise AssertionError("no VmRSS for pid %d" % pid)


class LoadFloodsTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node("test_load_floods")
        self.lock = threading.Lock()
        self.image = None
        self.info = None
        self.watchdog_out = []  # linear.x of each command the watchdog passed
        self.observation_stamps = []  # header stamps of the detector's observations
        rospy.Subscriber("/camera/image_raw", Image, self.on_image, queue_size=1)
        rospy.Subscriber("/camera/camera_info", CameraInfo, self.on_info, queue_size=1)
        rospy.Subscriber("/watchdog/cmd_vel", Twist, self.on_watchdog, queue_size=100)
        rospy.Subscriber("/markers/observations", MarkerObservationArray, self.on_observations, queue_size=100)
        self.sim_cmd = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        self.watchdog_cmd = rospy.Publisher("/flood/controller_cmd_vel", Twist, queue_size=10)
        self.heartbeat = rospy.Publisher("/heartbeat", Header, queue_size=10)
        self.flood_image = rospy.Publisher("/flood/image_raw", Image, queue_size=10)
        self.flood_info = rospy.Publisher("/flood/camera_info", CameraInfo, queue_size=1, latch=True)
        self.flooding = True

    def on_image(self, msg):
        with self.lock:
            self.image = msg

    def on_info(self, msg):
        with self.lock:
            self.info = msg

    def on_watchdog(self, msg):
        with self.lock:
            self.watchdog_out.append(msg.linear.x)

    def on_observations(self, msg):
        with self.lock:
            self.observation_stamps.append(msg.header.stamp)

    def flood_commands(self, counts):
        """1 kHz of commands into both inputs (linear.x a small ramp, so each differs) and 10 Hz of heartbeats."""
        for n in paced(COMMAND_RATE_HZ, lambda: self.flooding):
            command = Twist()
            command.linear.x = 0.001 * (n % 50)
            self.sim_cmd.publish(command)
            self.watchdog_cmd.publish(command)
            if n % 100 == 0:
                self.heartbeat.publish(Header(stamp=rospy.Time.now()))
            counts["commands"] = n + 1

    def flood_images(self, counts):
        for n in paced(IMAGE_RATE_HZ, lambda: self.flooding):
            with self.lock:
                image = self.image
            image.header.stamp = rospy.Time.now()
            self.flood_image.publish(image)
            counts["images"] = n + 1

    def test_floods(self):
        assert wait_for(lambda: rospy.get_rostime().to_sec() > 0.0, 60.0), "no /clock"
        self.assertTrue(wait_for(lambda: self.image is not None and self.info is not None, 60.0),
                        "the simulator's camera publishes nothing")
        self.flood_info.publish(self.info)
        self.assertTrue(wait_for(lambda: self.watchdog_cmd.get_num_connections() > 0 and
                                 self.sim_cmd.get_num_connections() > 0 and
                                 self.flood_image.get_num_connections() > 0, 60.0), "a node does not subscribe")
        pids = {name: node_pid(name, "/test_load_floods") for name in NODES}
        counts = {"commands": 0, "images": 0}
        floods = [threading.Thread(target=self.flood_commands, args=(counts,), daemon=True),
                  threading.Thread(target=self.flood_images, args=(counts,), daemon=True)]
        for flood in floods:
            flood.start()
        start = time.time()
        time.sleep(WARM_UP_S)
        samples = {name: [] for name in NODES}
        measure_start = time.time()
        counts_at_measure = dict(counts)
        while time.time() < measure_start + MEASURE_S:
            for name, pid in pids.items():
                self.assertTrue(os.path.exists("/proc/%d" % pid), "%s died under the flood" % name)
                samples[name].append(rss_kb(pid))
            time.sleep(1.0)
        elapsed = time.time() - measure_start
        command_rate = (counts["commands"] - counts_at_measure["commands"]) / elapsed
        image_rate = (counts["images"] - counts_at_measure["images"]) / elapsed
        self.flooding = False
        for flood in floods:
            flood.join(5.0)
        print("load_floods: %d commands (%.0f Hz) into each input, %d images (%.0f Hz), %.0f s; the watchdog passed "
              "%d commands, the detector published %d observation messages"
              % (counts["commands"], command_rate, counts["images"], image_rate, time.time() - start,
                 len(self.watchdog_out), len(self.observation_stamps)))
        for name in NODES:
            rss = samples[name]
            growth = max(rss[-5:]) - min(rss[:5])
            print("load_floods: %s VmRSS %d kB after warm-up, %d kB at the end, min %d max %d, growth %d kB"
                  % (name, rss[0], rss[-1], min(rss), max(rss), growth))
            self.assertLess(growth, MAX_GROWTH_KB, "%s grows under the flood: %s kB" % (name, rss))
        self.assertGreater(command_rate, 0.5 * COMMAND_RATE_HZ, "the test could not flood: %.0f Hz" % command_rate)
        self.assertGreater(image_rate, 0.5 * IMAGE_RATE_HZ, "the test could not flood: %.0f Hz" % image_rate)

        # The backlog is bounded: a distinct last command, and a last image, come through within DRAIN_S.
        final = Twist()
        final.linear.x = 0.123
        stop = time.time()
        self.heartbeat.publish(Header(stamp=rospy.Time.now()))
        self.watchdog_cmd.publish(final)
        self.assertTrue(wait_for(lambda: 0.123 in self.watchdog_out[-5:], DRAIN_S),
                        "the watchdog's last command did not come through within %.0f s" % DRAIN_S)
        last_image = self.image
        last_image.header.stamp = rospy.Time.now()
        self.flood_image.publish(last_image)
        self.assertTrue(wait_for(lambda: self.observation_stamps and self.observation_stamps[-1] ==
                                 last_image.header.stamp, DRAIN_S),
                        "the detector's last image did not come through within %.0f s" % DRAIN_S)
        print("load_floods: the last command and image came through in %.2f s" % (time.time() - stop))
        for name, pid in pids.items():
            self.assertTrue(os.path.exists("/proc/%d" % pid), "%s died" % name)
            self.assertEqual(node_pid(name, "/test_load_floods"), pid, "%s was restarted" % name)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "load_floods", LoadFloodsTest, sys.argv)
