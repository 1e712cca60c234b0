<!-- What rviz needs beyond the mission's own topics, and rviz itself: mission_visualizer draws the ground-truth
     (green) and belief (blue) trajectories, the ArUco markers of the marker map and the policy's arrows;
     rviz opens rviz/mission.rviz (fixed frame map, top-down). Included by mission runs (live) and replay.launch. -->
<launch>
  <arg name="mission_visualizer_config" default="$(find uav_mdp_nav)/config/mission_visualizer.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="marker_map_file" default="$(find uav_mdp_nav)/maps/paper_room_markers.yaml"
       doc="marker map YAML drawn as ArUco markers ('' = none)"/>
  <arg name="map_bundle" default="" doc="the map_bundle command whose marker map is drawn (instead of marker_map_file)"/>
  <arg name="rviz" default="true" doc="start rviz"/>
  <arg name="rviz_config" default="$(find uav_mdp_nav)/rviz/mission.rviz"/>
  <arg name="visualizer_name" default="mission_visualizer" doc="node name (unique per run)"/>

  <node pkg="uav_mdp_nav" type="mission_visualizer" name="$(arg visualizer_name)" output="screen">
    <rosparam command="load" file="$(arg mission_visualizer_config)"/>
    <param unless="$(eval arg('map_bundle') != '')" name="marker_map_file" value="$(arg marker_map_file)"/>
    <param if="$(eval arg('map_bundle') != '')" name="marker_map_file" command="$(arg map_bundle) --print marker_map_file"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
