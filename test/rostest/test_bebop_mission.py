#!/usr/bin/env python3
"""rostest: bebop_mission.launch's remapping with a fake Bebop2. This node plays the bebop_autonomy driver between
the simulator (namespace fake_bebop) and the launch: it republishes the simulator's 856x480 frames as the driver's
rgb8 bebop/image_raw through the Bebop2's lens distortion, with its calibration on bebop/camera_info, publishes bebop/odom at 5 Hz the way the
driver does (its own odom frame, body-frame twist, angular rate left zero), reports the drone hovering (latched
bebop/states/ardrone3/PilotingState/FlyingStateChanged, without which the adapter sends only zero), and flies bebop/cmd_vel by turning the
normalized command back into m/s and rad/s for the simulator. Asserts: the detector finds the right markers at the
right ranges in the 856x480 image (one of them only inside its wider field of view), the EKF predicts from the
adapter's 5 Hz odometry and stays on the ground truth, and the controller's target is reached through the adapter's
normalized commands (within 0.15 m and 0.1 rad by ground truth)."""
import math
import subprocess
import sys
import threading
import time
import unittest

import numpy
import rospkg
import rospy
import rostest
import yaml
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, Image
from uav_mdp_nav.msg import Ardrone3PilotingStateFlyingStateChanged, ControllerStatus, MarkerObservationArray

from rostest_helpers import target_pose, wait_for, wrap, yaw_of

START = (1.0, 1.0, math.pi)
TARGET = (0.6, 1.25, 3.0)
# The driver's odom frame is ENU-aligned, not the map: put it 0.7 rad and (2, -1) m away from the map frame.
ODOM_IN_MAP = (2.0, -1.0, 0.7)
BEBOP2_DISTORTION = [0.004974, -0.000130, -0.001212, 0.002192, 0.0]


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap(a[2] + b[2]))


def inverse(p):
    c, s = math.cos(p[2]), math.sin(p[2])
    return (-c * p[0] - s * p[1], s * p[0] - c * p[1], wrap(-p[2]))


class LensDistortion:
    """Resamples an undistorted frame into the one a plumb_bob lens (K, D) takes: each distorted pixel samples the
    undistorted frame where its ray lands (the fixed-point inverse cv::undistortPoints iterates), bilinearly."""

    def __init__(self, width, height, k, d):
        fx, fy, cx, cy = k[0], k[4], k[2], k[5]
        k1, k2, p1, p2, k3 = d
        u, v = numpy.meshgrid(numpy.arange(width, dtype=float), numpy.arange(height, dtype=float))
        xd, yd = (u - cx) / fx, (v - cy) / fy
        x, y = xd.copy(), yd.copy()
        for _ in range(30):
            r2 = x * x + y * y
            radial = 1.0 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2
            x = (xd - (2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x))) / radial
            y = (yd - (p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y)) / radial
        mu, mv = x * fx + cx, y * fy + cy
        self.inside = (mu >= 0) & (mu <= width - 1) & (mv >= 0) & (mv <= height - 1)
        mu, mv = numpy.clip(mu, 0, width - 1.001), numpy.clip(mv, 0, height - 1.001)
        self.u0, self.v0 = numpy.floor(mu).astype(int), numpy.floor(mv).astype(int)
        self.fu, self.fv = mu - self.u0, mv - self.v0

    def apply(self, grey):
        g = grey.astype(float)
        u0, v0, fu, fv = self.u0, self.v0, self.fu, self.fv
        out = ((1 - fu) * (1 - fv) * g[v0, u0] + fu * (1 - fv) * g[v0, u0 + 1] + (1 - fu) * fv * g[v0 + 1, u0] +
               fu * fv * g[v0 + 1, u0 + 1])
        out[~self.inside] = 120.0
        return numpy.clip(out + 0.5, 0, 255).astype(numpy.uint8)


