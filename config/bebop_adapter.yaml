# bebop_adapter: our unicycle cmd_vel (V m/s, w rad/s) -> the bebop_autonomy driver's normalized bebop/cmd_vel,
# and the driver's bebop/odom -> our odom (the velocity readings ekf_localization predicts with). Every key is
# optional; the value shown is the default. See docs/real_drone.md for calibrating them.

# ---- Command scaling: linear.x = V / (speed_per_tilt_mps_per_deg * max_tilt_deg), angular.z = w / max rotation
# speed, each clamped to [-1, 1] (the saturation is logged).
# The driver's ~PilotingSettingsMaxTiltCurrent (deg, in (0, 45]): the pitch at linear.x = 1. Must equal what the
# driver sets on the drone.
max_tilt_deg: 10.0
# Steady forward speed per degree of held pitch (m/s per deg, > 0). NEEDS CALIBRATING on the real drone (hold
# linear.x = c, read the steady speed v on bebop/odom: v / (c * max_tilt_deg)). Too high a value makes the drone
# fly slower than commanded (the safe side); too low, faster.
speed_per_tilt_mps_per_deg: 0.4
# The driver's ~SpeedSettingsMaxRotationSpeedCurrent (deg/s, in (0, 900]): the yaw rate at angular.z = 1. Must
# equal what the driver sets on the drone.
max_rotation_speed_deg_s: 100.0

# ---- Command stream and safety.
# Rate of bebop/cmd_vel (Hz, > 0). Above 5 Hz: the driver zeroes a command older than its cmd_vel_timeout (0.2 s).
command_rate_hz: 20.0
# A cmd_vel older than this (s of wall time, > 0), none yet, or one with a NaN/inf field is replaced by the zero
# command: the Bebop hovers in place on its own (its firmware holds position and altitude).
cmd_vel_timeout_s: 0.5
# true: send bebop/takeoff once the driver subscribes to it (within takeoff_wait_s of the start, else never).
auto_takeoff: false
takeoff_wait_s: 10.0
# true: on Ctrl-C (SIGINT/SIGTERM) send the zero command, then bebop/land, then exit. false: only the zero command.
land_on_shutdown: true
# Send bebop/land once when the driver's battery report (bebop/states/common/CommonState/BatteryStateChanged) is at
# or below this (%, in [0, 100]; 0: only when empty). Logged as an ERROR naming the percentage.
land_battery_percent: 20.0
# An operator's teleop/cmd_vel (the same units as cmd_vel: m/s, rad/s) younger than this (s of wall time, > 0) is
# sent instead of cmd_vel; once it falls silent that long, cmd_vel again. Start teleop_twist_keyboard remapped:
# cmd_vel:=teleop/cmd_vel.
teleop_timeout_s: 0.5
# true: send bebop/land when mission/status turns from a flight (planning .. holding) to SUCCEEDED or ABORTED.
land_at_mission_end: false
# Period of the INFO line with the cmd_vel count, the saturated fraction, rejected commands, timeouts and the
# odometry counts (s of wall time, > 0).
stats_period_s: 30.0

# ---- Odometry (bebop/odom -> odom).
# Frame of the driver's twist.linear: body (bebop_autonomy: rotated into base_link) or odom (rotated here by the
# pose's yaw).
odom_twist_frame: body
# pose_difference (bebop_autonomy leaves twist.angular zero: w = wrapped yaw difference of consecutive messages /
# their stamp difference) or twist (use twist.angular.z).
yaw_rate_source: pose_difference
# Messages further apart than this (s, > 0) are not differenced: the next one starts afresh.
max_odom_gap_s: 1.0
# frame_id and child_frame_id of our odom (REP-105).
odom_frame: odom
base_frame: base_link
# Publish tf odom_frame -> base_frame from each odom message, at its stamp (REP-105: the odometry source's tf), so
# start the driver with its own publish_odom_tf false.
publish_odom_tf: true
# /diagnostics (once a second): cmd_vel below min_cmd_vel_rate_hz (Hz, > 0; the controller sends 20 Hz) and the
# driver's bebop/odom below min_bebop_odom_rate_hz (Hz, > 0; about 5 Hz) are WARN, none for 5 s ERROR; bebop/cmd_vel
# below half command_rate_hz is WARN.
min_cmd_vel_rate_hz: 5.0
min_bebop_odom_rate_hz: 2.0
