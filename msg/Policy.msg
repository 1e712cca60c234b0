# A policy over the roadmap's states (mdp_planner, latched on /policy): where to go next from every state.
Header header            # frame_id: the roadmap's frame
string algorithm         # astar | mdp_r1 | mdp_r2
int32 start_state        # the start of the request this policy answered
int32 goal_state
int32[] states           # every roadmap state id
int32[] next_states      # the next state for each, -1 where there is none (the goal; no way to the goal)
float64[] values         # per state: V(s) for mdp_r1 / mdp_r2; least nominal time to the goal (s) for astar
