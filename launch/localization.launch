<!-- The main job flown on the EKF belief: the simulator renders the paper room's ArUco markers (walls hide them),
     aruco_detector turns the frames into range/bearing observations, ekf_localization fuses them with the 4 Hz
     velocity readings, and the switching controller flies config/localization_waypoints.yaml on the belief. The
     waypoint follower prints the ground-truth errors and ends the launch. -->
<launch>
  <arg name="unicycle_sim_config" default="$(find uav_mdp_nav)/config/unicycle_sim.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="aruco_detector_config" default="$(find uav_mdp_nav)/config/aruco_detector.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="ekf_localization_config" default="$(find uav_mdp_nav)/config/ekf_localization.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="switching_controller_config" default="$(find uav_mdp_nav)/config/switching_controller.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="use_sim_time" default="true" doc="drive every node by the simulator's /clock"/>
  <arg name="real_time_factor" default="1.0" doc="sim time speed-up (only with use_sim_time); rendering and detection
       at camera_rate_hz take CPU at this factor"/>
  <arg name="seed" default="1" doc="motion and pixel noise seed"/>
  <arg name="camera_rate_hz" default="15.0" doc="camera frames per second of sim time"/>
  <arg name="ideal_observations" default="false" doc="skip rendering + detection: the simulator publishes eq. 5-6
       observations"/>
  <arg name="prediction_source" default="odom" doc="EKF prediction from the 4 Hz odom readings or from cmd_vel"/>
  <arg name="waypoints" default="$(find uav_mdp_nav)/config/localization_waypoints.yaml"/>
  <arg name="map_file" default="$(find uav_mdp_nav)/maps/paper_room.yaml"/>
  <arg name="marker_map_file" default="$(find uav_mdp_nav)/maps/paper_room_markers.yaml"/>
  <arg name="record" default="false" doc="record a bag"/>
  <arg name="bag" default="$(env HOME)/.ros/uav_mdp_nav_localization.bag" doc="bag file path"/>
  <arg name="summary_file" default="" doc="also write the final-error table here"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="uav_mdp_nav" type="unicycle_sim" name="unicycle_sim" output="screen">
    <rosparam command="load" file="$(arg unicycle_sim_config)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="marker_map_file" value="$(arg marker_map_file)"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param name="camera_rate_hz" value="$(arg camera_rate_hz)"/>
    <param name="publish_images" value="$(eval not arg('ideal_observations'))"/>
    <param name="publish_ideal_observations" value="$(arg ideal_observations)"/>
  </node>

  <node unless="$(arg ideal_observations)" pkg="uav_mdp_nav" type="aruco_detector" name="aruco_detector"
        output="screen">
    <rosparam command="load" file="$(arg aruco_detector_config)"/>
    <param name="marker_map_file" value="$(arg marker_map_file)"/>
  </node>

  <node pkg="uav_mdp_nav" type="ekf_localization" name="ekf_localization" output="screen">
    <rosparam command="load" file="$(arg ekf_localization_config)"/>
    <param name="marker_map_file" value="$(arg marker_map_file)"/>
    <param name="prediction_source" value="$(arg prediction_source)"/>
  </node>

  <node pkg="uav_mdp_nav" type="switching_controller" name="switching_controller" output="screen">
    <rosparam command="load" file="$(arg switching_controller_config)"/>
    <param name="pose_topic" value="belief"/>
    <param name="pose_type" value="pose_with_covariance"/>
  </node>

  <node pkg="uav_mdp_nav" type="waypoint_follower" name="waypoint_follower" output="screen" required="true">
    <rosparam command="load" file="$(arg waypoints)"/>
    <param name="summary_file" value="$(arg summary_file)"/>
  </node>

  <node if="$(arg record)" pkg="rosbag" type="record" name="recorder"
        args="-O $(arg bag) /clock /tf /cmd_vel /odom /ground_truth/odom /belief /markers/observations
              /controller/target /controller/status"/>
</launch>
