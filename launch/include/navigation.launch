<!-- The navigation stack without the drone: aruco_detector (unless ideal observations), ekf_localization
     (respawned if it dies), roadmap_builder, mdp_planner, switching_controller on the belief and mission_executive.
     Included by mission.launch (with unicycle_sim); a real-drone launch includes it with remaps to the driver's
     topics. Topics are relative: push it into a namespace or remap as needed. -->
<launch>
  <arg name="map" default="paper_room" doc="map name: maps/NAME.yaml, NAME_markers.yaml, NAME_roadmap.yaml"/>
  <arg name="map_file" default="$(find uav_mdp_nav)/maps/$(arg map).yaml"/>
  <arg name="marker_map_file" default="$(find uav_mdp_nav)/maps/$(arg map)_markers.yaml"/>
  <arg name="roadmap_file" default="$(find uav_mdp_nav)/maps/$(arg map)_roadmap.yaml"/>
  <arg name="start" default="-1" doc="roadmap state the EKF starts at (-1: its initial_x/y)"/>
  <arg name="start_theta" default="0.0" doc="the EKF's initial heading (rad)"/>
  <arg name="algorithm" default="mdp_r1" doc="the executive's default algorithm: astar | mdp_r1 | mdp_r2"/>
  <arg name="samples" default="300" doc="Monte Carlo rollouts per directed hop (cached on disk)"/>
  <arg name="seed" default="1" doc="the planner's estimation seed"/>
  <arg name="belief_model" default="ekf" doc="what the planner's rollouts act on: ekf (calibrated) | gauss_markov | exact"/>
  <arg name="belief_position_std_m" default="0.05" doc="belief_model gauss_markov: the error's position std (m)"/>
  <arg name="belief_correlation_time_s" default="1.0" doc="... and its correlation time (s)"/>
  <arg name="use_cache" default="true" doc="the planner's transition cache"/>
  <arg name="cache_dir" default="" doc="'' = $ROS_HOME/uav_mdp_nav/transition_cache"/>
  <arg name="ideal_observations" default="false" doc="true: no detector (the simulator publishes observations)"/>
  <arg name="prediction_source" default="odom" doc="the EKF's prediction: odom | cmd_vel"/>
  <arg name="collision_topic" default="ground_truth/collision" doc="'' on a real drone"/>
  <arg name="diagnostics_aggregator" default="true" doc="group every node's /diagnostics on /diagnostics_agg"/>
  <arg name="camera_x" default="0.0" doc="the camera's mount in base_link: forward offset (m; docs/frames.md)"/>
  <arg name="camera_y" default="0.0" doc="... left offset (m)"/>
  <arg name="camera_yaw" default="0.0" doc="... yaw of its optical axis from the heading (rad)"/>

  <!-- The camera's mount, base_link -> camera_link: the EKF, the planner's rollouts and the simulator read it. -->
  <node pkg="uav_mdp_nav" type="static_transform.py" name="camera_mount_tf"
        args="$(arg camera_x) $(arg camera_y) 0 $(arg camera_yaw) 0 0 base_link camera_link"/>

  <node unless="$(arg ideal_observations)" pkg="uav_mdp_nav" type="aruco_detector" name="aruco_detector"
        output="screen">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/aruco_detector.yaml"/>
    <param name="marker_map_file" value="$(arg marker_map_file)"/>
  </node>

  <!-- respawn: a respawned EKF starts at `start` again; the executive holds the drone and re-initialises it on
       initialpose with the last good belief. -->
  <node pkg="uav_mdp_nav" type="ekf_localization" name="ekf_localization" output="screen" respawn="true"
        respawn_delay="1">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/ekf_localization.yaml"/>
    <param name="marker_map_file" value="$(arg marker_map_file)"/>
    <param name="prediction_source" value="$(arg prediction_source)"/>
    <param name="start_state" value="$(arg start)"/>
    <param name="roadmap_file" value="$(arg roadmap_file)"/>
    <param name="initial_theta" value="$(arg start_theta)"/>
    <param name="camera_mount_frame" value="camera_link"/>
  </node>

  <node pkg="uav_mdp_nav" type="roadmap_builder" name="roadmap_builder" output="screen">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/roadmap_builder.yaml"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="roadmap_file" value="$(arg roadmap_file)"/>
  </node>

  <node pkg="uav_mdp_nav" type="mdp_planner" name="mdp_planner" output="screen">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/mdp_planner.yaml"/>
    <!-- The flown nodes' settings, from their own files: the rollouts fly this controller, EKF and detector. -->
    <rosparam command="load" file="$(find uav_mdp_nav)/config/switching_controller.yaml" ns="controller"/>
    <rosparam command="load" file="$(find uav_mdp_nav)/config/ekf_localization.yaml" ns="ekf"/>
    <rosparam command="load" file="$(find uav_mdp_nav)/config/aruco_detector.yaml" ns="detector"/>
    <param name="map_file" value="$(arg map_file)"/>
    <!-- The rollouts' EKF sees these markers (belief_model ekf, the calibrated default of mdp_planner.yaml). -->
    <param name="marker_map_file" value="$(arg marker_map_file)"/>
    <param name="camera_mount_frame" value="camera_link"/>
    <param name="belief_model" value="$(arg belief_model)"/>
    <param name="samples" value="$(arg samples)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="belief_position_std_m" value="$(arg belief_position_std_m)"/>
    <param name="belief_correlation_time_s" value="$(arg belief_correlation_time_s)"/>
    <param name="use_cache" value="$(arg use_cache)"/>
    <param name="cache_dir" value="$(arg cache_dir)"/>
  </node>

  <node pkg="uav_mdp_nav" type="switching_controller" name="switching_controller" output="screen">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/switching_controller.yaml"/>
    <param name="pose_topic" value="belief"/>
    <param name="pose_type" value="pose_with_covariance"/>
  </node>

  <node pkg="uav_mdp_nav" type="mission_executive" name="mission_executive" output="screen">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/mission_executive.yaml"/>
    <param name="default_algorithm" value="$(arg algorithm)"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="collision_topic" value="$(arg collision_topic)"/>
  </node>

  <node if="$(arg diagnostics_aggregator)" pkg="diagnostic_aggregator" type="aggregator_node"
        name="diagnostic_aggregator">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/diagnostics_aggregator.yaml"/>
  </node>
</launch>
