# unicycle_sim: kinematic stand-in for the Parrot Bebop2 (paper eq. 3-4). Every key is optional; the value
# shown is the default.

# Start pose in map_frame (m, m, rad).
initial_x: 0.0
initial_y: 0.0
initial_theta: 0.0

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
