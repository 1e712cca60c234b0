# waypoint_follower for launch/localization.launch: a loop through paper_room (maps/paper_room.yaml) flown on the EKF
# belief, from the start (0, 0, 0). Each target's heading faces the next leg, so the DFL legs are nearly straight:
# north through the middle gap of the central wall (x in [1.2, 2.3]), east below the cabinet, south through the
# east passage (x in [3.0, 4.9]), west between the table (y <= 1.1) and the wall (y >= 2.5), home.
# (x m, y m, theta rad in map.)
waypoints:
  - [1.5, 0.0, 1.57]
  - [1.75, 4.2, 0.0]
  - [3.9, 4.2, -1.57]
  - [3.9, 1.8, 3.14]
  - [0.0, 1.8, -1.57]
  - [0.0, 0.0, 0.0]
# Time in ARRIVED before the next waypoint is sent (s, > 0).
settle_time_s: 0.5
# A waypoint not reached within this is recorded as a timeout and the next one is sent (s, > 0).
waypoint_timeout_s: 90.0
world_frame: map
