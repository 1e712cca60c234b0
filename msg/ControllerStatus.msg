# Status of the switching controller (paper eq. 7), published at the control rate.
uint8 IDLE=0      # no target: zero velocity
uint8 DFL=1       # dynamic feedback linearization (position error >= switch_radius_m)
uint8 HEADING=2   # heading controller (position error < switch_radius_m)
uint8 ARRIVED=3   # within switch_radius_m and heading_tolerance_rad: zero velocity
uint8 STOPPED=4   # cannot act safely (no, stale or invalid pose; rejected target): zero velocity, see reason

Header header
uint8 mode
string mode_name
geometry_msgs/Pose2D target     # in header.frame_id
float64 position_error_m        # e_p of eq. 7 (NaN when unknown)
float64 heading_error_rad       # wrapped theta - target theta (NaN when unknown)
geometry_msgs/Twist command     # the command published on cmd_vel with this status
string reason                   # why the drone is stopped or idle; empty while flying
