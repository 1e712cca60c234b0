#!/usr/bin/env python3
"""rostest: with publish_ideal_observations, unicycle_sim publishes markers/observations at the camera rate with the
markers in view, their range and bearing around the true values within the eq. 6 covariance they carry, and no
images."""
import math
import sys
import unittest

import rospkg
import rospy
import rostest
import yaml
from nav_msgs.msg import Odometry
from uav_mdp_nav.msg import MarkerObservationArray

from recorder import Recorder
from rostest_helpers import wait_for, wrap, yaw_of


class SimIdealObservationsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_ideal_observations")
        path = rospkg.RosPack().get_path("uav_mdp_nav") + "/maps/paper_room_markers.yaml"
        with open(path) as f:
            cls.markers = {m["id"]: m for m in yaml.safe_load(f)["markers"]}
        cls.arrays = Recorder("/markers/observations", MarkerObservationArray, queue_size=50)
        cls.truth = Recorder("/ground_truth/odom", Odometry)
        assert wait_for(lambda: cls.arrays.count() >= 30 and cls.truth.count() > 0, 120.0), "too few observations"

    def test_observations_of_the_markers_in_view_within_their_covariance(self):
        # The drone hovers (no cmd_vel) but drifts under the motion noise, by more than eq. 6's sub-milliradian
        # bearing std: each frame is judged against the ground truth at its own stamp.
        truth = [(t.header.stamp.to_sec(), t.pose.pose) for t in self.truth.values()]
        arrays = self.arrays.values()
        seen = set()
        normalized = []
        for array in arrays:
            self.assertEqual(array.header.frame_id, "camera")
            stamp = array.header.stamp.to_sec()
            gap, p = min(((abs(t - stamp), pose) for t, pose in truth), key=lambda entry: entry[0])
            if gap > 0.011:  # ground truth at 50 Hz (0.02 s): a frame without its own truth sample is not judged
                continue
            x, y, theta = p.position.x, p.position.y, yaw_of(p.orientation)
            for o in array.observations:
                self.assertIn(o.id, self.markers)
                seen.add(o.id)
                m = self.markers[o.id]
                true_range = math.hypot(m["x"] - x, m["y"] - y)
                true_bearing = wrap(math.atan2(m["y"] - y, m["x"] - x) - theta)
                normalized.append((o.range_m - true_range) / math.sqrt(o.covariance[0]))
                normalized.append(wrap(o.bearing_rad - true_bearing) / math.sqrt(o.covariance[3]))
        self.assertEqual(seen, {20, 21}, "the west wall markers in the field of view")
        self.assertGreater(len(normalized), 40, "too few frames with a ground-truth sample at their stamp")
        # The normalized errors must look like N(0, 1).
        rms = math.sqrt(sum(v * v for v in normalized) / len(normalized))
        self.assertLess(rms, 2.0, "normalized error rms %.2f" % rms)
        self.assertGreater(rms, 0.3, "no noise sampled (rms %.2f)" % rms)

    def test_no_images_in_this_mode(self):
        topics = [name for name, _ in rospy.get_published_topics()]
        self.assertIn("/markers/observations", topics)
        self.assertNotIn("/camera/image_raw", topics)

    def test_published_at_the_camera_rate(self):
        stamps = [a.header.stamp.to_sec() for a in self.arrays.values()]
        periods = [b - a for a, b in zip(stamps, stamps[1:])]
        self.assertGreaterEqual(sum(abs(p - 0.1) < 0.015 for p in periods), 0.9 * len(periods), periods)


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "sim_ideal_observations", SimIdealObservationsTest, sys.argv)
