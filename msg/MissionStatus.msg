# Where the mission executive is (published on mission/status at status_rate_hz).
uint8 IDLE=0          # no mission
uint8 PLANNING=1      # waiting for the roadmap / belief / controller, asking the planner
uint8 TURNING=2       # at the current state, turning in place to face the next (the Markov manoeuvre)
uint8 HOPPING=3       # flying from the current state to the next
uint8 FINAL_ALIGN=4   # at the goal state, turning to the goal heading
uint8 HOLDING=5       # the drone is stopped, waiting for fresh, certain localization
uint8 SUCCEEDED=6     # the last mission succeeded (until the next goal)
uint8 ABORTED=7       # the last mission failed (outcome and message say why)
uint8 CANCELED=8      # the last mission was cancelled or preempted
uint8 APPROACH=9      # a pose goal: at the goal state, turning to face the requested pose, then flying to it

Header header
uint8 phase
string phase_name
string algorithm                       # astar | mdp_r1 | mdp_r2 (empty when idle)
int32 goal_state                       # -1: none
geometry_msgs/Pose2D goal              # goal state's position and the final heading (NaN: keep the heading)
int32 current_state                    # -1: none
int32 next_state                       # -1: none
float64 predicted_success_probability  # of reaching the goal from current_state under the policy (NaN: unknown)
float64 estimated_time_left_s          # nominal time left along the policy (NaN: unknown)
uint32 reattachments
float64 elapsed_s                      # sim time since the goal was received
uint32 outcome                         # NavigateToStateResult code of the last mission (valid in SUCCEEDED/ABORTED/CANCELED)
string message                         # what is happening or why it ended
