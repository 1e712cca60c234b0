# diagnostic_aggregator's aggregator_node (started by launch/include/navigation.launch, arg diagnostics_aggregator):
# groups every node's /diagnostics by job on /diagnostics_agg, for rqt_robot_monitor and rosdiagnostic. A group's
# level is its worst status; a status not heard from for 5 s (the analyzers' default timeout) is STALE. Status
# names are "<node>: <task>" (with the node's namespace in front), so each group matches by node name; the rest
# (mission_visualizer, waypoint_follower) goes to the aggregator's own Other group.
pub_rate: 1.0  # /diagnostics_agg per second
base_path: ''
analyzers:
  localization:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Localization
    contains: ['aruco_detector:', 'ekf_localization:']
  planning:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Planning
    contains: ['roadmap_builder:', 'mdp_planner:']
  flight:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Flight
    contains: ['switching_controller:', 'cmd_vel_watchdog:', 'mission_executive:']
  drone:
    type: diagnostic_aggregator/GenericAnalyzer
    path: Drone
    contains: ['unicycle_sim:', 'bebop_adapter:']
