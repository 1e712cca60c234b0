# mdp_planner: Monte Carlo transitions (Algorithm 1) over the latest /roadmap, then A* / MDP-R1 / MDP-R2 on request.
# Every key is optional but map_file or map_topic; the value shown is the default.

# map_server-format YAML of the map the roadmap lives in: the same file roadmap_builder loads. The transition cache
# key hashes its bytes and the decoded cells; the distance field is built from its cells.
# map_file: $(find uav_mdp_nav)/maps/paper_room.yaml   (set by the launch file)
# Without map_file: the nav_msgs/OccupancyGrid topic of the roadmap's map (a map_server, a SLAM node; e.g. map),
# waited for ("waiting for the map on /map" at once and every 5 s); the cache key then hashes its cells alone.
# "" = none: map_file is required.
map_topic: ""

# Radius of the drone's disc footprint (m). 0 = the footprint_radius_m the roadmap message was checked with.
footprint_radius_m: 0.0

# --- transition cache: one JSON file per (map bytes, roadmap, every estimator parameter) key
use_cache: true               # false: estimate every time, neither read nor write the cache
cache_dir: ""                 # "" = $ROS_HOME/uav_mdp_nav/transition_cache (~/.ros/... when ROS_HOME is unset
                              #      under roslaunch; ~/.cache/uav_mdp_nav/transition_cache without ROS_HOME)

# A transitions file to plan with instead of estimating: its hop estimates and phase risks (plan --write-transitions,
# or the posteriors learn_from_bags --out writes from flown missions). A roadmap other than the file's (states more
# than 1 mm apart, other edges) or a hop without an estimate is refused, naming the file. "" = estimate.
transitions_file: ""

# --- the camera's mount (belief_model ekf): the rollouts observe from the camera at the planar transform
# base_frame -> camera_mount_frame, read from tf once at start, as ekf_localization does (docs/frames.md). It enters
# the cache key when not zero. Empty camera_mount_frame: the camera at base_frame. navigation.launch sets
# camera_link (its static transform, args camera_x, camera_y, camera_yaw).
base_frame: base_link
camera_mount_frame: ""
camera_mount_timeout_s: 10.0  # wall time to wait for that transform (s, > 0); then the node refuses to start

# --- Algorithm 1
samples: 200                  # rollouts per directed hop (m of Algorithm 1; the maximum in adaptive mode), >= 1
margin_m: 0.2                 # r of Algorithm 1 (m): a rollout ending >= r from s' failed, > 0
seed: 1                       # base seed (>= 0): same seed, map, roadmap and parameters => the same estimate
threads: 0                    # worker threads, 0 = every core; the estimate does not depend on it
simd_lanes: true              # true: the gauss_markov and exact rollouts on the distance field fly in SIMD lanes;
                              # false: the scalar path (the two agree in distribution, not rollout by rollout)
dt_s: 0.05                    # control and integration step of the rollouts (s), > 0
time_limit_factor: 2.0        # a rollout may fly this many times the hop's noise-free time, >= 1 (with
                              # hop_timeout_rule time_limit_factor: Algorithm 1's rule, the paper preset's)
hop_timeout_rule: supervisor  # supervisor: a hop rollout flies until the follower's hop timeout, max(min_hop_timeout_s,
                              # hop_time_factor x nominal); not arrived is a timeout, arrived beyond r a miss
                              # re-attached as the supervisor attaches; time_limit_factor: Algorithm 1's rule
estimate_phases: true         # also estimate the turn in place at each state and the final alignment (PhaseRisks)
phase_turn_bins: 6            # bins of |turn| in [0, pi] of those tables (6: 30 degrees each), >= 1
phase_samples: 0              # rollouts per (state, bin) cell; 0: samples
adaptive: false               # true: sample a hop in batches until its 95% Wilson interval is narrower than ...
adaptive_ci_width: 0.05       # ... this width (0, 1)
adaptive_batch: 25            # ... drawing this many rollouts per batch, >= 1

# --- estimation-error model: the controller in a rollout acts on true pose + e(t), e a Gauss-Markov (OU)
# process per axis, as the real controller acts on the EKF's belief (docs/planning_notes.md). 0 stds = off.
belief_position_std_m: 0.05   # stationary std of the x and y error (m), >= 0; the EKF's RMSE is ~0.036 m
belief_heading_std_rad: 0.02  # stationary std of the heading error (rad), >= 0; the EKF's RMSE is ~0.008 rad
belief_correlation_time_s: 1.0  # correlation time of the error (s), > 0

