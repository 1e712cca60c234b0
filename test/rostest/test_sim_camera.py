#!/usr/bin/env python3
"""rostest: unicycle_sim's camera publishes mono8 640x480 images with a matching camera_info (K, P, zero
distortion, frame camera), stamped on the camera period of sim time, with the markers in view drawn."""
import sys
import unittest

import rospy
import rostest
from sensor_msgs.msg import CameraInfo, Image

from recorder import Recorder
from rostest_helpers import wait_for


class SimCameraTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_camera")
        cls.images = Recorder("/camera/image_raw", Image, queue_size=50)
        cls.infos = Recorder("/camera/camera_info", CameraInfo, queue_size=50)
        assert wait_for(lambda: cls.images.count() >= 30 and cls.infos.count() >= 30, 120.0), "too few frames"

    def test_camera_info_carries_the_intrinsics(self):
        info = self.infos.latest()
        self.assertEqual((info.width, info.height), (640, 480))
        self.assertEqual(info.header.frame_id, "camera")
        self.assertEqual(list(info.K), [530.0, 0.0, 319.5, 0.0, 530.0, 239.5, 0.0, 0.0, 1.0])
        self.assertEqual(list(info.P), [530.0, 0.0, 319.5, 0.0, 0.0, 530.0, 239.5, 0.0, 0.0, 0.0, 1.0, 0.0])
        self.assertTrue(all(d == 0.0 for d in info.D))

    def test_images_are_mono8_stamped_on_the_camera_period(self):
        images = self.images.values()
        info_stamps = {i.header.stamp for i in self.infos.values()}
        for image in images:
            self.assertEqual(image.encoding, "mono8")
            self.assertEqual((image.width, image.height, image.step), (640, 480, 640))
            self.assertEqual(len(image.data), 640 * 480)
            self.assertEqual(image.header.frame_id, "camera")
        stamps = [i.header.stamp.to_sec() for i in images]
        periods = [b - a for a, b in zip(stamps, stamps[1:])]
        self.assertTrue(all(p > 0 for p in periods), "stamps must increase")
        # 10 Hz of sim time; the integration steps are 0.01 s, and a busy camera thread may drop a frame.
        self.assertTrue(all(abs(p - 0.1) < 0.015 or abs(p - 0.2) < 0.015 for p in periods), periods)
        self.assertGreaterEqual(sum(abs(p - 0.1) < 0.015 for p in periods), 0.9 * len(periods))
        self.assertTrue(set(i.header.stamp for i in images[-10:]) <= info_stamps, "image without its camera_info")

    def test_markers_in_view_are_drawn(self):
        image = self.images.latest()
        pixels = bytearray(image.data)
        # The background is grey (100 floor, 140 wall); ArUco bitmaps add black cells and the white quiet zone.
        dark = sum(1 for v in pixels if v < 50)
        bright = sum(1 for v in pixels if v > 200)
        # Three 0.2 m markers at 1.9 m are about 56 px wide each; with the wall hiding them, a few hundred dark pixels
        # of distant markers remain.
        self.assertGreater(dark, 1500, "too few black marker cells: %d" % dark)
        self.assertGreater(bright, 1500, "too few white marker borders: %d" % bright)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "sim_camera", SimCameraTest, sys.argv)
