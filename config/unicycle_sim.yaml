# unicycle_sim: kinematic stand-in for the Parrot Bebop2 (paper eq. 3-4). Every key is optional; the value
# shown is the default.

# Start pose in map_frame (m, m, rad).
initial_x: 0.0
initial_y: 0.0
initial_theta: 0.0
# Start at a roadmap state instead: start_state >= 0 takes (x, y) from that state of roadmap_file (a roadmap YAML,
# required then); initial_theta stays. -1: initial_x, initial_y.
start_state: -1
roadmap_file: ""

# Integration rate of eq. 3 (Hz, > 0). With use_sim_time the simulator also publishes /clock at this rate.
sim_rate_hz: 100.0
# Rate of the noisy velocity readings on odom (Hz, > 0): the Bebop's optical flow arrives at 4 Hz.
odom_rate_hz: 4.0
# Rate of ground_truth/odom and the map -> ground_truth_frame tf (Hz, > 0).
ground_truth_rate_hz: 50.0
# Sim time runs this many times faster than wall time (> 0; only with use_sim_time, else ignored).
real_time_factor: 1.0

# Motion noise, eq. 4: std(n_v) = eta_v |V| + sigma_v, std(n_w) = eta_w |w| + sigma_w (unitless, m/s, rad/s; >= 0).
eta_v: 0.1
eta_w: 0.1
sigma_v: 0.01
sigma_w: 0.01
# per_step: eq. 3, a fresh sample every integration step (default); per_rollout: one sample for the whole run, as
# a constant velocity bias (Algorithm 1).
noise_mode: per_step
# Noise added to each velocity reading on odom, on top of the motion noise (m/s, rad/s; >= 0).
reading_noise_linear_mps: 0.02
reading_noise_angular_radps: 0.02
# A cmd_vel older than this is replaced by zero velocity (s, > 0).
cmd_vel_timeout_s: 0.5
# Seed of the motion and reading noise (integer): the same seed flies the same noise.
seed: 1

# REP-105 frames.
map_frame: map
odom_frame: odom
base_frame: base_link
# tf child frame of the ground truth (kept apart from base_link, which belongs to the localizer).
ground_truth_frame: base_link_ground_truth
publish_ground_truth_tf: true
# Publish tf odom_frame -> base_frame from each odom message, at its stamp (REP-105: the odometry source's tf; the
# EKF publishes map -> odom on top of it).
publish_odom_tf: true
# The camera's mount: frames are rendered (ideal observations sampled) from the camera at the planar transform base_frame ->
# camera_mount_frame (a level camera_link, x along the optical axis), read from tf once at start; the node waits up
# to camera_mount_timeout_s (s of wall time, > 0) for it, then refuses to start naming both frames. Empty
# camera_mount_frame: the camera at base_frame. navigation.launch sets camera_link (its static transform, args
# camera_x, camera_y, camera_yaw; docs/frames.md).
camera_mount_frame: ""
camera_mount_timeout_s: 10.0

# Loop report: every this many seconds of wall time the simulator logs how fast sim time really ran against wall
# time (and the camera's frame count); it warns when below 90% of real_time_factor (s, > 0).
report_period_s: 30.0

# ---- Front camera (the Bebop2's, looking along the heading). Off unless marker_map_file is set.
# ArUco marker map (MarkerMap YAML, e.g. $(find uav_mdp_nav)/maps/paper_room_markers.yaml). Empty: no camera.
marker_map_file: ""
# map_server YAML of the room; its walls hide markers from the camera (exact grid ray cast). Empty: nothing hides.
# With a map the simulator also publishes ground_truth/collision (std_msgs/Bool, latched): true once the disc of
# footprint_radius_m (m, > 0) touches an occupied, unknown or out-of-map cell (FCL, exact); the drone then crashes:
# it stops dead and ignores cmd_vel. Needs no camera. Fault injection for tests: publish std_msgs/Float64 on
# sim/camera_blackout = seconds from now during which no marker is seen (grey frames / empty observations), or on
# sim/camera_stop = seconds from now during which no frame is published at all (a dead camera).
map_file: ""
footprint_radius_m: 0.25
# true: a step that would push the footprint into an obstacle is held at its last free pose instead (the drone
# still turns in place; no crash, no collision message): a guarded drone against an obstacle the planner was not
# told of (mission.launch world_map_file:=...), the hop into it missed and re-planned round.
obstacles_hold_back: false
# /diagnostics (once a second of sim time): cmd_vel below this rate (Hz, > 0; the controller sends 20 Hz) is WARN,
# none for 5 s ERROR; odom and the camera below half their rates are WARN, none for 5 s ERROR.
min_cmd_vel_rate_hz: 5.0
# Frame rate in sim time (Hz, > 0). Frames are rendered on their own thread; one still pending when the next is due
# is dropped (and counted in the loop report), the integration loop never waits for it.
camera_rate_hz: 30.0
# true: publish camera/image_raw (mono8) + camera/camera_info, for aruco_detector. Rendering is skipped while nobody
# subscribes.
publish_images: true
# true (with publish_images false): publish markers/observations directly, sampled from eq. 5-6 with the eq. 6 noise
# below, for fast runs without rendering and detection. Exactly one of the two must be true.
publish_ideal_observations: false
# frame_id of the image, camera_info and observations: the camera at its mount (camera_mount_frame above; at the
# drone's (x, y) when empty) and camera_height_m, looking along its yaw (range and bearing are horizontal).
camera_frame: camera
# Image size (px, > 0). 640x480 as in the paper; the Bebop2 driver's default stream is 856x480.
image_width_px: 640
image_height_px: 480
# Pinhole intrinsics (px): focal lengths > 0 (530 px is about 62 degrees horizontal at 640 px), principal point
# inside the image. camera_info carries them as K and P; distortion is zero.
fx_px: 530.0
fy_px: 530.0
cx_px: 319.5
cy_px: 239.5
# Camera height above the floor (m); markers without a z in the marker map hang at this height.
camera_height_m: 1.0
# Gaussian blur of each frame (px, >= 0; 0 = none) and additive grey-level noise std (grey levels, >= 0).
blur_sigma_px: 0.5
pixel_noise_std: 2.0
# Markers seen more obliquely than this off their normal are not drawn (rad, about 80 degrees).
max_incidence_rad: 1.396
# Background grey levels of the rendered room above and below the horizon ([0, 255]).
wall_grey: 140
floor_grey: 100
# The line of sight to a marker is tested to a point this far in front of it, so its own wall does not hide it
# (m, >= 0).
occlusion_margin_m: 0.1
# Ideal observations only (publish_ideal_observations): markers farther than this are not observed (m, > 0), and
# the eq. 6 noise they are sampled with: the detector's model, R included correlated_frames (see
# config/aruco_detector.yaml for the meaning of each).
max_range_m: 4.0
eta_range_per_m2: 0.0052
eta_range_per_m: 0.0
eta_range_per_rad: 0.019
sigma_range_m: 0.002
eta_bearing_per_m: 0.0
eta_bearing_per_rad: 0.0003
sigma_bearing_rad: 0.0005
correlated_frames: 3.0
