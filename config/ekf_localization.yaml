# ekf_localization: EKF on (x, y, theta) (paper eqs. 13-17, corrected as in docs/errata.md E1-E3): predicts with the unicycle of
# eq. 3 and Q of eq. 4, corrects with marker range/bearing (eq. 5) gated by Mahalanobis distance, Joseph form.
# Every key is optional except marker_map_file; the value shown is the default.

# ArUco marker map (MarkerMap YAML): the landmark positions. Required. Unknown ids are reported once and dropped.
marker_map_file: ""
# What drives the prediction: odom (the twist of the 4 Hz velocity readings on odom, each used over the period it
# averages, then held) or cmd_vel (the commanded velocity, held from its receipt on).
prediction_source: odom

# Q of eq. 4: std(n_v) = eta_v |V| + sigma_v, std(n_w) = eta_w |w| + sigma_w (unitless, m/s, rad/s; >= 0).
# With prediction_source odom the readings measure the motion noise, but carry their own (unicycle_sim's
# reading_noise_*_mps = 0.02 held over 0.25 s, i.e. 0.02 sqrt(0.25) = 0.01 in eq. 3's sqrt(dt) units): the sigmas
# are hypot(0.01, 0.01) = 0.0141, like localization_eval --prediction odometry.
eta_v: 0.1
eta_w: 0.1
sigma_v: 0.0141
sigma_w: 0.0141
# When eq. 3's noise is drawn: per_step (a fresh draw every step, what the EKF's Q assumes) | per_rollout.
noise_mode: per_step
# Mahalanobis gate on each innovation: chi-square quantile with 2 dof (> 0; 9.21 = 99%). Larger ones are outliers.
gate_chi2: 9.21
# Re-localization: when the gated corrections outnumber the accepted ones by relocalize_after_gated (each gated one
# +1, each accepted one -1, never below 0; >= 0, 0 = never) and come from at least relocalize_min_markers distinct
# markers (>= 1), the estimate is taken to be lost rather than the markers wrong, and the covariance is multiplied by
# relocalize_inflation (>= 1) so that the next observations pull it back. A filter that a few markers hold on a wrong
# pose while the others are gated is not locked there; one wrong marker, however often seen, cannot trigger it.
relocalize_after_gated: 10
relocalize_min_markers: 2
relocalize_inflation: 4.0
# An input stamped earlier than the filter's time by more than this is stale and dropped with a warning (s, >= 0);
# within it, an observation is fused at the filter's time.
stale_tolerance_s: 0.1
# Predictions over longer gaps are split into steps of at most this (s, > 0).
max_prediction_step_s: 0.05
# With prediction_source odom, each reading is the mean velocity over the period since the previous one, and is
# used over all of it (observations fused meanwhile on the previous reading's velocity are fused again). A reading
# only averages over reading_period_s (s, >= 0; 0.25 = the simulator's 4 Hz; 0 = over any gap, right for
# bebop_adapter, whose readings span the gaps between the driver messages it got): one coming more
# than 1.5 periods after the previous means readings were lost, and the motion before its own period is unknown.
# It is predicted with this reading, with a velocity error of missed_reading_std_linear_mps /
# missed_reading_std_angular_radps (m/s, rad/s, >= 0) held over it added to the covariance, so that the
# observations after the gap are not gated out.
reading_period_s: 0.25
missed_reading_std_linear_mps: 0.2
missed_reading_std_angular_radps: 0.3

# Initial belief in map_frame (m, m, rad) and its standard deviations (m, m, rad; > 0). Reset at any time with
# initialpose (rviz "2D Pose Estimate"; its x, y, yaw covariance is used).
initial_x: 0.0
initial_y: 0.0
initial_theta: 0.0
# Or start at a roadmap state: start_state >= 0 takes (x, y) from that state of roadmap_file (required then).
start_state: -1
roadmap_file: ""
initial_sigma_x_m: 0.1
initial_sigma_y_m: 0.1
initial_sigma_theta_rad: 0.1

# belief (and tf map -> odom) rate (Hz, > 0): the estimate extrapolated to the current time.
publish_rate_hz: 20.0
# Warn when no marker correction was accepted for this long (s, > 0): the covariance only grows meanwhile. The
# controller's own pose_timeout_s looks at message age, not at this.
max_prediction_only_s: 5.0

# REP-105 frames. map -> odom = belief o (odom -> base_link)^-1, with odom -> base_link from the odom message
# (the odometry source, unicycle_sim or bebop_adapter, publishes that tf; docs/frames.md).
map_frame: map
odom_frame: odom
base_frame: base_link
# Publish tf map -> odom at publish_rate_hz (needs odom messages).
publish_map_odom_tf: true
# map -> odom is stamped this far ahead of now, as amcl's transform_tolerance, so that a lookup of map -> base_link
# at the current time finds it between two publications (s, >= 0).
transform_tolerance_s: 0.1
# An initialpose in another frame than map_frame is brought into map_frame through tf; wait up to this long for the
# transform, then reject it naming the frames (s, >= 0).
transform_timeout_s: 0.1
# The camera's mount: observations are range and bearing from the camera at the planar transform base_frame ->
# camera_mount_frame (a level camera_link, x along the optical axis), read from tf once at start; the node waits up
# to camera_mount_timeout_s (s of wall time, > 0) for it, then refuses to start naming both frames. Empty
# camera_mount_frame: the camera at base_frame. navigation.launch sets camera_link (its static transform, args
# camera_x, camera_y, camera_yaw; docs/frames.md).
camera_mount_frame: ""
camera_mount_timeout_s: 10.0

# /diagnostics (once a second of the node's time). The prediction input (odom, or cmd_vel with prediction_source
# cmd_vel) is WARN below min_prediction_rate_hz (Hz, > 0; the simulator's odom is 4 Hz, the Bebop's 5 Hz) and ERROR
# with none for 5 s; the belief is WARN below half publish_rate_hz. The belief's position std (sqrt of the larger
# eigenvalue of its x-y covariance) is WARN above position_std_warn_m, ERROR above position_std_error_m (m, > 0,
# warn <= error; 0.5 m: the executive's max_position_std_m, where it holds the drone); its message says when no marker
# correction came for max_prediction_only_s.
min_prediction_rate_hz: 2.0
position_std_warn_m: 0.3
position_std_error_m: 0.5
