# mission_executive: flies the planner's policy state by state through the switching controller, supervises
# localization and collisions. Every key is optional; the value shown is the default. Times are sim time unless
# they say wall time.

# Algorithm of a goal whose `algorithm` is empty (and of move_base / move_base_simple goals): astar | mdp_r1 | mdp_r2.
default_algorithm: mdp_r1
# Rate of the follow loop (belief + controller status in, targets out) and of feedback (Hz, > 0; sim time).
update_rate_hz: 10.0
# Rate of mission/status (Hz, > 0; wall time, so it is published before sim time starts too).
status_rate_hz: 5.0
# Rate of heartbeat (std_msgs/Header; Hz, > 0; sim time): cmd_vel_watchdog on the drone side holds the drone when
# none arrived within its heartbeat_timeout_s (0.5 s), so keep several heartbeats within that.
heartbeat_rate_hz: 10.0

# Before planning: wait this long (s of wall time, > 0) for the roadmap, a fresh certain belief and the controller
# (its status and its target/stop subscriptions), else NOT_READY naming what is missing.
startup_timeout_s: 120.0
# Retry the plan service while it answers "not ready" (the transition estimate runs) or is absent, every
# plan_retry_period_s, for at most plan_timeout_s (s of wall time, > 0), else NOT_READY.
plan_timeout_s: 600.0
plan_retry_period_s: 2.0

# Localization supervision. A belief older than belief_timeout_s (by receipt, s > 0) or with a position std
# (sqrt of the larger eigenvalue of its x-y covariance) above max_position_std_m (m, > 0) stops the drone: phase
# HOLDING. Fresh and certain again within localization_recovery_timeout_s (s, > 0): the mission goes on from the
# nearest state (counted as a re-attachment); otherwise LOST_LOCALIZATION — also while still waiting for the
# respawned localizer to connect or for its reset to be confirmed. 0.5 m: a 10 s marker blackout in
# flight grows the EKF's std to about 0.2-0.3 m, and a drone held still where no marker is in view cannot recover
# (there is no search manoeuvre), so only a belief this uncertain stops the flight.
belief_timeout_s: 1.0
max_position_std_m: 0.5
# A belief that jumps farther than this between two messages (m, > 0) means the localizer restarted at its initial
# pose (a respawn faster than belief_timeout_s): HOLDING and a reset as after a stale belief.
max_belief_jump_m: 1.0
localization_recovery_timeout_s: 30.0
# After a *stale* or jumping belief (the localizer died and respawned at its initial pose), publish initialpose =
# the last good belief with reinit_position_std_m / reinit_heading_std_rad (m, rad, > 0) added to its variances
# (the drone was held still, but flew on for up to the controller's pose_timeout_s); go on once a belief within
# 3 reinit_position_std_m of it arrives (resent every 2 s until then).
reinitialize_localization: true
reinit_position_std_m: 0.2
reinit_heading_std_rad: 0.1

