<!-- The whole simulated mission on sim time: unicycle_sim (rendered camera, or ideal observations) + the
     navigation stack (launch/include/navigation.launch: detector, EKF, roadmap builder, planner, controller on the
     belief, executive) + optionally a bag and a mission client. With goal >= 0 the client sends one
     NavigateToState goal, prints one summary line and ends the launch; with goal = -1 the executive waits for
     goals (navigate / move_base actions, rviz "2D Nav Goal" on /move_base_simple/goal).
       roslaunch uav_mdp_nav mission.launch start:=0 goal:=15
     Any map: map_file:=/path/m.yaml (its roadmap and markers generated into bundle_dir unless given), start and goal
     as points snapped to the nearest state of their free-space region (docs/own_map.md):
       roslaunch uav_mdp_nav mission.launch map_file:=/path/m.yaml start_xy:=0.5,0.5 goal_xy:=3.0,2.5,1.57 -->
<launch>
  <arg name="map" default="paper_room" doc="map name: maps/NAME.yaml with NAME_markers.yaml and NAME_roadmap.yaml"/>
  <arg name="start" default="0" doc="roadmap state the drone (and the EKF) start at"/>
  <arg name="start_theta" default="0.0" doc="start heading (rad)"/>
  <arg name="goal" default="-1" doc="goal state for the mission client; -1 = no client, wait for goals"/>
  <arg name="goal_theta" default="0.0" doc="final heading at the goal (rad); 'nan' keeps the last hop's"/>
  <arg name="start_xy" default="" doc="x,y: the drone and the EKF start exactly here (instead of at state `start`)"/>
  <arg name="goal_xy" default="" doc="x,y[,theta]: the goal, snapped to the nearest reachable state (instead of `goal`)"/>
  <arg name="algorithm" default="mdp_r1" doc="astar | mdp_r1 | mdp_r2"/>
  <arg name="seed" default="1" doc="motion, pixel and estimation noise seed"/>
  <arg name="real_time_factor" default="1.0" doc="sim time speed-up (the rendered camera and detector cost CPU)"/>
  <arg name="samples" default="300" doc="rollouts per directed hop of the first estimate (then cached)"/>
  <arg name="belief_model" default="ekf" doc="the planner's rollouts: ekf (calibrated default) | gauss_markov | exact"/>
  <arg name="belief_position_std_m" default="0.05" doc="belief_model gauss_markov: the error model (m; Table I: 0.08)"/>
  <arg name="belief_correlation_time_s" default="1.0" doc="its correlation time (s; Table I: 3)"/>
  <arg name="use_cache" default="true"/>
  <arg name="cache_dir" default=""/>
  <arg name="transitions_file" default=""/>
  <arg name="ideal_observations" default="false" doc="true: eq. 5-6 observations instead of camera + detector"/>
  <arg name="camera_rate_hz" default="15.0" doc="camera frames per second of sim time"/>
  <arg name="rviz" default="false" doc="rviz with the mission view"/>
  <arg name="record" default="false" doc="record a bag"/>
  <arg name="record_camera" default="false" doc="also record the camera image and info (large)"/>
  <arg name="bag" default="$(env HOME)/.ros/uav_mdp_nav_mission.bag" doc="bag file path"/>
  <arg name="summary_file" default="" doc="the client also writes its summary line here"/>
  <arg name="result_timeout_s" default="900.0" doc="the client gives up after this much wall time"/>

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
  <arg name="mission_visualizer_config" default="$(arg config_dir)/mission_visualizer.yaml"/>
  <arg name="camera_x" default="0.0" doc="the camera's mount in base_link: forward offset (m; docs/frames.md)"/>
  <arg name="camera_y" default="0.0" doc="... left offset (m)"/>
  <arg name="camera_yaw" default="0.0" doc="... yaw of its optical axis from the heading (rad)"/>

  <arg name="package_map_file" value="$(find uav_mdp_nav)/maps/$(arg map).yaml"/>
  <arg name="map_file" default="$(arg package_map_file)" doc="map_server YAML (default: the package's map)"/>
  <arg name="world_map_file" default="$(arg map_file)" doc="the simulator's world (its walls hide markers and stop the drone): default map_file; another map draws obstacles the planner does not know"/>
  <arg name="obstacles_hold_back" default="false" doc="the simulator holds the drone at its last free pose at an obstacle instead of crashing it"/>
  <arg name="map_topic" default="" doc="e.g. /map: the navigation nodes take the map from this topic (map_file is then the simulator's world only); marker_map_file must be given, roadmap_file '' = built on the received map, start as start_xy, goal_xy sent as a pose goal"/>
  <arg name="marker_map_file" default="$(eval find('uav_mdp_nav') + '/maps/' + arg('map') + '_markers.yaml' if arg('map_file') == arg('package_map_file') else '')"
       doc="'' = generated for the map and roadmap into bundle_dir (the package's map: its own)"/>
  <arg name="roadmap_file" default="$(eval find('uav_mdp_nav') + '/maps/' + arg('map') + '_roadmap.yaml' if arg('map_file') == arg('package_map_file') and not arg('map_topic') else '')"
       doc="'' = generated for the map into bundle_dir (the package's map: its own)"/>
  <arg name="bundle_dir" default="" doc="generated roadmaps and markers; '' = $ROS_HOME/uav_mdp_nav/generated"/>
  <!-- Checks map, roadmap and markers together and generates the missing ones (src/tools/map_bundle.cpp) while the
       launch is read, before any node starts; a mismatch stops the launch with the file named. $(find PKG)/NAME is
       the executable NAME of the devel or install space (not rosrun, which asks when it finds several). -->
  <arg name="map_bundle" value="$(find uav_mdp_nav)/map_bundle --map '$(arg map_file)' --map-topic '$(arg map_topic)' --roadmap '$(arg roadmap_file)' --markers '$(arg marker_map_file)' --cache-dir '$(arg bundle_dir)'"/>
  <arg name="start_option" value="$(eval '--start-xy ' + arg('start_xy') if arg('start_xy') else '--start ' + str(arg('start')))"/>
  <arg name="goal_option" value="$(eval '--goal-xy ' + arg('goal_xy') if arg('goal_xy') else '--goal ' + str(arg('goal')))"/>
  <arg name="start_state" value="$(eval -1 if arg('start_xy') else arg('start'))"/>
  <arg name="has_goal" value="$(eval arg('goal_xy') != '' or int(arg('goal')) >= 0)"/>
  <!-- With map_topic a goal point cannot be snapped before the map arrives: the client sends it as a pose goal. -->
  <arg name="goal_as_pose" value="$(eval arg('goal_xy') != '' and arg('map_topic') != '')"/>
  <arg name="goal_by_bundle" value="$(eval int(arg('goal')) >= 0 or (arg('goal_xy') != '' and arg('map_topic') == ''))"/>

  <arg name="camera_topics" value="$(eval '/camera/image_raw /camera/camera_info' if arg('record_camera') else '')"/>

  <param name="/use_sim_time" value="true"/>
  <!-- The mission client's goal, first: the goal (and the start) checked on the roadmap, so that a goal no path
       reaches from the start stops the launch before anything else is read. -->
  <param if="$(arg goal_by_bundle)" name="mission_client/goal_state" type="int" command="$(arg map_bundle) $(arg start_option) $(arg goal_option) --print goal_state"/>
  <param if="$(arg goal_by_bundle)" name="mission_client/goal_snap" type="str" command="$(arg map_bundle) $(arg start_option) $(arg goal_option) --print goal_snap"/>
  <param if="$(arg goal_as_pose)" name="mission_client/goal_xy" type="str" value="$(arg goal_xy)"/>

  <!-- Started with the rest but subscribed to explicit topics, so latched messages (map, roadmap, policy, ...)
       reach it whenever their publishers come up. -->
  <node if="$(arg record)" pkg="rosbag" type="record" name="recorder" output="log"
        args="-O $(arg bag) /clock /tf /tf_static /cmd_vel /odom /ground_truth/odom /ground_truth/collision /belief
              /markers/observations /map /roadmap /roadmap/markers /policy /plan/path /plan/markers
              /controller/target /controller/status /mission/status
              $(arg camera_topics)"/>

  <node pkg="uav_mdp_nav" type="unicycle_sim" name="unicycle_sim" output="screen">
    <rosparam command="load" file="$(arg unicycle_sim_config)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="start_state" value="$(arg start_state)"/>
    <param name="roadmap_file" command="$(arg map_bundle) --print roadmap_file"/>
    <param if="$(eval arg('start_xy') != '')" name="initial_x" type="double" value="$(eval arg('start_xy').split(',')[0])"/>
    <param if="$(eval arg('start_xy') != '')" name="initial_y" type="double" value="$(eval arg('start_xy').split(',')[1])"/>
    <param name="initial_theta" value="$(arg start_theta)"/>
    <param name="marker_map_file" command="$(arg map_bundle) --print marker_map_file"/>
    <param name="map_file" value="$(arg world_map_file)"/>
    <param name="obstacles_hold_back" value="$(arg obstacles_hold_back)"/>
    <param name="camera_rate_hz" value="$(arg camera_rate_hz)"/>
    <param name="publish_images" value="$(eval not arg('ideal_observations'))"/>
    <param name="publish_ideal_observations" value="$(arg ideal_observations)"/>
    <param name="camera_mount_frame" value="camera_link"/>
  </node>

  <include file="$(find uav_mdp_nav)/launch/include/navigation.launch">
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="marker_map_file" value="$(arg marker_map_file)"/>
    <arg name="roadmap_file" value="$(arg roadmap_file)"/>
    <arg name="start" value="$(arg start_state)"/>
    <arg name="start_xy" value="$(arg start_xy)"/>
    <arg name="start_theta" value="$(arg start_theta)"/>
    <arg name="algorithm" value="$(arg algorithm)"/>
    <arg name="samples" value="$(arg samples)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="belief_model" value="$(arg belief_model)"/>
    <arg name="belief_position_std_m" value="$(arg belief_position_std_m)"/>
    <arg name="belief_correlation_time_s" value="$(arg belief_correlation_time_s)"/>
    <arg name="use_cache" value="$(arg use_cache)"/>
    <arg name="cache_dir" value="$(arg cache_dir)"/>
    <arg name="transitions_file" value="$(arg transitions_file)"/>
    <arg name="bundle_dir" value="$(arg bundle_dir)"/>
    <arg name="map_topic" value="$(arg map_topic)"/>
    <arg name="ideal_observations" value="$(arg ideal_observations)"/>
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

  <node if="$(arg has_goal)" pkg="uav_mdp_nav" type="mission_client.py" name="mission_client"
        output="screen" required="true">
    <param name="goal_heading_rad" value="$(eval arg('goal_xy').split(',')[2] if len(arg('goal_xy').split(',')) == 3 else arg('goal_theta'))" type="double"/>
    <param name="algorithm" value="$(arg algorithm)"/>
    <param name="bag" value="$(eval arg('bag') if arg('record') else '')"/>
    <param name="summary_file" value="$(arg summary_file)"/>
    <param name="result_timeout_s" value="$(arg result_timeout_s)"/>
  </node>

  <!-- rviz/mission.rviz + mission_visualizer (trajectories, ArUco markers, policy arrows). -->
  <include if="$(arg rviz)" file="$(find uav_mdp_nav)/launch/include/visualization.launch">
    <arg name="marker_map_file" value="$(arg marker_map_file)"/>
    <arg name="mission_visualizer_config" value="$(arg mission_visualizer_config)"/>
    <arg name="map_bundle" value="$(arg map_bundle)"/>
  </include>
</launch>
