<!-- The drone's host of a two-host flight (docs/two_hosts.md): unicycle_sim (the drone; on a real drone its driver)
     and the drone side of launch/include/navigation.launch (detector, EKF, switching_controller, cmd_vel_watchdog).
     The ground station runs launch/ground_host.launch against the same master; each host pins ROS_IP to its
     address on the drone's network and points ROS_MASTER_URI at the master.
       ROS_IP=10.0.0.2 ROS_MASTER_URI=http://10.0.0.1:11311 roslaunch uav_mdp_nav drone_host.launch start:=0 -->
<launch>
  <arg name="map" default="paper_room" doc="map name: maps/NAME.yaml with NAME_markers.yaml and NAME_roadmap.yaml"/>
  <arg name="start" default="0" doc="roadmap state the drone (and the EKF) start at"/>
  <arg name="start_theta" default="0.0" doc="start heading (rad)"/>
  <arg name="seed" default="1" doc="motion and pixel noise seed"/>
  <arg name="real_time_factor" default="1.0" doc="sim time speed-up"/>
  <arg name="ideal_observations" default="false" doc="true: eq. 5-6 observations instead of camera + detector"/>
  <arg name="camera_rate_hz" default="15.0" doc="camera frames per second of sim time"/>

  <arg name="map_file" value="$(find uav_mdp_nav)/maps/$(arg map).yaml"/>
  <arg name="marker_map_file" value="$(find uav_mdp_nav)/maps/$(arg map)_markers.yaml"/>
  <arg name="roadmap_file" default="$(find uav_mdp_nav)/maps/$(arg map)_roadmap.yaml" doc="override the map's roadmap"/>

  <!-- The nodes' parameter files (docs/launch.md): config_dir for the whole set, or one file each. -->
  <arg name="config_dir" default="$(find uav_mdp_nav)/config" doc="where the files below are found by default"/>
  <arg name="unicycle_sim_config" default="$(arg config_dir)/unicycle_sim.yaml"/>
  <arg name="aruco_detector_config" default="$(arg config_dir)/aruco_detector.yaml"/>
  <arg name="ekf_localization_config" default="$(arg config_dir)/ekf_localization.yaml"/>
  <arg name="roadmap_builder_config" default="$(arg config_dir)/roadmap_builder.yaml"/>
  <arg name="mdp_planner_config" default="$(arg config_dir)/mdp_planner.yaml"/>
  <arg name="switching_controller_config" default="$(arg config_dir)/switching_controller.yaml"/>
  <arg name="cmd_vel_watchdog_config" default="$(arg config_dir)/cmd_vel_watchdog.yaml"/>
  <arg name="mission_executive_config" default="$(arg config_dir)/mission_executive.yaml"/>
  <arg name="diagnostics_aggregator_config" default="$(arg config_dir)/diagnostics_aggregator.yaml"/>

  <!-- The simulator publishes /clock from this host: while the link is down the ground station's clock stops. -->
  <param name="/use_sim_time" value="true"/>

  <node pkg="uav_mdp_nav" type="unicycle_sim" name="unicycle_sim" output="screen">
    <rosparam command="load" file="$(arg unicycle_sim_config)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="start_state" value="$(arg start)"/>
    <param name="roadmap_file" value="$(arg roadmap_file)"/>
    <param name="initial_theta" value="$(arg start_theta)"/>
    <param name="marker_map_file" value="$(arg marker_map_file)"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="camera_rate_hz" value="$(arg camera_rate_hz)"/>
    <param name="publish_images" value="$(eval not arg('ideal_observations'))"/>
    <param name="publish_ideal_observations" value="$(arg ideal_observations)"/>
    <param name="camera_mount_frame" value="camera_link"/>
  </node>

  <include file="$(find uav_mdp_nav)/launch/include/navigation.launch">
    <arg name="drone_side" value="true"/>
    <arg name="ground_side" value="false"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="marker_map_file" value="$(arg marker_map_file)"/>
    <arg name="roadmap_file" value="$(arg roadmap_file)"/>
    <arg name="start" value="$(arg start)"/>
    <arg name="start_theta" value="$(arg start_theta)"/>
    <arg name="ideal_observations" value="$(arg ideal_observations)"/>
    <arg name="aruco_detector_config" value="$(arg aruco_detector_config)"/>
    <arg name="ekf_localization_config" value="$(arg ekf_localization_config)"/>
    <arg name="roadmap_builder_config" value="$(arg roadmap_builder_config)"/>
    <arg name="mdp_planner_config" value="$(arg mdp_planner_config)"/>
    <arg name="switching_controller_config" value="$(arg switching_controller_config)"/>
    <arg name="cmd_vel_watchdog_config" value="$(arg cmd_vel_watchdog_config)"/>
    <arg name="mission_executive_config" value="$(arg mission_executive_config)"/>
    <arg name="diagnostics_aggregator_config" value="$(arg diagnostics_aggregator_config)"/>
  </include>
</launch>