# A pose goal is taken to the nearest roadmap state within goal_snap_radius_m (m, > 0), else INVALID_GOAL.
goal_snap_radius_m: 1.0
# A pose goal flies to that state; when the requested position is farther than xy_goal_tolerance_m (m, > 0) from it
# and the footprint's straight segment there is free (map_file's map), a final approach follows: the phase APPROACH
# (turn to face the pose, fly to it, with a hop's timeout; the planner prices it like a hop), then the final
# alignment at the pose. It SUCCEEDS when the belief ends within xy_goal_tolerance_m of the request after an
# approach (without one: the state within it) and the belief's heading within yaw_goal_tolerance_rad (rad, > 0) of
# its yaw (a zero quaternion: no yaw to check); otherwise OUTSIDE_GOAL_TOLERANCE (actionlib ABORTED): a blocked or
# missed approach (not retried) leaves the drone at the state. The result's message and goal_distance_m /
# goal_yaw_error_rad say the distances either way, e.g. "arrived at state 8 (0.58 m from the requested pose); the
# belief is 0.57 m, ... (no approach: the approach from state 8 (0.58 m) is blocked: ...)". move_base's
# xy/yaw_goal_tolerance.
xy_goal_tolerance_m: 0.2
yaw_goal_tolerance_rad: 0.1
# At the goal, a settle window of this length (s, >= 0) opens at the first ARRIVED; SUCCESS when ARRIVED holds at its
# end: a marker correction just after arrival moves the belief and is flown out within the window, and a hover that
# drifts in and out of the controller's tolerance does not restart it (a window ending without ARRIVED reopens).
final_settle_s: 2.0
# With map_file (a map_server YAML; empty: no check), a pose goal where the footprint collides is INVALID_GOAL.
# The footprint radius is footprint_radius_m (m, >= 0; 0 = the roadmap message's).
map_file: ""
footprint_radius_m: 0.0
# Abort TIMEOUT when a flight takes longer than this (s, >= 0; 0 = no limit).
max_mission_time_s: 0.0
# A switching controller whose status (controller/status, from a controller connected to controller/target) is
# older than node_loss_timeout_s (s, > 0) is lost: the drone is stopped, HOLDING names it; once it is heard again
# (respawned) the flight re-attaches and the current target is sent again. Not back within node_loss_abort_s
# (s, > 0): NODE_LOST naming it.
node_loss_timeout_s: 1.0
node_loss_abort_s: 15.0
# Refuse (NO_PLAN, the message naming this option and both numbers) a plan whose predicted success is below this
# ([0, 1]; 0 = off: every plan flies). Explicit: R2 itself never refuses a reachable goal (docs/mdp.md).
min_success_probability: 0.0
# Live re-planning: a hop that fails in flight (missed, or held mid-hop) asks mdp_planner to re-solve from the state
# re-attached to, the flown hops planned with their posterior success (true/false; docs/mission_supervisor.md).
replan_on_failure: true
# The Monte Carlo estimate's worth in flown attempts: the Beta prior's equivalent sample size (> 0). With 5, two
# failures of a 0.93 hop plan it at 0.66, four at 0.52.
replan_prior_strength: 5.0
# std_msgs/Bool topic that reports a collision (true: abort COLLISION). The simulator publishes
# ground_truth/collision; nothing publishes it on a real drone. Empty: not subscribed.
collision_topic: ground_truth/collision
# std_msgs/String topic of the drone's flight phase (bebop_adapter's bebop/flight_phase; bebop_mission.launch sets
# it): a mission waits, within startup_timeout_s, until it says airborne before its first target. '' = no wait.
flight_phase_topic: ''
# Frame of beliefs, goals and targets.
map_frame: map
# A pose goal in another frame (odom, base_link, ...) is brought into map_frame through tf at its stamp (the latest
# transform when unstamped), waiting up to this long for it (s of sim time, >= 0); missing: INVALID_GOAL naming the
# frames.
goal_transform_timeout_s: 0.5
# /diagnostics (once a second of the node's time): belief below this rate (Hz, > 0; the EKF publishes 20 Hz) is WARN,
# none for 5 s ERROR; the mission's phase is OK but HOLDING and ABORTED, which are WARN.
min_belief_rate_hz: 5.0

# The policy follower (core PolicyFollower inside the MissionSupervisor, docs/mission_supervisor.md; these
# supervision keys and their values are the core defaults, the evaluate tool flies the same). The belief must be
# within attach_radius_m (m, > 0) of a state to start or re-attach. A hop's time is the plan's: its noise-free
# flight (policy_hop_time_s) plus the turn in place before it (policy_turn_time_s). A hop not done in
# hop_time_factor (>= 1) x that time has missed, and so has a turn in place not done in min_hop_timeout_s; neither
# before min_hop_timeout_s (s, > 0). 30 s: a first turn in place with no marker in view, then a correction, took
# 23 s in the rostests, and a hold's resumption restarts with such a turn; 15 s called those turns missed.
# A miss re-attaches to the nearest state; more than max_reattachments (>= 0) misses abort MISSED_HOPS.
attach_radius_m: 0.6
hop_time_factor: 3.0
min_hop_timeout_s: 30.0
max_reattachments: 5
