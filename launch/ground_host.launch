<!-- The ground station's host of a two-host flight (docs/two_hosts.md): the ground side of
     launch/include/navigation.launch (roadmap builder, planner, mission_executive with its heartbeat, diagnostics
     aggregator), optionally a mission client and rviz. The drone's host runs launch/drone_host.launch against the
     same master (here or there); each host pins ROS_IP to its address on the drone's network.
       ROS_IP=10.0.0.1 ROS_MASTER_URI=http://10.0.0.1:11311 roslaunch uav_mdp_nav ground_host.launch goal:=6 -->
<launch>
  <arg name="map" default="paper_room" doc="map name: maps/NAME.yaml with NAME_markers.yaml and NAME_roadmap.yaml"/>
  <arg name="goal" default="-1" doc="goal state for the mission client; -1 = no client, wait for goals"/>
  <arg name="goal_theta" default="0.0" doc="final heading at the goal (rad); 'nan' keeps the last hop's"/>
  <arg name="algorithm" default="mdp_r1" doc="astar | mdp_r1 | mdp_r2"/>
  <arg name="seed" default="1" doc="the planner's estimation seed"/>
  <arg name="samples" default="300" doc="rollouts per directed hop of the first estimate (then cached)"/>
  <arg name="use_cache" default="true"/>
  <arg name="cache_dir" default=""/>
  <arg name="transitions_file" default=""/>
  <arg name="collision_topic" default="ground_truth/collision" doc="'' on a real drone"/>
  <arg name="rviz" default="false" doc="rviz with the mission view"/>
  <arg name="summary_file" default="" doc="the client also writes its summary line here"/>
  <arg name="result_timeout_s" default="900.0" doc="the client gives up after this much wall time"/>

  <arg name="map_file" value="$(find uav_mdp_nav)/maps/$(arg map).yaml"/>
  <arg name="marker_map_file" value="$(find uav_mdp_nav)/maps/$(arg map)_markers.yaml"/>
  <arg name="roadmap_file" default="$(find uav_mdp_nav)/maps/$(arg map)_roadmap.yaml" doc="override the map's roadmap"/>

  <!-- The nodes' parameter files (docs/launch.md): config_dir for the whole set, or one file each. -->
  <arg name="config_dir" default="$(find uav_mdp_nav)/config" doc="where the files below are found by default"/>
  <arg name="aruco_detector_config" default="$(arg config_dir)/aruco_detector.yaml"/>
  <arg name="ekf_localization_config" default="$(arg config_dir)/ekf_localization.yaml"/>
  <arg name="roadmap_builder_config" default="$(arg config_dir)/roadmap_builder.yaml"/>
  <arg name="mdp_planner_config" default="$(arg config_dir)/mdp_planner.yaml"/>
  <arg name="switching_controller_config" default="$(arg config_dir)/switching_controller.yaml"/>
  <arg name="cmd_vel_watchdog_config" default="$(arg config_dir)/cmd_vel_watchdog.yaml"/>
  <arg name="mission_executive_config" default="$(arg config_dir)/mission_executive.yaml"/>
  <arg name="diagnostics_aggregator_config" default="$(arg config_dir)/diagnostics_aggregator.yaml"/>
  <arg name="mission_visualizer_config" default="$(arg config_dir)/mission_visualizer.yaml"/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(find uav_mdp_nav)/launch/include/navigation.launch">
    <arg name="drone_side" value="false"/>
    <arg name="ground_side" value="true"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="marker_map_file" value="$(arg marker_map_file)"/>
    <arg name="roadmap_file" value="$(arg roadmap_file)"/>
    <arg name="algorithm" value="$(arg algorithm)"/>
    <arg name="samples" value="$(arg samples)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="use_cache" value="$(arg use_cache)"/>
    <arg name="cache_dir" value="$(arg cache_dir)"/>
    <arg name="transitions_file" value="$(arg transitions_file)"/>
    <arg name="collision_topic" value="$(arg collision_topic)"/>
    <arg name="aruco_detector_config" value="$(arg aruco_detector_config)"/>
    <arg name="ekf_localization_config" value="$(arg ekf_localization_config)"/>
    <arg name="roadmap_builder_config" value="$(arg roadmap_builder_config)"/>
    <arg name="mdp_planner_config" value="$(arg mdp_planner_config)"/>
    <arg name="switching_controller_config" value="$(arg switching_controller_config)"/>
    <arg name="cmd_vel_watchdog_config" value="$(arg cmd_vel_watchdog_config)"/>
    <arg name="mission_executive_config" value="$(arg mission_executive_config)"/>
    <arg name="diagnostics_aggregator_config" value="$(arg diagnostics_aggregator_config)"/>
  </include>

  <node if="$(eval int(arg('goal')) >= 0)" pkg="uav_mdp_nav" type="mission_client.py" name="mission_client"
        output="screen" required="true">
    <param name="goal_state" value="$(arg goal)"/>
    <param name="goal_heading_rad" value="$(arg goal_theta)" type="double"/>
    <param name="algorithm" value="$(arg algorithm)"/>
    <param name="summary_file" value="$(arg summary_file)"/>
    <param name="result_timeout_s" value="$(arg result_timeout_s)"/>
  </node>

  <include if="$(arg rviz)" file="$(find uav_mdp_nav)/launch/include/visualization.launch">
    <arg name="marker_map_file" value="$(arg marker_map_file)"/>
    <arg name="mission_visualizer_config" value="$(arg mission_visualizer_config)"/>
  </include>
</launch>
