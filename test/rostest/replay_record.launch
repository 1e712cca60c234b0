<!-- The live graph whose bag test_replay_rviz.py replays (started by the test on its own master, not a rostest):
     roadmap_builder + mdp_planner on paper_room, the simulator with its rendered camera (5 Hz) and aruco_detector,
     the EKF and the switching controller on the belief; record_mission_for_replay.py plans 0 -> 9 and flies the
     path (at most ~40 s of sim time), then ends the launch, and rosbag record closes the bag with the mission's
     topics. -->
<launch>
  <arg name="bag"/>
  <arg name="real_time_factor" default="2.0"/>
  <arg name="start_state" default="0"/>
  <arg name="goal_state" default="9"/>
  <arg name="max_sim_s" default="40.0"/>
  <arg name="camera" default="true" doc="rendered camera + aruco_detector (images in the bag); false: ideal
       observations"/>
  <param name="/use_sim_time" value="true"/>

  <node pkg="uav_mdp_nav" type="roadmap_builder" name="roadmap_builder">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/roadmap_builder.yaml"/>
    <param name="map_file" value="$(find uav_mdp_nav)/maps/paper_room.yaml"/>
    <param name="roadmap_file" value="$(find uav_mdp_nav)/maps/paper_room_roadmap.yaml"/>
  </node>
  <node pkg="uav_mdp_nav" type="mdp_planner" name="mdp_planner">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/mdp_planner.yaml"/>
    <!-- The flown nodes' settings, from their own files: the rollouts fly this controller, EKF and detector. -->
    <rosparam command="load" file="$(find uav_mdp_nav)/config/switching_controller.yaml" ns="controller"/>
    <rosparam command="load" file="$(find uav_mdp_nav)/config/ekf_localization.yaml" ns="ekf"/>
    <rosparam command="load" file="$(find uav_mdp_nav)/config/aruco_detector.yaml" ns="detector"/>
    <param name="map_file" value="$(find uav_mdp_nav)/maps/paper_room.yaml"/>
    <param name="marker_map_file" value="$(find uav_mdp_nav)/maps/paper_room_markers.yaml"/>
    <param name="samples" value="40"/>
    <param name="use_cache" value="false"/>
    <param name="threads" value="1"/>
  </node>
  <node pkg="uav_mdp_nav" type="unicycle_sim" name="unicycle_sim">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/unicycle_sim.yaml"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="marker_map_file" value="$(find uav_mdp_nav)/maps/paper_room_markers.yaml"/>
    <param name="map_file" value="$(find uav_mdp_nav)/maps/paper_room.yaml"/>
    <param name="publish_images" value="$(arg camera)"/>
    <param name="publish_ideal_observations" value="$(eval not camera)"/>
    <param name="camera_rate_hz" value="$(eval 5.0 if camera else 10.0)"/>
  </node>
  <node if="$(arg camera)" pkg="uav_mdp_nav" type="aruco_detector" name="aruco_detector">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/aruco_detector.yaml"/>
    <param name="marker_map_file" value="$(find uav_mdp_nav)/maps/paper_room_markers.yaml"/>
  </node>
  <node pkg="uav_mdp_nav" type="ekf_localization" name="ekf_localization">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/ekf_localization.yaml"/>
    <param name="marker_map_file" value="$(find uav_mdp_nav)/maps/paper_room_markers.yaml"/>
  </node>
  <node pkg="uav_mdp_nav" type="switching_controller" name="switching_controller">
    <rosparam command="load" file="$(find uav_mdp_nav)/config/switching_controller.yaml"/>
    <param name="pose_topic" value="belief"/>
    <param name="pose_type" value="pose_with_covariance"/>
  </node>
  <node pkg="uav_mdp_nav" type="record_mission_for_replay.py" name="record_mission_for_replay" output="screen"
        required="true">
    <param name="start_state" value="$(arg start_state)"/>
    <param name="goal_state" value="$(arg goal_state)"/>
    <param name="max_sim_s" value="$(arg max_sim_s)"/>
  </node>
  <node pkg="rosbag" type="record" name="replay_recorder"
        args="-O $(arg bag) /clock /tf /tf_static /cmd_vel /odom /ground_truth/odom /ground_truth/collision /belief
              /markers/observations /map /roadmap /roadmap/markers /policy /plan/path /plan/markers
              /controller/target /controller/status /mission/status /camera/image_raw /camera/camera_info"/>
</launch>