class FakeBebopDriver:
    """The bebop_autonomy driver's topics, made from the simulator's."""

    def __init__(self, full_tilt_mps, max_yaw_radps):
        self.full_tilt_mps, self.max_yaw_radps = full_tilt_mps, max_yaw_radps
        self.lock = threading.Lock()
        self.truth = []  # (t, x, y, theta) in the map
        self.bebop_commands = []
        self.last_odom_s = 0.0
        self.lens = None  # built from the first camera_info
        self.image_pub = rospy.Publisher("/bebop/image_raw", Image, queue_size=2)
        self.info_pub = rospy.Publisher("/bebop/camera_info", CameraInfo, queue_size=2)
        self.odom_pub = rospy.Publisher("/bebop/odom", Odometry, queue_size=10)
        self.sim_cmd_pub = rospy.Publisher("/fake_bebop/cmd_vel", Twist, queue_size=10)
        # The drone is in the air (hovering): the adapter sends velocity only then. Latched, as the driver's.
        self.flying_state_pub = rospy.Publisher("/bebop/states/ardrone3/PilotingState/FlyingStateChanged",
                                                Ardrone3PilotingStateFlyingStateChanged, queue_size=1, latch=True)
        self.flying_state_pub.publish(Ardrone3PilotingStateFlyingStateChanged(
            state=Ardrone3PilotingStateFlyingStateChanged.state_hovering))
        rospy.Subscriber("/fake_bebop/camera/image_raw", Image, self.on_image, queue_size=2, buff_size=2 ** 24)
        rospy.Subscriber("/fake_bebop/camera/camera_info", CameraInfo, self.on_info, queue_size=2)
        rospy.Subscriber("/fake_bebop/ground_truth/odom", Odometry, self.on_truth, queue_size=100)
        rospy.Subscriber("/bebop/cmd_vel", Twist, self.on_bebop_command, queue_size=100)

    def on_image(self, msg):
        # The driver streams rgb8, frame camera_optical, through the Bebop2's (slightly distorting) lens.
        if self.lens is None:
            return
        grey = numpy.frombuffer(msg.data, dtype=numpy.uint8).reshape(msg.height, msg.step)[:, :msg.width]
        grey = self.lens.apply(grey)
        out = Image()
        out.header.stamp = msg.header.stamp
        out.header.frame_id = "camera_optical"
        out.height, out.width = msg.height, msg.width
        out.encoding = "rgb8"
        out.step = 3 * msg.width
        out.data = numpy.repeat(grey, 3, axis=1).tobytes()
        self.image_pub.publish(out)

    def on_info(self, msg):
        if self.lens is None:
            self.lens = LensDistortion(msg.width, msg.height, msg.K, BEBOP2_DISTORTION)
        msg.header.frame_id = "camera_optical"
        msg.distortion_model = "plumb_bob"
        msg.D = BEBOP2_DISTORTION
        self.info_pub.publish(msg)

    def on_truth(self, msg):
        p = msg.pose.pose
        pose = (p.position.x, p.position.y, yaw_of(p.orientation))
        t = msg.header.stamp.to_sec()
        with self.lock:
            self.truth.append((t,) + pose)
        if t - self.last_odom_s < 0.2:  # the driver's 5 Hz
            return
        self.last_odom_s = t
        x, y, yaw = compose(inverse(ODOM_IN_MAP), pose)
        odom = Odometry()
        odom.header.stamp = msg.header.stamp
        odom.header.frame_id = "odom"
        odom.child_frame_id = "base_link"
        odom.pose.pose.position.x, odom.pose.pose.position.y, odom.pose.pose.position.z = x, y, 1.0
        odom.pose.pose.orientation.z, odom.pose.pose.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
        odom.twist.twist.linear.x = msg.twist.twist.linear.x  # body frame; angular left zero, as the driver does
        self.odom_pub.publish(odom)

    def on_bebop_command(self, msg):
        with self.lock:
            self.bebop_commands.append(msg)
        # The drone flies the normalized command: back to m/s and rad/s under the adapter's model.
        self.sim_cmd_pub.publish(self.physical(msg))

    def physical(self, msg):
        out = Twist()
        out.linear.x = msg.linear.x * self.full_tilt_mps
        out.angular.z = msg.angular.z * self.max_yaw_radps
        return out

    def pose(self):
        with self.lock:
            return self.truth[-1][1:] if self.truth else None


class BebopMissionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_bebop_mission")
        cls.lock = threading.Lock()
        full_tilt = rospy.get_param("/bebop_adapter/max_tilt_deg") * rospy.get_param(
            "/bebop_adapter/speed_per_tilt_mps_per_deg")
        cls.driver = FakeBebopDriver(full_tilt, math.radians(rospy.get_param("/bebop_adapter/max_rotation_speed_deg_s")))
        with open(rospkg.RosPack().get_path("uav_mdp_nav") + "/maps/paper_room_markers.yaml") as f:
            cls.markers = {m["id"]: m for m in yaml.safe_load(f)["markers"]}
        cls.observations, cls.beliefs, cls.logs = [], [], []
        cls.status = None
        rospy.Subscriber("/markers/observations", MarkerObservationArray, cls.on_observations, queue_size=100)
        rospy.Subscriber("/belief", PoseWithCovarianceStamped, cls.on_belief, queue_size=100)
        rospy.Subscriber("/controller/status", ControllerStatus, cls.on_status, queue_size=10)
        cls.rosout = rospy.Subscriber("/rosout", Log, cls.on_log, queue_size=500)
        cls.initial_pub = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=1, latch=True)
        cls.target_pub = rospy.Publisher("/controller/target", PoseStamped, queue_size=1, latch=True)
        assert wait_for(lambda: cls.driver.pose() is not None and cls.beliefs and cls.status is not None, 90.0), \
            "no simulator, EKF or controller"
        assert wait_for(lambda: cls.rosout.get_num_connections() >= 4, 30.0), "not connected to the nodes' logs"
        # The real drone's start pose is given the way rviz's "2D Pose Estimate" gives it.
        initial = PoseWithCovarianceStamped()
        initial.header.frame_id = "map"
        initial.header.stamp = rospy.Time.now()
        initial.pose.pose.position.x, initial.pose.pose.position.y = START[0], START[1]
        initial.pose.pose.orientation.z, initial.pose.pose.orientation.w = math.sin(START[2] / 2), math.cos(START[2] / 2)
        initial.pose.covariance[0] = initial.pose.covariance[7] = 0.05 ** 2
        initial.pose.covariance[35] = 0.05 ** 2
        cls.initial_pub.publish(initial)
        assert wait_for(lambda: cls.logged("/ekf_localization", "from initialpose"), 30.0), "initialpose not taken"

    @classmethod
    def on_observations(cls, msg):
        with cls.lock:
            cls.observations.append(msg)

    @classmethod
    def on_belief(cls, msg):
        with cls.lock:
            cls.beliefs.append((time.time(), msg))

    @classmethod
    def on_status(cls, msg):
        cls.status = msg

    @classmethod
    def on_log(cls, msg):
        with cls.lock:
            cls.logs.append(msg)

    @classmethod
    def logged(cls, node, *words):
        with cls.lock:
            return any(m.name == node and all(w in m.msg for w in words) for m in cls.logs)

    def expected(self, marker_id, pose):
        m = self.markers[marker_id]
        return math.hypot(m["x"] - pose[0], m["y"] - pose[1]), wrap(math.atan2(m["y"] - pose[1], m["x"] - pose[0]) - pose[2])

    def test_1_detector_takes_the_856x480_stream(self):
        self.assertTrue(wait_for(lambda: len([o for o in self.observations if o.observations]) >= 20, 60.0),
                        "no observations from bebop/image_raw")
        self.assertTrue(self.logged("/aruco_detector", "camera 856x480", "fx 537.3", "plumb_bob D [0.004974"))
        pose = self.driver.pose()
        with self.lock:
            arrays = [o for o in self.observations if o.observations][-20:]
        seen = {}
        for a in arrays:
            self.assertEqual(a.header.frame_id, "camera_optical")
            for o in a.observations:
                seen.setdefault(o.id, []).append(o)
        self.assertEqual(set(seen), {19, 20, 21}, "ids %s" % sorted(seen))
        for marker_id, obs in sorted(seen.items()):
            range_m, bearing = self.expected(marker_id, pose)
            print("marker %d: expected range %.3f m, bearing %.3f rad; %d observations, worst range error %.3f m, "
                  "worst bearing error %.4f rad" % (marker_id, range_m, bearing, len(obs),
                                                    max(abs(o.range_m - range_m) for o in obs),
                                                    max(abs(wrap(o.bearing_rad - bearing)) for o in obs)))
            for o in obs:
                self.assertLess(abs(o.range_m - range_m), 0.1, "marker %d at %.3f m, seen at %.3f m" %
                                (marker_id, range_m, o.range_m))
                self.assertLess(abs(wrap(o.bearing_rad - bearing)), 0.01)
        # Marker 19 lies 33 degrees off the axis: outside a 640 px / 530 px-focal image, inside this one.
        self.assertGreater(abs(self.expected(19, pose)[1]), math.atan(320.0 / 530.0))
        self.assertFalse(self.logged("/aruco_detector", "skipping image"))

    def test_2_ekf_on_5_hz_odometry_and_flight_through_the_adapter(self):
        # The belief settles on the start (markers + odometry).
        self.assertTrue(wait_for(lambda: self.belief_error(self.driver.pose()) < 0.1, 30.0), "belief off the truth")
        with self.lock:
            n_commands = len(self.driver.bebop_commands)
        self.target_pub.publish(target_pose(*TARGET))
        self.assertTrue(wait_for(lambda: self.status.mode in (ControllerStatus.DFL, ControllerStatus.HEADING), 30.0))
        arrived = wait_for(lambda: self.status.mode == ControllerStatus.ARRIVED, 180.0)
        self.assertTrue(arrived, "not arrived: %s %s" % (self.status.mode_name, self.status.reason))
        time.sleep(1.0)
        x, y, theta = self.driver.pose()
        print("arrived: ground truth (%.3f, %.3f, %.3f), error %.3f m, %.3f rad; belief error %.3f m" %
              (x, y, theta, math.hypot(x - TARGET[0], y - TARGET[1]), wrap(theta - TARGET[2]),
               self.belief_error((x, y, theta))))
        self.assertLess(math.hypot(x - TARGET[0], y - TARGET[1]), 0.15, "ground truth (%.3f, %.3f)" % (x, y))
        self.assertLess(abs(wrap(theta - TARGET[2])), 0.1, "ground truth heading %.3f" % theta)

        # The flight went through the adapter's normalized commands, inside the controller's limits (0.4 m/s,
        # 0.5 rad/s), which are a fraction of the full scale.
        with self.lock:
            flown = self.driver.bebop_commands[n_commands:]
        moving = [c for c in flown if c.linear.x != 0.0 or c.angular.z != 0.0]
        print("%d bebop/cmd_vel during the flight, %d non-zero, max |linear.x| %.4f, max |angular.z| %.4f" %
              (len(flown), len(moving), max(abs(c.linear.x) for c in flown), max(abs(c.angular.z) for c in flown)))
        self.assertGreater(len(moving), 20)
        for c in flown:
            self.assertLessEqual(abs(c.linear.x), 0.4 / self.driver.full_tilt_mps + 1e-9)
            self.assertLessEqual(abs(c.angular.z), 0.5 / self.driver.max_yaw_radps + 1e-9)
        self.assertTrue(any(abs(c.linear.x) > 1e-3 for c in flown))

        # The EKF used the 5 Hz readings (no stale or rejected odom) and tracked the flight.
        self.assertFalse(self.logged("/ekf_localization", "odom"), [m.msg for m in self.logs if "odom" in m.msg])
        self.assertLess(self.belief_error(self.driver.pose()), 0.1)
        self.assertTrue(self.logged("/bebop_adapter", "first reading"))

    def test_3_bad_camera_info_is_named(self):
        # A NaN in D is rejected naming the entry; an unsupported model is used without its distortion, with a
        # warning; the driver's next good camera_info restores the calibration.
        info = CameraInfo()
        info.width, info.height = 856, 480
        info.K = [537.292878, 0.0, 427.331854, 0.0, 527.000348, 240.226888, 0.0, 0.0, 1.0]
        info.distortion_model = "plumb_bob"
        info.D = [0.0, 0.0, float("nan"), 0.0, 0.0]
        # The driver streams its good camera_info beside ours and the detector keeps only the newest message, so
        # each bad one is sent until the detector has answered it.
        self.assertTrue(self.publish_until(info, lambda: self.logged("/aruco_detector", "ignoring camera_info",
                                                                     "D[2] must be finite"), 20.0))
        info.distortion_model = "equidistant"
        info.D = [0.1, 0.01, 0.0, 0.0]
        self.assertTrue(self.publish_until(info, lambda: self.logged("/aruco_detector", "'equidistant' is not supported"),
                                           20.0))
        count = len(self.observations)
        self.assertTrue(wait_for(lambda: len(self.observations) > count + 10, 30.0), "detection stopped")

    def publish_until(self, info, condition, timeout_s):
        deadline = time.time() + timeout_s
        while time.time() < deadline and not rospy.is_shutdown():
            self.driver.info_pub.publish(info)
            if wait_for(condition, 0.25):
                return True
        return False

    def belief_error(self, pose):
        with self.lock:
            if not self.beliefs:
                return float("inf")
            b = self.beliefs[-1][1].pose.pose
        return math.hypot(b.position.x - pose[0], b.position.y - pose[1])

    def test_4_the_shipped_launch_wires_the_real_navigation(self):
        # bebop_mission.launch as a user starts it (the real navigation.launch, not this test's fixture): roslaunch
        # resolves it without running it; every navigation node is there, no simulator, and the detector reads
        # the driver's camera topics.
        def roslaunch(*args):
            done = subprocess.run(["roslaunch"] + list(args), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  timeout=60)
            return done.returncode, done.stdout.decode(errors="replace")

        code, nodes = roslaunch("--nodes", "uav_mdp_nav", "bebop_mission.launch")
        self.assertEqual(code, 0, nodes)
        for node in ("/bebop_adapter", "/aruco_detector", "/ekf_localization", "/roadmap_builder", "/mdp_planner",
                     "/switching_controller", "/mission_executive"):
            self.assertIn(node, nodes.split())
        self.assertNotIn("/unicycle_sim", nodes.split())
        self.assertNotIn("/recorder", nodes.split())
        self.assertNotIn("/rviz", nodes.split())
        code, nodes = roslaunch("--nodes", "uav_mdp_nav", "bebop_mission.launch", "record:=true", "rviz:=true")
        self.assertEqual(code, 0, nodes)
        for node in ("/recorder", "/rviz", "/mission_visualizer"):
            self.assertIn(node, nodes.split())
        code, command = roslaunch("--args", "/recorder", "uav_mdp_nav", "bebop_mission.launch", "record:=true",
                                  "bag_dir:=/flights")
        self.assertEqual(code, 0, command)
        for recorded in ("-o /flights/bebop_mission", " /odom ", " /belief ", " /mission/status ", " /bebop/cmd_vel ",
                         " /estop ", " /teleop/cmd_vel ", " /bebop/flight_phase "):
            self.assertIn(recorded, " ".join(command.split()) + " ")
        code, command = roslaunch("--args", "/aruco_detector", "uav_mdp_nav", "bebop_mission.launch")
        self.assertEqual(code, 0, command)
        self.assertIn("camera/image_raw:=bebop/image_raw", command)
        self.assertIn("camera/camera_info:=bebop/camera_info", command)
        code, params = roslaunch("--dump-params", "uav_mdp_nav", "bebop_mission.launch")
        self.assertEqual(code, 0, params)
        dumped = yaml.safe_load(params)
        self.assertEqual(dumped["/mission_executive/collision_topic"], "")
        self.assertFalse(dumped["/use_sim_time"])
        self.assertEqual(dumped["/bebop_adapter/land_battery_percent"], 20.0)
        self.assertEqual(dumped["/mission_executive/flight_phase_topic"], "bebop/flight_phase")
        self.assertFalse(dumped["/bebop_adapter/land_at_mission_end"])


if __name__ == "__main__":
    rostest.rosrun("uav_mdp_nav", "bebop_mission_fake_drone", BebopMissionTest, sys.argv)