# --- what the controller acts on in a rollout (docs/planning_notes.md, "The EKF in the rollouts"):
#   gauss_markov: true pose + the error above;  exact: the true pose (the belief_* keys are ignored);
#   ekf: the EKF's belief, fed by the 4 Hz velocity readings and ideal marker observations (eq. 5-6) of the
#        markers of marker_map_file, walls hiding them; about 8x slower than gauss_markov per rollout.
# ekf with ekf_hop_start measured is the calibrated default of plan, evaluate and the launch files
# (docs/calibration.md); the paper's method is exact (plan/evaluate --paper).
belief_model: ekf
# Marker map YAML (MarkerMap format), required with belief_model ekf (the node refuses to start without it; the
# launch files pass maps/<map>_markers.yaml); its content enters the cache key.
# marker_map_file: $(find uav_mdp_nav)/maps/paper_room_markers.yaml
# The keys below are read only with belief_model ekf; defaults = the shipped localization chain.
ekf_walls_hide_markers: true      # the map's walls hide markers (exact grid ray cast)
ekf_camera_rate_hz: 15.0          # ideal observations per second (localization.launch's camera rate), Hz, > 0
ekf_odometry_rate_hz: 4.0         # velocity readings per second (the Bebop's optical flow), Hz, > 0
ekf_reading_noise_linear_mps: 0.02    # noise of each reading on top of the motion noise (m/s), >= 0
ekf_reading_noise_angular_radps: 0.02 # the same for w (rad/s), >= 0
ekf_initial_position_std_m: 0.02  # belief x, y error at the start of a hop ~ N(0, this^2), the filter's std too (m), > 0
ekf_initial_heading_std_rad: 0.015  # the same for the heading (rad), > 0
ekf_warmup_s: 0.0                 # hover this long at s, observing, before each hop (s), >= 0; 0 = start at once
ekf_start_offset_position_std_m: 0.0   # true x, y offset from s at the start of a hop ~ N(0, this^2): the previous
                                       # hop's arrival error (m), >= 0; 0 = the truth starts exactly at s
ekf_start_offset_heading_std_rad: 0.0  # the same for the true heading (rad), >= 0
ekf_hop_start: measured           # fixed: the four hop-start stds above as given; measured: a seeded pilot pass of
                                  # EKF rollouts measures them at the hops' own arrivals (truth offset from s', belief
                                  # error), iterated to a fixed point, and the estimate uses those (logged)
ekf_hop_start_pilot_hops: 100     # measured: hops in the pilot (an evenly spaced subset), > 0
ekf_hop_start_pilot_rollouts: 50  # measured: rollouts per pilot hop per round, > 0
ekf_hop_start_pilot_rounds: 3     # measured: at most this many rounds ...
ekf_hop_start_pilot_relative_tolerance: 0.1  # ... or until no measured std changes by more than this fraction, >= 0
ekf_hop_start_pilot_min_position_std_m: 0.002  # floor of the measured position stds (m), > 0
ekf_hop_start_pilot_min_heading_std_rad: 0.001  # floor of the measured heading stds (rad), > 0
ekf_hop_start_pilot_min_state_arrivals: 50  # a state gets its own hop start from this many pilot arrivals, >= 1
ekf_heading_aimed_by_belief: false  # the turn before a hop ends when the belief faces s' (the measured hop start sets it)
ekf_belief_anchored_start: false  # the belief starts at s plus the start offset, the truth at the belief minus its error (the measured hop start sets it)
ekf_max_range_m: 4.0              # markers farther away are not observed (m), > 0
ekf_half_fov_rad: 0.5431895762878278  # half the horizontal field of view (rad): atan2(320, 530), 640 px, f = 530 px
ekf_max_incidence_rad: 1.396      # markers seen more obliquely are not observed (rad), (0, pi/2]
ekf_occlusion_margin_m: 0.1       # the line of sight is tested to this far in front of a marker (m), >= 0
# The filter's Q, gate and time keeping are the EKF node's: its keys under ekf/ (the launch files load
# config/ekf_localization.yaml there; unset: eq. 4's noise plus the readings' own, sigma 0.0141). eq. 6's observation
# noise is the detector's: its keys under detector/ (config/aruco_detector.yaml). Both enter the cache key.

# --- motion noise of eq. 4 in the rollouts: std = eta * |u| + sigma
eta_v: 0.1                    # proportional part for V (unitless), >= 0
eta_w: 0.1                    # proportional part for w (unitless), >= 0
sigma_v: 0.01                 # base std of n_v (m/s), >= 0
sigma_w: 0.01                 # base std of n_w (rad/s), >= 0
noise_mode: per_step          # per_step (eq. 3: a draw every step) | per_rollout (Algorithm 1: one per rollout)

# --- the switching controller the rollouts fly: the switching_controller's keys under controller/ (the launch files
# load config/switching_controller.yaml there, so the rollouts fly the flown gains and limits; they enter the cache
# key). Its max_linear_speed_mps is also A*'s heuristic speed.

# --- the MDP
time_half_life_s: 240.0       # R2's time half-life, s (> 0): R2 maximises E[success * 2^(-T / this)], so a route
                              # this much slower must be twice as likely to arrive. Never refuses a reachable goal
                              # (docs/mdp.md, "Choosing the half-life")
price_turns: true             # A* and the MDPs time the turn in place at every state (with the controller above)
                              # and price its risk by its size (a state remembers the hop it arrived by): R2 trades
                              # it, R1 breaks ties with it (safest, then fastest), A* minimises hop + turn time.
                              # false: the hops' times alone, the paper's T of eq. 11
