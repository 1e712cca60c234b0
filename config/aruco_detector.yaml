# aruco_detector: ArUco markers (OpenCV cv::aruco) in camera/image_raw -> range/bearing/incidence observations with
# the covariance of eq. 6 on markers/observations. Every key is optional except marker_map_file; the value shown is
# the default. The intrinsics come from camera/camera_info, not from here.

# ArUco marker map (MarkerMap YAML: dictionary and marker poses). Required: the node refuses to start without it.
# Ids it does not contain are reported once each and dropped.
marker_map_file: ""
# Camera height above the floor (m): markers without a z in the map hang at this height.
camera_height_m: 1.0
# /diagnostics: the rate of camera/image_raw is WARN below this (Hz, > 0; the simulator renders 10-30 Hz, the Bebop
# streams 30 Hz) and ERROR with no image for 5 s of the node's time (sim time in simulation).
min_camera_rate_hz: 5.0
# Markers estimated farther than this are dropped (m, > 0): the range error grows with range squared beyond it
# (docs/localization_notes.md).
max_range_m: 4.0
# Adaptive-threshold window sizes (px, odd, 3 <= min <= max, step > 0): fewer windows is faster; 5/25/10 find markers
# from about 12 px to 200 px side.
threshold_window_min_px: 5
threshold_window_max_px: 25
threshold_window_step_px: 10
# Sub-pixel corner refinement (needed for cm-level range beyond about 2 m) and its half-window (px, >= 1; small, so
# it cannot reach the inner corners of distant markers).
subpixel_corners: true
corner_refinement_window_px: 3

# Covariance R of eq. 6 attached to each observation, fitted to the rendered camera + detector (localization_eval
# --detector-error, docs/localization_notes.md): std_range = eta_range_per_m2 * range^2 + eta_range_per_m * range +
# eta_range_per_rad * |incidence| + sigma_range_m, std_bearing = eta_bearing_per_m * range + eta_bearing_per_rad *
# |incidence| + sigma_bearing_rad (all >= 0, the sigmas > 0), then R multiplied by correlated_frames (>= 1): the
# detector's error stays from frame to frame while the same marker is in view, so that many consecutive frames carry
# one frame's information. The same R drives the ideal-observation sampler (rollouts, evaluate, sim camera).
eta_range_per_m2: 0.0052    # 1/m (m per m^2 of range)
eta_range_per_m: 0.0        # unitless (m per m of range)
eta_range_per_rad: 0.019    # m per rad of incidence
sigma_range_m: 0.002        # m
eta_bearing_per_m: 0.0      # rad per m of range
eta_bearing_per_rad: 0.0003 # unitless (rad per rad of incidence)
sigma_bearing_rad: 0.0005   # rad
correlated_frames: 3.0      # frames

# Period of the INFO line with the per-frame processing time (median, p99) (s of wall time, > 0).
stats_period_s: 30.0
