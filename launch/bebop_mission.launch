<!-- The mission on the real Parrot Bebop2, through the bebop_autonomy driver (not a Debian package: build it in a
     catkin workspace, docs/real_drone.md). Wall time throughout.
       driver (namespace bebop) -> bebop/odom, bebop/image_raw + bebop/camera_info (856x480)
       bebop_adapter: bebop/odom -> odom (V, w for the EKF); cmd_vel (V, w) -> bebop/cmd_vel normalized [-1, 1]
       navigation.launch (detector, EKF, roadmap, planner, controller, executive) with its camera topics remapped
         to the driver's; it publishes cmd_vel, which only the adapter reads.
     Start the driver yourself (namespace bebop, publish_odom_tf false, its max tilt and rotation speed equal to
     the adapter's) or with start_driver:=true. Ctrl-C: the adapter sends the zero command and bebop/land. -->
<launch>
  <!-- navigation.launch's arguments, passed through. -->
  <arg name="map" default="paper_room" doc="map name: maps/NAME.yaml with NAME_markers.yaml and NAME_roadmap.yaml"/>
  <arg name="map_file" default="$(find uav_mdp_nav)/maps/$(arg map).yaml" doc="map_server YAML of the room"/>
  <arg name="marker_map_file" default="$(find uav_mdp_nav)/maps/$(arg map)_markers.yaml"/>
  <arg name="roadmap_file" default="$(find uav_mdp_nav)/maps/$(arg map)_roadmap.yaml"/>
  <arg name="start" default="-1" doc="roadmap state the EKF starts at (-1: ekf_localization's initial_x/y)"/>
  <arg name="start_theta" default="0.0" doc="the EKF's initial heading (rad)"/>
  <arg name="algorithm" default="mdp_r1" doc="astar | mdp_r1 | mdp_r2"/>
  <!-- Goals come from rviz ("2D Nav Goal"), the navigate or the move_base action. The test swaps in a fixture. -->
  <arg name="navigation_launch" default="$(find uav_mdp_nav)/launch/include/navigation.launch"/>

  <!-- The adapter's scaling: max_tilt_deg and max_rotation_speed_deg_s must be what the driver sets on the drone;
       speed_per_tilt_mps_per_deg is measured (config/bebop_adapter.yaml). -->
  <arg name="max_tilt_deg" default="10.0"/>
  <arg name="speed_per_tilt_mps_per_deg" default="0.4"/>
  <arg name="max_rotation_speed_deg_s" default="100.0"/>
  <arg name="auto_takeoff" default="false" doc="send bebop/takeoff once the driver is up"/>
  <arg name="land_on_shutdown" default="true" doc="on Ctrl-C: zero command, then bebop/land"/>

  <arg name="start_driver" default="false" doc="also start bebop_driver (package bebop_driver must be built)"/>
  <arg name="bebop_ip" default="192.168.42.1"/>

  <!-- The nodes' parameter files (docs/launch.md): config_dir for the whole set, or one file each. -->
  <arg name="config_dir" default="$(find uav_mdp_nav)/config" doc="where the files below are found by default"/>
  <arg name="bebop_adapter_config" default="$(arg config_dir)/bebop_adapter.yaml"/>
  <arg name="aruco_detector_config" default="$(arg config_dir)/aruco_detector.yaml"/>
  <arg name="ekf_localization_config" default="$(arg config_dir)/ekf_localization.yaml"/>
  <arg name="roadmap_builder_config" default="$(arg config_dir)/roadmap_builder.yaml"/>
  <arg name="mdp_planner_config" default="$(arg config_dir)/mdp_planner.yaml"/>
  <arg name="switching_controller_config" default="$(arg config_dir)/switching_controller.yaml"/>
  <arg name="cmd_vel_watchdog_config" default="$(arg config_dir)/cmd_vel_watchdog.yaml"/>
  <arg name="mission_executive_config" default="$(arg config_dir)/mission_executive.yaml"/>
  <arg name="diagnostics_aggregator_config" default="$(arg config_dir)/diagnostics_aggregator.yaml"/>
  <arg name="camera_x" default="0.0" doc="the camera's mount in base_link: forward offset (m; docs/frames.md)"/>
  <arg name="camera_y" default="0.0" doc="... left offset (m)"/>
  <arg name="camera_yaw" default="0.0" doc="... yaw of its optical axis from the heading (rad)"/>

  <param name="/use_sim_time" value="false"/>

  <group if="$(arg start_driver)" ns="bebop">
    <node pkg="bebop_driver" type="bebop_driver_node" name="bebop_driver" output="screen">
      <param name="bebop_ip" value="$(arg bebop_ip)"/>
      <param name="camera_info_url" value="package://bebop_driver/data/bebop2_camera_calib.yaml"/>
      <rosparam command="load" file="$(find bebop_driver)/config/defaults.yaml"/>
      <!-- bebop_adapter publishes odom -> base_link from its planar odom. -->
      <param name="publish_odom_tf" value="false"/>
      <param name="PilotingSettingsMaxTiltCurrent" value="$(arg max_tilt_deg)"/>
      <param name="SpeedSettingsMaxRotationSpeedCurrent" value="$(arg max_rotation_speed_deg_s)"/>
    </node>
  </group>

  <node pkg="uav_mdp_nav" type="bebop_adapter" name="bebop_adapter" output="screen">
    <rosparam command="load" file="$(arg bebop_adapter_config)"/>
    <param name="max_tilt_deg" value="$(arg max_tilt_deg)"/>
    <param name="speed_per_tilt_mps_per_deg" value="$(arg speed_per_tilt_mps_per_deg)"/>
    <param name="max_rotation_speed_deg_s" value="$(arg max_rotation_speed_deg_s)"/>
    <param name="auto_takeoff" value="$(arg auto_takeoff)"/>
    <param name="land_on_shutdown" value="$(arg land_on_shutdown)"/>
  </node>

  <group>
    <remap from="camera/image_raw" to="bebop/image_raw"/>
    <remap from="camera/camera_info" to="bebop/camera_info"/>
    <include file="$(arg navigation_launch)">
      <arg name="map_file" value="$(arg map_file)"/>
      <arg name="marker_map_file" value="$(arg marker_map_file)"/>
      <arg name="roadmap_file" value="$(arg roadmap_file)"/>
      <arg name="start" value="$(arg start)"/>
      <arg name="start_theta" value="$(arg start_theta)"/>
      <arg name="algorithm" value="$(arg algorithm)"/>
      <!-- No ground truth on the real drone: nothing reports collisions. -->
      <arg name="collision_topic" value=""/>
      <arg name="aruco_detector_config" value="$(arg aruco_detector_config)"/>
      <arg name="ekf_localization_config" value="$(arg ekf_localization_config)"/>
      <arg name="roadmap_builder_config" value="$(arg roadmap_builder_config)"/>
      <arg name="mdp_planner_config" value="$(arg mdp_planner_config)"/>
      <arg name="switching_controller_config" value="$(arg switching_controller_config)"/>
      <arg name="cmd_vel_watchdog_config" value="$(arg cmd_vel_watchdog_config)"/>
      <arg name="mission_executive_config" value="$(arg mission_executive_config)"/>
      <arg name="diagnostics_aggregator_config" value="$(arg diagnostics_aggregator_config)"/>
      <arg name="camera_x" value="$(arg camera_x)"/>
      <arg name="camera_y" value="$(arg camera_y)"/>
      <arg name="camera_yaw" value="$(arg camera_yaw)"/>
    </include>
  </group>
</launch>
