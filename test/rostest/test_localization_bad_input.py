#!/usr/bin/env python3
"""rostest: NaN in odom and in observations, unknown marker ids, stale observations and unusable images are
rejected with an error naming the problem, the belief stays finite and keeps predicting; invalid parameters make
ekf_localization, aruco_detector and unicycle_sim refuse to start, naming the parameter."""
import math
import sys
import threading
import unittest

import rospkg
import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, Image
from uav_mdp_nav.msg import MarkerObservation, MarkerObservationArray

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
        cls.lock = threading.Lock()
        cls.beliefs = []
        cls.logs = []
        cls.detector_outputs = []
        cls.odom_pub = rospy.Publisher("/odom", Odometry, queue_size=10)
        cls.obs_pub = rospy.Publisher("/markers/observations", MarkerObservationArray, queue_size=10)
        cls.image_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=10)
        cls.info_pub = rospy.Publisher("/camera/camera_info", CameraInfo, queue_size=1, latch=True)
        rospy.Subscriber("/belief", PoseWithCovarianceStamped, cls.on_belief)
        cls.rosout_sub = rospy.Subscriber("/rosout", Log, cls.on_log, queue_size=200)
        rospy.Subscriber("/markers/observations", MarkerObservationArray, cls.on_observations)
        assert wait_for(lambda: cls.beliefs, 60.0), "no belief"
        assert wait_for(lambda: cls.odom_pub.get_num_connections() > 0 and cls.obs_pub.get_num_connections() > 0 and
                        cls.image_pub.get_num_connections() > 0, 30.0), "nodes not subscribed"
        # The nodes' log messages only reach the test once it is connected to each node's /rosout publisher.
        assert wait_for(lambda: cls.rosout_sub.get_num_connections() >= 3, 30.0), "not connected to the nodes' logs"

    @classmethod
    def on_belief(cls, msg):
        with cls.lock:
            cls.beliefs.append(msg)

    @classmethod
    def on_log(cls, msg):
        with cls.lock:
            cls.logs.append(msg)

    @classmethod
    def on_observations(cls, msg):
        if msg.header.frame_id == "detector_test":
            with cls.lock:
                cls.detector_outputs.append(msg)

    def logged(self, node, *words):
        """True once node logged a message containing every word."""
        with self.lock:
            return any(log.name == node and all(w in log.msg for w in words) for log in self.logs)

    def belief_count(self):
        with self.lock:
            return len(self.beliefs)

    def assert_beliefs_finite_and_going_on(self):
        before = self.belief_count()
        self.assertTrue(wait_for(lambda: self.belief_count() > before + 5, 30.0), "the belief stopped")
        with self.lock:
            recent = self.beliefs[-20:]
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
        with self.lock:
            reports = [log for log in self.logs if log.name == "/ekf_localization" and "id 42" in log.msg]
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

    def test_detector_skips_unusable_images_and_keeps_working(self):
        info = CameraInfo()
        info.width, info.height = 64, 48
        info.K = [50.0, 0.0, 31.5, 0.0, 50.0, 23.5, 0.0, 0.0, 1.0]
        self.info_pub.publish(info)
        rospy.sleep(1.0)
        wrong = Image(height=48, width=64, encoding="32FC1", step=64 * 4, data=bytes(64 * 48 * 4))
        wrong.header.frame_id = "detector_test"
        self.image_pub.publish(wrong)
        self.assertTrue(wait_for(lambda: self.logged("/aruco_detector", "unsupported encoding", "32FC1"), 30.0))
        rospy.sleep(2.5)  # image errors are throttled to one per 2 s
        empty = Image(height=0, width=0, encoding="mono8", step=0, data=b"")
        self.image_pub.publish(empty)
        self.assertTrue(wait_for(lambda: self.logged("/aruco_detector", "empty image"), 30.0))
        # A usable (blank) frame is still processed: an empty observation array with its stamp and frame.
        good = Image(height=48, width=64, encoding="mono8", step=64, data=bytes([128] * (64 * 48)))
        good.header.frame_id = "detector_test"
        good.header.stamp = rospy.Time.now()
        self.image_pub.publish(good)
        self.assertTrue(wait_for(lambda: self.detector_outputs, 30.0), "the detector stopped after bad images")
        self.assertEqual(self.detector_outputs[-1].header.stamp, good.header.stamp)
        self.assertEqual(len(self.detector_outputs[-1].observations), 0)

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
        ]
        for node_type, params, name in cases:
            code, output = run_node(node_type, *params)
            self.assertNotEqual(code, 0, "%s %s started:\n%s" % (node_type, params, output))
            self.assertIn(name, output, "%s %s: the error does not name '%s':\n%s" % (node_type, params, name, output))


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "localization_bad_input", LocalizationBadInputTest, sys.argv)
