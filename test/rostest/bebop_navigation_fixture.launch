<!-- bebop_mission.test's stand-in for launch/include/navigation.launch: the same arguments and relative topics
     (cmd_vel out; odom, camera/image_raw, camera/camera_info in), but only aruco_detector + ekf_localization
     (predicting from odom) + switching_controller on the belief, which flies whatever the test publishes on
     controller/target. The roadmap, planner and executive arguments are accepted and not used. -->
<launch>
  <arg name="map_file" default="" doc="not used here"/>
  <arg name="marker_map_file" default="$(find uav_mdp_nav)/maps/paper_room_markers.yaml"/>
  <arg name="roadmap_file" default="" doc="not used here"/>
  <arg name="start" default="-1" doc="not used here"/>
  <arg name="start_theta" default="0.0" doc="not used here"/>
  <arg name="algorithm" default="mdp_r1" doc="not used here"/>
  <arg name="collision_topic" default="" doc="not used here"/>
  <arg name="aruco_detector_config" default="$(find uav_mdp_nav)/config/aruco_detector.yaml"/>
  <arg name="ekf_localization_config" default="$(find uav_mdp_nav)/config/ekf_localization.yaml"/>
  <arg name="switching_controller_config" default="$(find uav_mdp_nav)/config/switching_controller.yaml"/>
  <arg name="roadmap_builder_config" default="" doc="not used here"/>
  <arg name="mdp_planner_config" default="" doc="not used here"/>
  <arg name="cmd_vel_watchdog_config" default="" doc="not used here"/>
  <arg name="mission_executive_config" default="" doc="not used here"/>
  <arg name="diagnostics_aggregator_config" default="" doc="not used here"/>
  <arg name="camera_x" default="0.0" doc="not used here"/>
  <arg name="camera_y" default="0.0" doc="not used here"/>
  <arg name="camera_yaw" default="0.0" doc="not used here"/>
  <arg name="flight_phase_topic" default="" doc="not used here"/>

  <node pkg="uav_mdp_nav" type="aruco_detector" name="aruco_detector" output="screen">
    <rosparam command="load" file="$(arg aruco_detector_config)"/>
    <param name="marker_map_file" value="$(arg marker_map_file)"/>
  </node>

  <node pkg="uav_mdp_nav" type="ekf_localization" name="ekf_localization" output="screen">
    <rosparam command="load" file="$(arg ekf_localization_config)"/>
    <param name="marker_map_file" value="$(arg marker_map_file)"/>
    <param name="prediction_source" value="odom"/>
  </node>

  <node pkg="uav_mdp_nav" type="switching_controller" name="switching_controller" output="screen">
    <rosparam command="load" file="$(arg switching_controller_config)"/>
    <param name="pose_topic" value="belief"/>
    <param name="pose_type" value="pose_with_covariance"/>
  </node>
</launch>
