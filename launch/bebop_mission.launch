<!-- The mission on the real Parrot Bebop2, through the bebop_autonomy driver (not a Debian package: build it in a
     catkin workspace, docs/real_drone.md). Wall time throughout.
       driver (namespace bebop) -> bebop/odom, bebop/image_raw + bebop/camera_info (856x480)
       bebop_adapter: bebop/odom -> odom (V, w for the EKF); cmd_vel (V, w) -> bebop/cmd_vel normalized [-1, 1]
       navigation.launch (detector, EKF, roadmap, planner, controller, executive) with its camera topics remapped
         to the driver's; it publishes cmd_vel, which only the adapter reads.
     Start the driver yourself (namespace bebop, publish_odom_tf false, its max tilt and rotation speed equal to
     the adapter's) or with start_driver:=true. Ctrl-C: the adapter sends the zero command and bebop/land.
     The operator (docs/real_drone.md, Safety): teleop/cmd_vel (m/s, rad/s, e.g. teleop_twist_keyboard
     cmd_vel:=teleop/cmd_vel) beats the stack's cmd_vel while fresh; `rostopic pub -1 /estop std_msgs/Empty` lands at
     once and latches the zero command until /estop_reset (once landed) or a restart. The adapter's phase:
     /bebop/flight_phase. record:=true writes bag_dir/bebop_mission_<date>.bag (replay.launch plays it); rviz:=true
     shows the mission view. -->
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
  <arg name="land_at_mission_end" default="false" doc="land when a mission succeeds or aborts"/>
  <arg name="land_battery_percent" default="20.0" doc="land once at or below this battery percentage"/>
  <arg name="teleop_timeout_s" default="0.5" doc="teleop/cmd_vel beats cmd_vel while younger than this (s)"/>

  <arg name="record" default="false" doc="record a bag of the flight into bag_dir"/>
  <arg name="bag_dir" default="$(env HOME)/.ros" doc="an existing directory for the bag (bebop_mission_DATE.bag)"/>
  <arg name="record_camera" default="false" doc="also record bebop/image_raw and bebop/camera_info (large)"/>
  <arg name="rviz" default="false" doc="rviz with the mission view (mission_visualizer + rviz/mission.rviz)"/>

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
  <arg name="mission_visualizer_config" default="$(arg config_dir)/mission_visualizer.yaml"/>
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
    <param name="land_at_mission_end" value="$(arg land_at_mission_end)"/>
    <param name="land_battery_percent" value="$(arg land_battery_percent)"/>
    <param name="teleop_timeout_s" value="$(arg teleop_timeout_s)"/>
  </node>

  <!-- What replay.launch and the plot tools read (mission.launch's list without the simulator's ground truth), the
       driver's side of the adapter and the operator's inputs. Subscribed to explicit topics, so latched messages
       (map, roadmap, policy, flight phase, the driver's states) reach it whenever their publishers come up. -->
  <arg name="camera_topics" value="$(eval '/bebop/image_raw /bebop/camera_info' if arg('record_camera') else '')"/>
  <node if="$(arg record)" pkg="rosbag" type="record" name="recorder" output="log"
        args="-o $(arg bag_dir)/bebop_mission /tf /tf_static /cmd_vel /odom /belief /markers/observations /map
              /roadmap /roadmap/markers /policy /plan/path /plan/markers /controller/target /controller/status
              /mission/status /diagnostics /bebop/cmd_vel /bebop/odom /bebop/takeoff /bebop/land /bebop/flight_phase
              /bebop/states/ardrone3/PilotingState/FlyingStateChanged
              /bebop/states/common/CommonState/BatteryStateChanged
              /teleop/cmd_vel /estop /estop_reset
              $(arg camera_topics)"/>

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
      <!-- Take-off as a mission phase: a mission waits (startup_timeout_s) for the adapter's airborne. -->
      <arg name="flight_phase_topic" value="bebop/flight_phase"/>
    </include>
  </group>

  <!-- rviz/mission.rviz + mission_visualizer (the belief's trajectory, ArUco markers, policy arrows). -->
  <include if="$(arg rviz)" file="$(find uav_mdp_nav)/launch/include/visualization.launch">
    <arg name="marker_map_file" value="$(arg marker_map_file)"/>
    <arg name="mission_visualizer_config" value="$(arg mission_visualizer_config)"/>
  </include>
</launch>
