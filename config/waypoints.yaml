# waypoint_follower: the foundation's main job flies these target poses in order (x m, y m, theta rad in map).
# The first leg is the paper's Fig. 3-4 case, q = (0, 0, 1.5) to (1, 4, 0).
waypoints:
  - [1.0, 4.0, 0.0]
  - [3.0, 4.0, -1.57]
  - [3.0, 1.0, 3.14]
  - [0.5, 0.5, 1.57]
# Time in ARRIVED before the next waypoint is sent (s, > 0).
settle_time_s: 0.5
# A waypoint not reached within this is recorded as a timeout and the next one is sent (s, > 0).
waypoint_timeout_s: 90.0
world_frame: map
