# cmd_vel_watchdog: passes the controller's cmd_vel_in to cmd_vel only while mission_executive's heartbeat is fresh
# (docs/two_hosts.md). Every key is optional; the value shown is the default.

# A heartbeat that arrived longer ago than this (s, > 0; by this node's clock) holds the drone: zero cmd_vel until
# the next heartbeat. The executive sends heartbeat_rate_hz (10 Hz): five heartbeats fit in the default.
heartbeat_timeout_s: 0.5
# Rate of the zero cmd_vel while the drone is held (Hz, > 0).
stop_rate_hz: 20.0
# /diagnostics (once a second of the node's time): the heartbeat below this rate (Hz, > 0) is WARN, none for 5 s
# ERROR; the link is WARN before the first heartbeat and ERROR while the drone is held after one.
min_heartbeat_rate_hz: 2.0
