#!/usr/bin/env python3
"""rostest: NaN in odom and in observations, unknown marker ids, stale observations and unusable images are
rejected with an error naming the problem, the belief stays finite and keeps predicting; the detector waits for a
valid camera_info (zero or NaN focal length ignored, naming K[0]); invalid parameters and bad marker maps make
ekf_localization, aruco_detector and unicycle_sim refuse to start, naming the parameter (the file and the field)."""
import math
import os
import shutil
import sys
import tempfile
import unittest

import rospkg
import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, Image
from uav_mdp_nav.msg import MarkerObservation, MarkerObservationArray

from recorder import Recorder
from rostest_helpers import run_node, wait_for

MARKERS = rospkg.RosPack().get_path("uav_mdp_nav") + "/maps/paper_room_markers.yaml"


def observation(marker_id, range_m=1.0, bearing_rad=0.0):
    o = MarkerObservation()
    o.id = marker_id
    o.range_m = range_m
    o.bearing_rad = bearing_rad
    o.incidence_rad = 0.1
    o.covariance = [0.01, 0.0, 0.0, 0.001]
    return o


class LocalizationBadInputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_localization_bad_input")
        cls.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=10)
        cls.obs_pub = rospy.Publisher("/markers/observations", MarkerObservationArray, queue_size=10)
        cls.image_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=10)
        cls.info_pub = rospy.Publisher("/camera/camera_info", CameraInfo, queue_size=1, latch=True)
        cls.beliefs = Recorder("/belief", PoseWithCovarianceStamped)
        cls.logs = Recorder("/rosout", Log)
        cls.detector_outputs = Recorder("/markers/observations", MarkerObservationArray,
                                        accept=lambda m: m.header.frame_id == "detector_test")
        assert wait_for(lambda: cls.beliefs.count(), 60.0), "no belief"
        assert wait_for(lambda: cls.odom_pub.get_num_connections() > 0 and cls.obs_pub.get_num_connections() > 0 and
                        cls.image_pub.get_num_connections() > 0, 30.0), "nodes not subscribed"
        # The nodes' log messages only reach the test once it is connected to each node's /rosout publisher.
        assert wait_for(lambda: cls.logs.sub.get_num_connections() >= 3, 30.0), "not connected to the nodes' logs"

    def logged(self, node, *words):
        """True once node logged a message containing every word."""
        return any(log.name == node and all(w in log.msg for w in words) for log in self.logs.values())

    def belief_count(self):
        return self.beliefs.count()

    def assert_beliefs_finite_and_going_on(self):
        before = self.belief_count()
        self.assertTrue(wait_for(lambda: self.belief_count() > before + 5, 30.0), "the belief stopped")
        recent = self.beliefs.values()[-20:]
        for b in recent:
            values = [b.pose.pose.position.x, b.pose.pose.position.y, b.pose.pose.orientation.z,
                      b.pose.pose.orientation.w] + list(b.pose.covariance)
            self.assertTrue(all(math.isfinite(v) for v in values), "non-finite belief: %s" % b)

    def publish_odom(self, vx=0.1, wz=0.0):
        msg = Odometry()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = "odom"
        msg.child_frame_id = "base_link"
        msg.pose.pose.orientation.w = 1.0
        msg.twist.twist.linear.x = vx
        msg.twist.twist.angular.z = wz
        self.odom_pub.publish(msg)

    def test_nan_odom_twist_is_rejected_and_the_belief_stays_finite(self):
        self.publish_odom(0.1)
        self.publish_odom(float("nan"))
        self.assertTrue(wait_for(lambda: self.logged("/ekf_localization", "non-finite", "twist.twist.linear.x"), 30.0))
        rospy.sleep(1.5)  # the error is throttled to once a second
        self.publish_odom(0.0, float("inf"))
        self.assertTrue(wait_for(lambda: self.logged("/ekf_localization", "twist.twist.angular.z"), 30.0))
        self.assert_beliefs_finite_and_going_on()

    def test_nan_observation_is_rejected_naming_the_field(self):
        msg = MarkerObservationArray()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = "camera"
        bad = observation(5)
        bad.range_m = float("nan")
        worse = observation(6)
        worse.covariance = [0.01, 0.0, 0.0, float("inf")]
        msg.observations = [bad, worse]
        self.obs_pub.publish(msg)
        self.assertTrue(wait_for(lambda: self.logged("/ekf_localization", "marker 5", "non-finite range_m"), 30.0))
        self.assert_beliefs_finite_and_going_on()

    def test_unknown_marker_id_is_reported_once(self):
        for _ in range(3):
            msg = MarkerObservationArray()
            msg.header.stamp = rospy.Time.now()
            msg.observations = [observation(42)]
            self.obs_pub.publish(msg)
            rospy.sleep(0.2)
        self.assertTrue(wait_for(lambda: self.logged("/ekf_localization", "id 42", "marker map"), 30.0))
        rospy.sleep(1.0)
        reports = [log for log in self.logs.values() if log.name == "/ekf_localization" and "id 42" in log.msg]
        self.assertEqual(len(reports), 1, "reported %d times" % len(reports))
        self.assert_beliefs_finite_and_going_on()

    def test_stale_observation_is_dropped_with_a_warning(self):
        self.publish_odom(0.0)  # moves the filter's time to now
        rospy.sleep(0.5)
        self.publish_odom(0.0)
        msg = MarkerObservationArray()
        msg.header.stamp = rospy.Time.now() - rospy.Duration(3.0)
        msg.observations = [observation(5)]
        self.obs_pub.publish(msg)
        self.assertTrue(wait_for(lambda: self.logged("/ekf_localization", "stale observation"), 30.0))

    def detector_output_count(self):
        return self.detector_outputs.count()

    def publish_test_image(self, **fields):
        image = Image(**fields)
        image.header.frame_id = "detector_test"
        image.header.stamp = rospy.Time.now()
        self.image_pub.publish(image)
        return image

    def good_image(self):
        return dict(height=48, width=64, encoding="mono8", step=64, data=bytes([128] * (64 * 48)))

    def camera_info(self, fx=50.0):
        info = CameraInfo()
        info.width, info.height = 64, 48
        info.K = [fx, 0.0, 31.5, 0.0, 50.0, 23.5, 0.0, 0.0, 1.0]
        return info

    def test_detector_waits_for_a_valid_camera_info_then_skips_unusable_images(self):
        # Nothing publishes camera_info before this test (the simulator has no camera here).
        self.publish_test_image(**self.good_image())
        self.assertTrue(wait_for(lambda: self.logged("/aruco_detector", "no valid camera_info", "none received"),
                                 30.0))
        # Zero and NaN focal lengths (an uncalibrated driver sends an all-zero K): ignored naming K[0]; images still
        # wait. Messages of one kind are throttled to one per 2 s, hence the pauses.
        for fx, shown in ((0.0, "got 0.0"), (float("nan"), "nan")):
            rospy.sleep(2.2)
            self.info_pub.publish(self.camera_info(fx))
            self.assertTrue(wait_for(lambda: self.logged("/aruco_detector", "ignoring camera_info", "K[0] (fx)",
                                                         shown), 30.0), "fx %s not reported" % fx)
            self.publish_test_image(**self.good_image())
            self.assertTrue(wait_for(lambda: self.logged("/aruco_detector", "no valid camera_info",
                                                         "last one rejected: K[0]", shown), 30.0))
        rospy.sleep(0.5)
        self.assertEqual(self.detector_output_count(), 0, "detected without valid intrinsics")

        self.info_pub.publish(self.camera_info())
        self.assertTrue(wait_for(lambda: self.logged("/aruco_detector", "camera 64x48"), 30.0))
        unusable = [
            (dict(height=48, width=64, encoding="32FC1", step=64 * 4, data=bytes(64 * 48 * 4)),
             ["unsupported encoding", "32FC1"]),
            (dict(height=0, width=0, encoding="mono8", step=0, data=b""), ["empty image"]),
            (dict(height=48, width=64, encoding="mono8", step=64, data=bytes(64 * 10)),
             ["shorter than step x height"]),
            (dict(height=48, width=64, encoding="mono8", step=10, data=bytes(64 * 48)), ["image step 10"]),
            (dict(height=24, width=32, encoding="mono8", step=32, data=bytes(32 * 24)), ["camera_info says 64x48"]),
        ]
        for fields, words in unusable:
            self.publish_test_image(**fields)
            self.assertTrue(wait_for(lambda: self.logged("/aruco_detector", "skipping image", *words), 30.0),
                            "not reported: %s" % words)
            rospy.sleep(2.2)  # image errors are throttled to one per 2 s
        self.assertEqual(self.detector_output_count(), 0, "an unusable image produced observations")
        # A bad camera_info now is ignored: the detector keeps the valid intrinsics and goes on.
        self.info_pub.publish(self.camera_info(0.0))
        self.assertTrue(wait_for(lambda: self.logged("/aruco_detector", "ignoring camera_info", "K[0] (fx)"), 30.0))
        # A usable (blank) frame is still processed: an empty observation array with its stamp and frame.
        good = self.publish_test_image(**self.good_image())
        self.assertTrue(wait_for(lambda: self.detector_outputs.count(), 30.0), "the detector stopped after bad input")
        self.assertEqual(self.detector_outputs.latest().header.stamp, good.header.stamp)
        self.assertEqual(len(self.detector_outputs.latest().observations), 0)

    def test_invalid_parameters_refuse_to_start_and_name_the_parameter(self):
        cases = [
            ("ekf_localization", [("marker_map_file", MARKERS), ("gate_chi2", "-1.0")], "gate_chi2"),
            ("ekf_localization", [], "marker_map_file"),
            ("ekf_localization", [("marker_map_file", "/nonexistent/markers.yaml")], "marker_map_file"),
            ("ekf_localization", [("marker_map_file", MARKERS), ("prediction_source", "imu")], "prediction_source"),
            ("ekf_localization", [("marker_map_file", MARKERS), ("stale_tolerance_s", "-0.5")], "stale_tolerance_s"),
            ("ekf_localization", [("marker_map_file", MARKERS), ("initial_sigma_x_m", "0.0")], "initial_sigma_x_m"),
            ("aruco_detector", [], "marker_map_file"),
            ("aruco_detector", [("marker_map_file", MARKERS), ("max_range_m", "-1.0")], "max_range_m"),
            ("aruco_detector", [("marker_map_file", MARKERS), ("sigma_range_m", "-0.1")], "sigma_range_m"),
            ("unicycle_sim", [("marker_map_file", MARKERS), ("fx_px", "-5.0")], "fx_px"),
            ("unicycle_sim", [("marker_map_file", MARKERS), ("camera_rate_hz", "0.0")], "camera_rate_hz"),
            ("unicycle_sim", [("marker_map_file", MARKERS), ("map_file", "/nonexistent/map.yaml")], "map_file"),
            # A camera mount nobody publishes: refused after camera_mount_timeout_s, naming both frames.
            ("ekf_localization", [("marker_map_file", MARKERS), ("camera_mount_frame", "no_camera_link"),
                                  ("camera_mount_timeout_s", "1.0")], "no tf from 'base_link' to 'no_camera_link'"),
            ("unicycle_sim", [("marker_map_file", MARKERS), ("camera_mount_frame", "no_camera_link"),
                              ("camera_mount_timeout_s", "1.0")], "no tf from 'base_link' to 'no_camera_link'"),
        ]
        for node_type, params, name in cases:
            code, output = run_node(node_type, *params)
            self.assertNotEqual(code, 0, "%s %s started:\n%s" % (node_type, params, output))
            self.assertIn(name, output, "%s %s: the error does not name '%s':\n%s" % (node_type, params, name, output))

    def test_bad_marker_map_refuses_to_start_naming_the_file_and_the_field(self):
        directory = tempfile.mkdtemp(prefix="bad_marker_maps_")
        header = "dictionary: DICT_4X4_50\nmarkers:\n"
        files = {
            "duplicate.yaml": (header + "  - {id: 3, x: 0.0, y: 0.0, yaw: 0.0, size_m: 0.2}\n"
                               "  - {id: 3, x: 1.0, y: 0.0, yaw: 0.0, size_m: 0.2}\n", ["duplicate id 3"]),
            "no_size.yaml": (header + "  - {id: 3, x: 0.0, y: 0.0, yaw: 0.0}\n", ["markers[0]", "size_m"]),
            "no_dictionary.yaml": ("markers:\n  - {id: 3, x: 0.0, y: 0.0, yaw: 0.0, size_m: 0.2}\n",
                                   ["'dictionary'"]),
            "bad_number.yaml": (header + "  - {id: 3, x: left, y: 0.0, yaw: 0.0, size_m: 0.2}\n", ["field 'x'"]),
        }
        try:
            for file_name, (text, words) in sorted(files.items()):
                path = os.path.join(directory, file_name)
                with open(path, "w") as f:
                    f.write(text)
                for node_type in ("aruco_detector", "ekf_localization"):
                    code, output = run_node(node_type, ("marker_map_file", path))
                    self.assertNotEqual(code, 0, "%s started with %s:\n%s" % (node_type, file_name, output))
                    for word in [path] + words:
                        self.assertIn(word, output, "%s with %s: the error does not say '%s':\n%s" %
                                      (node_type, file_name, word, output))
        finally:
            shutil.rmtree(directory)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "localization_bad_input", LocalizationBadInputTest, sys.argv)
