#!/usr/bin/env python3
"""rostest: the simulator's rendered camera, aruco_detector and ekf_localization localize the drone while the
switching controller flies targets on the belief. Asserts that the belief stays within 3 sigma of ground truth, that
observations carry only the marker map's ids, and that the belief-driven controller reaches the last target within
0.15 m by ground truth."""
import bisect
import math
import sys
import threading
import unittest

import rospkg
import rospy
import rostest
import yaml
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from uav_mdp_nav.msg import ControllerStatus, MarkerObservationArray

from rostest_helpers import target_pose, wait_for, wrap, yaw_of

# Legs east along y = 0 (east wall markers), north (none in range: prediction only), west (west wall markers),
# then a turn to face south (south wall markers).
TARGETS = [(1.5, 0.0, 1.57), (1.75, 1.8, 3.14), (0.3, 1.8, -1.57)]
REACH_TOLERANCE_M = 0.15
INSIDE_3_SIGMA_SHARE = 0.95


def nees(e, c):
    """e^T C^-1 e for a 3-vector and a symmetric 3x3 matrix (by Cramer's rule: no numpy needed)."""
    det = (c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) - c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
           c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]))
    inv = [[(c[(j + 1) % 3][(i + 1) % 3] * c[(j + 2) % 3][(i + 2) % 3] -
             c[(j + 1) % 3][(i + 2) % 3] * c[(j + 2) % 3][(i + 1) % 3]) / det for j in range(3)] for i in range(3)]
    return sum(e[i] * inv[i][j] * e[j] for i in range(3) for j in range(3))


class LocalizationSimTest(unittest.TestCase):
    truth = []  # (t, x, y, theta), in stamp order
    beliefs = []  # PoseWithCovarianceStamped
    observation_ids = []
    status = None

    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_localization_sim")
        cls.lock = threading.Lock()
        path = rospkg.RosPack().get_path("uav_mdp_nav") + "/maps/paper_room_markers.yaml"
        with open(path) as f:
            cls.known_ids = {m["id"] for m in yaml.safe_load(f)["markers"]}
        cls.target_pub = rospy.Publisher("/controller/target", PoseStamped, queue_size=1, latch=True)
        rospy.Subscriber("/ground_truth/odom", Odometry, cls.on_truth, queue_size=100)
        rospy.Subscriber("/belief", PoseWithCovarianceStamped, cls.on_belief, queue_size=100)
        rospy.Subscriber("/markers/observations", MarkerObservationArray, cls.on_observations, queue_size=100)
        rospy.Subscriber("/controller/status", ControllerStatus, cls.on_status)
        assert wait_for(lambda: cls.truth and cls.beliefs and cls.status is not None, 90.0), "no sim, EKF or controller"

    @classmethod
    def on_truth(cls, msg):
        p = msg.pose.pose
        with cls.lock:
            cls.truth.append((msg.header.stamp.to_sec(), p.position.x, p.position.y, yaw_of(p.orientation)))

    @classmethod
    def on_belief(cls, msg):
        with cls.lock:
            cls.beliefs.append(msg)

    @classmethod
    def on_observations(cls, msg):
        with cls.lock:
            cls.observation_ids.extend(o.id for o in msg.observations)

    @classmethod
    def on_status(cls, msg):
        with cls.lock:
            cls.status = msg

    def send_target(self, x, y, theta):
        self.target_pub.publish(target_pose(x, y, theta))

    def arrived_at(self, x, y):
        s = self.status
        return (s is not None and s.mode == ControllerStatus.ARRIVED and abs(s.target.x - x) < 1e-9
                and abs(s.target.y - y) < 1e-9)

    def truth_at(self, t):
        """Ground truth linearly interpolated at t, or None outside the recorded span."""
        times = [s[0] for s in self.truth]
        i = bisect.bisect_left(times, t)
        if i == 0 or i >= len(times):
            return None
        (t0, x0, y0, a0), (t1, x1, y1, a1) = self.truth[i - 1], self.truth[i]
        if t1 - t0 > 0.1:
            return None
        f = (t - t0) / (t1 - t0) if t1 > t0 else 0.0
        return x0 + f * (x1 - x0), y0 + f * (y1 - y0), a0 + f * wrap(a1 - a0)

    def test_1_belief_driven_controller_reaches_targets(self):
        for x, y, theta in TARGETS:
            self.send_target(x, y, theta)
            arrived = wait_for(lambda: self.arrived_at(x, y), 240.0)
            self.assertTrue(arrived, "target (%.2f, %.2f) not reached; last status %s" % (x, y, self.status))
        rospy.sleep(0.5)  # sim time: let the last ground truth in
        with self.lock:
            t, tx, ty, _ = self.truth[-1]
        x, y, _ = TARGETS[-1]
        error = math.hypot(tx - x, ty - y)
        self.assertLess(error, REACH_TOLERANCE_M, "ground truth %.3f m from the last target" % error)

    def test_2_belief_stays_within_3_sigma_of_ground_truth(self):
        with self.lock:
            beliefs = list(self.beliefs)
        inside = 0
        samples = 0
        sum_sq_error = 0.0
        sum_sigma = 0.0
        sum_nees = 0.0
        for b in beliefs:
            truth = self.truth_at(b.header.stamp.to_sec())
            if truth is None:
                continue
            p = b.pose.pose
            c = b.pose.covariance
            values = [p.position.x, p.position.y, p.orientation.z, p.orientation.w] + list(c)
            self.assertTrue(all(math.isfinite(v) for v in values), "non-finite belief %s" % b)
            self.assertEqual(b.header.frame_id, "map")
            errors = (p.position.x - truth[0], p.position.y - truth[1], wrap(yaw_of(p.orientation) - truth[2]))
            sigmas = (math.sqrt(c[0]), math.sqrt(c[7]), math.sqrt(c[35]))
            samples += 1
            inside += all(abs(e) <= 3.0 * s for e, s in zip(errors, sigmas))
            sum_sq_error += errors[0] ** 2 + errors[1] ** 2
            sum_sigma += math.hypot(sigmas[0], sigmas[1])
            sum_nees += nees(errors, [[c[0], c[1], c[5]], [c[6], c[7], c[11]], [c[30], c[31], c[35]]])
        self.assertGreater(samples, 200, "too few beliefs matched with ground truth")
        share = inside / samples
        rmse = math.sqrt(sum_sq_error / samples)
        mean_sigma = sum_sigma / samples
        rospy.loginfo("belief within 3 sigma: %.3f of %d samples; position rmse %.3f m, mean sigma %.3f m, "
                      "mean NEES %.2f (3 for a consistent filter)", share, samples, rmse, mean_sigma,
                      sum_nees / samples)
        self.assertGreaterEqual(share, INSIDE_3_SIGMA_SHARE, "belief inside 3 sigma in only %.3f of %d samples" %
                                (share, samples))
        # 3 sigma is easy to meet with a huge covariance: the markers must keep it small, and the error too.
        self.assertLess(mean_sigma, 0.15, "the covariance is too wide to mean anything")
        self.assertLess(rmse, 0.1)

    def test_3_observations_carry_known_ids_only(self):
        with self.lock:
            ids = list(self.observation_ids)
        self.assertGreater(len(ids), 100, "too few marker observations")
        unknown = set(ids) - self.known_ids
        self.assertFalse(unknown, "observations of ids not in the marker map: %s" % sorted(unknown))
        self.assertGreaterEqual(len(set(ids)), 4, "markers of several walls should have been seen")


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "localization_sim", LocalizationSimTest, sys.argv)
