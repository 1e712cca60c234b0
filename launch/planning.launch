<!-- Planning under motion uncertainty on a map: roadmap_builder publishes the map and roadmap, mdp_planner
     estimates the transitions (Algorithm 1, cached) and serves `plan`:
       rosservice call /plan "{start_state: 10, goal_state: 14, algorithm: mdp_r2}"
     then look at /plan/markers and /plan/path in rviz (fixed frame `map`). -->
<launch>
  <arg name="roadmap_builder_config" default="$(find uav_mdp_nav)/config/roadmap_builder.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="mdp_planner_config" default="$(find uav_mdp_nav)/config/mdp_planner.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="switching_controller_config" default="$(find uav_mdp_nav)/config/switching_controller.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="ekf_localization_config" default="$(find uav_mdp_nav)/config/ekf_localization.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="aruco_detector_config" default="$(find uav_mdp_nav)/config/aruco_detector.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="map" default="$(find uav_mdp_nav)/maps/paper_room.yaml" doc="map_server YAML"/>
  <arg name="roadmap" default="$(find uav_mdp_nav)/maps/paper_room_roadmap.yaml" doc="roadmap YAML ('' = build a PRM)"/>
  <arg name="samples" default="200" doc="rollouts per directed hop"/>
  <arg name="belief_model" default="ekf" doc="what the rollouts' controller acts on: ekf (calibrated default) | gauss_markov | exact"/>
  <arg name="markers" default="$(find uav_mdp_nav)/maps/paper_room_markers.yaml" doc="marker map (belief_model ekf)"/>
  <arg name="map_topic" default="" doc="e.g. /map: both nodes take the map from this topic instead of the file `map` (set roadmap:='' to build the roadmap on it)"/>
  <arg name="nodes_map_file" value="$(eval '' if arg('map_topic') else arg('map'))"/>

  <node pkg="uav_mdp_nav" type="roadmap_builder" name="roadmap_builder" output="screen">
    <rosparam command="load" file="$(arg roadmap_builder_config)"/>
    <param name="map_file" value="$(arg nodes_map_file)"/>
    <param name="map_topic" value="$(arg map_topic)"/>
    <param name="roadmap_file" value="$(arg roadmap)"/>
  </node>
  <node pkg="uav_mdp_nav" type="mdp_planner" name="mdp_planner" output="screen">
    <rosparam command="load" file="$(arg mdp_planner_config)"/>
    <!-- The flown nodes' settings, from their own files: the rollouts fly this controller, EKF and detector. -->
    <rosparam command="load" file="$(arg switching_controller_config)" ns="controller"/>
    <rosparam command="load" file="$(arg ekf_localization_config)" ns="ekf"/>
    <rosparam command="load" file="$(arg aruco_detector_config)" ns="detector"/>
    <param name="map_file" value="$(arg nodes_map_file)"/>
    <param name="map_topic" value="$(arg map_topic)"/>
    <param name="samples" value="$(arg samples)"/>
    <param name="belief_model" value="$(arg belief_model)"/>
    <param name="marker_map_file" value="$(arg markers)"/>
  </node>
</launch>
