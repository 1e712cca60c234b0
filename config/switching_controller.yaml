# switching_controller: DFL far from the target, the heading controller within switch_radius_m (paper eq. 7).
# Every key is optional; the value shown is the default. Gains must be finite and > 0.

# Control rate (Hz, > 0): cmd_vel and controller/status are published at this rate.
control_rate_hz: 20.0
# Pose input: the topic and its type, odometry (nav_msgs/Odometry: ground truth) or pose_with_covariance
# (geometry_msgs/PoseWithCovarianceStamped: the EKF belief). Relative names resolve in the node's namespace.
pose_topic: ground_truth/odom
pose_type: odometry
# A pose older than this stops the drone (s, > 0).
pose_timeout_s: 0.5
# Frame that poses and targets must be in (an empty frame_id is taken to mean this one).
world_frame: map
# /diagnostics (once a second of the node's time): the pose input below this rate (Hz, > 0; the EKF's belief is
# 20 Hz, ground truth 50 Hz) is WARN, none for 5 s ERROR; cmd_vel below half control_rate_hz is WARN; STOPPED is WARN.
min_pose_rate_hz: 5.0

# DFL gains, eq. 19 (1/s^2, 1/s). Equal, critically damped (kd^2 = 4 kp); the paper's kp = 0.3, kd = 0.4 break the
# paper's own gain conditions, see docs/errata.md E12.
kp1: 0.5
kp2: 0.5
kd1: 1.4142135623730951
kd2: 1.4142135623730951
# Floor on |xi|, the DFL compensator state that w divides by (eq. 18), m/s; below max_linear_speed_mps.
min_compensator_speed_mps: 0.02

# Heading controller, eq. 9 with the stable sign: w = -heading_gain_radps * tanh(heading_shape * heading_error).
heading_gain_radps: 0.5
heading_shape: 2.0

# epsilon of eq. 7 (m): beyond it DFL always drives.
switch_radius_m: 0.1
# DFL hands over to the heading controller once the position error is below this (m, <= switch_radius_m); the
# heading controller keeps control while within switch_radius_m. The band is hysteresis: the drone stops well
# inside epsilon and hover drift cannot make the modes chatter. Equal to switch_radius_m, it is eq. 7 exactly.
approach_radius_m: 0.05
# Heading error (rad) below which the target counts as reached (status ARRIVED, zero velocity).
heading_tolerance_rad: 0.01
# Saturation (Sec. III-C): |V| <= 0.4 m/s, |w| <= 0.5 rad/s.
max_linear_speed_mps: 0.4
max_angular_speed_radps: 0.5
