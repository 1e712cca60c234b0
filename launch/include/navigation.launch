<!-- The navigation stack without the drone: aruco_detector (unless ideal observations), ekf_localization,
     roadmap_builder, mdp_planner, switching_controller on the belief, cmd_vel_watchdog and mission_executive; every
     node but the executive is respawned if it dies (docs/node_loss.md).
     Included by mission.launch (with unicycle_sim); a real-drone launch includes it with remaps to the driver's
     topics. Topics are relative: push it into a namespace or remap as needed. -->
<launch>
  <arg name="map" default="paper_room" doc="map name: maps/NAME.yaml, NAME_markers.yaml, NAME_roadmap.yaml"/>
  <arg name="map_file" default="$(find uav_mdp_nav)/maps/$(arg map).yaml"/>
  <arg name="marker_map_file" default="$(find uav_mdp_nav)/maps/$(arg map)_markers.yaml" doc="'' = generated"/>
  <arg name="roadmap_file" default="$(find uav_mdp_nav)/maps/$(arg map)_roadmap.yaml" doc="'' = generated"/>
  <arg name="bundle_dir" default="" doc="generated roadmaps and markers; '' = $ROS_HOME/uav_mdp_nav/generated"/>
  <arg name="map_topic" default="" doc="a nav_msgs/OccupancyGrid topic (e.g. /map): the nodes take the map from it instead of map_file; marker_map_file must be given, roadmap_file '' = built on the received map"/>
  <!-- The map file the navigation nodes read: none with map_topic (roadmap_builder and mdp_planner wait for it). -->
  <arg name="nodes_map_file" value="$(eval '' if arg('map_topic') else arg('map_file'))"/>
  <!-- The three files checked together, the missing ones generated, before any node starts (map_bundle tool); with
       map_topic they pass through as given. -->
  <arg name="map_bundle" value="$(find uav_mdp_nav)/map_bundle --map '$(arg map_file)' --map-topic '$(arg map_topic)' --roadmap '$(arg roadmap_file)' --markers '$(arg marker_map_file)' --cache-dir '$(arg bundle_dir)'"/>
  <arg name="start" default="-1" doc="roadmap state the EKF starts at (-1: its initial_x/y)"/>
  <arg name="start_xy" default="" doc="x,y: the EKF starts here (with start -1)"/>
  <arg name="start_theta" default="0.0" doc="the EKF's initial heading (rad)"/>
  <arg name="algorithm" default="mdp_r1" doc="the executive's default algorithm: astar | mdp_r1 | mdp_r2"/>
  <arg name="samples" default="300" doc="Monte Carlo rollouts per directed hop (cached on disk)"/>
  <arg name="seed" default="1" doc="the planner's estimation seed"/>
  <arg name="belief_model" default="ekf" doc="what the planner's rollouts act on: ekf (calibrated) | gauss_markov | exact"/>
  <arg name="belief_position_std_m" default="0.05" doc="belief_model gauss_markov: the error's position std (m)"/>
  <arg name="belief_correlation_time_s" default="1.0" doc="... and its correlation time (s)"/>
  <arg name="use_cache" default="true" doc="the planner's transition cache"/>
  <arg name="cache_dir" default="" doc="'' = $ROS_HOME/uav_mdp_nav/transition_cache"/>
  <arg name="transitions_file" default="" doc="plan with this transitions file (learn_from_bags --out); '' = estimate"/>
  <arg name="ideal_observations" default="false" doc="true: no detector (the simulator publishes observations)"/>
  <arg name="prediction_source" default="odom" doc="the EKF's prediction: odom | cmd_vel"/>
  <arg name="collision_topic" default="ground_truth/collision" doc="'' on a real drone"/>
  <arg name="flight_phase_topic" default="" doc="the drone's flight phase a mission waits for (airborne); '' = none"/>
  <arg name="diagnostics_aggregator" default="true" doc="group every node's /diagnostics on /diagnostics_agg"/>
  <!-- Two hosts (docs/two_hosts.md): the drone side (detector, EKF, controller, cmd_vel_watchdog) and the ground
       side (roadmap builder, planner, executive, aggregator), each on its <machine>; '' = the local host. -->
  <arg name="drone_side" default="true" doc="start the drone host's nodes"/>
  <arg name="ground_side" default="true" doc="start the ground station's nodes"/>
  <arg name="drone_machine" default="" doc="machine name of the drone host ('' = local)"/>
  <arg name="ground_machine" default="" doc="machine name of the ground station ('' = local)"/>
  <arg name="camera_x" default="0.0" doc="the camera's mount in base_link: forward offset (m; docs/frames.md)"/>
  <arg name="camera_y" default="0.0" doc="... left offset (m)"/>
  <arg name="camera_yaw" default="0.0" doc="... yaw of its optical axis from the heading (rad)"/>
  <!-- Each node's parameter file (docs/launch.md): a copy with other values replaces the package's. The planner
       reads the flown nodes' files too (its rollouts fly that controller, EKF and detector). -->
  <arg name="config_dir" default="$(find uav_mdp_nav)/config" doc="where the files below are found by default"/>
  <arg name="aruco_detector_config" default="$(arg config_dir)/aruco_detector.yaml"/>
  <arg name="ekf_localization_config" default="$(arg config_dir)/ekf_localization.yaml"/>
  <arg name="roadmap_builder_config" default="$(arg config_dir)/roadmap_builder.yaml"/>
  <arg name="mdp_planner_config" default="$(arg config_dir)/mdp_planner.yaml"/>
  <arg name="switching_controller_config" default="$(arg config_dir)/switching_controller.yaml"/>
  <arg name="cmd_vel_watchdog_config" default="$(arg config_dir)/cmd_vel_watchdog.yaml"/>
  <arg name="mission_executive_config" default="$(arg config_dir)/mission_executive.yaml"/>
  <arg name="diagnostics_aggregator_config" default="$(arg config_dir)/diagnostics_aggregator.yaml"/>

  <!-- The camera's mount, base_link -> camera_link: the EKF, the planner's rollouts and the simulator read it. -->
  <node if="$(arg drone_side)" pkg="uav_mdp_nav" type="static_transform.py" name="camera_mount_tf"
        machine="$(arg drone_machine)"
        args="$(arg camera_x) $(arg camera_y) 0 $(arg camera_yaw) 0 0 base_link camera_link"/>

  <group if="$(arg drone_side)">
  <node unless="$(arg ideal_observations)" pkg="uav_mdp_nav" type="aruco_detector" name="aruco_detector"
        output="screen" respawn="true" respawn_delay="1" machine="$(arg drone_machine)">
    <rosparam command="load" file="$(arg aruco_detector_config)"/>
    <param name="marker_map_file" command="$(arg map_bundle) --print marker_map_file"/>
  </node>

  <!-- respawn: a respawned EKF starts at `start` again; the executive holds the drone and re-initialises it on
       initialpose with the last good belief. -->
  <node pkg="uav_mdp_nav" type="ekf_localization" name="ekf_localization" output="screen" respawn="true"
        respawn_delay="1" machine="$(arg drone_machine)">
    <rosparam command="load" file="$(arg ekf_localization_config)"/>
    <param name="marker_map_file" command="$(arg map_bundle) --print marker_map_file"/>
    <param name="prediction_source" value="$(arg prediction_source)"/>
    <param name="start_state" value="$(arg start)"/>
    <param name="roadmap_file" command="$(arg map_bundle) --print roadmap_file"/>
    <param if="$(eval arg('start_xy') != '')" name="initial_x" type="double" value="$(eval arg('start_xy').split(',')[0])"/>
    <param if="$(eval arg('start_xy') != '')" name="initial_y" type="double" value="$(eval arg('start_xy').split(',')[1])"/>
    <param name="initial_theta" value="$(arg start_theta)"/>
    <param name="camera_mount_frame" value="camera_link"/>
  </node>

  </group>

  <group if="$(arg ground_side)">
  <node pkg="uav_mdp_nav" type="roadmap_builder" name="roadmap_builder" output="screen"
        respawn="true" respawn_delay="1" machine="$(arg ground_machine)">
    <rosparam command="load" file="$(arg roadmap_builder_config)"/>
    <param name="map_file" value="$(arg nodes_map_file)"/>
    <param name="map_topic" value="$(arg map_topic)"/>
    <param name="roadmap_file" command="$(arg map_bundle) --print roadmap_file"/>
    <!-- A roadmap built on a received map has the size map_bundle generates for a file (40 states joined to their
         6 nearest, grown until each free-space region is connected), so that the first estimate stays short. -->
    <param if="$(eval arg('map_topic') != '')" name="prm_nodes" value="40"/>
    <param if="$(eval arg('map_topic') != '')" name="prm_k_nearest" value="6"/>
  </node>

  <node pkg="uav_mdp_nav" type="mdp_planner" name="mdp_planner" output="screen" respawn="true"
        respawn_delay="1" machine="$(arg ground_machine)">
    <rosparam command="load" file="$(arg mdp_planner_config)"/>
    <!-- The flown nodes' settings, from their own files: the rollouts fly this controller, EKF and detector. -->
    <rosparam command="load" file="$(arg switching_controller_config)" ns="controller"/>
    <rosparam command="load" file="$(arg ekf_localization_config)" ns="ekf"/>
    <rosparam command="load" file="$(arg aruco_detector_config)" ns="detector"/>
    <param name="map_file" value="$(arg nodes_map_file)"/>
    <param name="map_topic" value="$(arg map_topic)"/>
    <!-- The rollouts' EKF sees these markers (belief_model ekf, the calibrated default of mdp_planner.yaml). -->
    <param name="marker_map_file" command="$(arg map_bundle) --print marker_map_file"/>
    <param name="camera_mount_frame" value="camera_link"/>
    <param name="belief_model" value="$(arg belief_model)"/>
    <param name="samples" value="$(arg samples)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="belief_position_std_m" value="$(arg belief_position_std_m)"/>
    <param name="belief_correlation_time_s" value="$(arg belief_correlation_time_s)"/>
    <param name="use_cache" value="$(arg use_cache)"/>
    <param name="cache_dir" value="$(arg cache_dir)"/>
    <param name="transitions_file" value="$(arg transitions_file)"/>
  </node>

  </group>

  <group if="$(arg drone_side)">
  <!-- respawn: a respawned controller starts without a target; the executive holds the drone while it is silent
       (node_loss_timeout_s, 1 s) and sends the current target again once it is back (docs/node_loss.md). The delay
       is longer than that timeout so that the executive always sees the gap. -->
  <node pkg="uav_mdp_nav" type="switching_controller" name="switching_controller" output="screen"
        respawn="true" respawn_delay="2" machine="$(arg drone_machine)">
    <rosparam command="load" file="$(arg switching_controller_config)"/>
    <param name="pose_topic" value="belief"/>
    <param name="pose_type" value="pose_with_covariance"/>
    <remap from="cmd_vel" to="controller/cmd_vel"/>
  </node>

  <!-- Between the controller and the drone: zero cmd_vel while the executive's heartbeat is older than
       heartbeat_timeout_s (a lost link to the ground station, a dead executive). -->
  <node pkg="uav_mdp_nav" type="cmd_vel_watchdog" name="cmd_vel_watchdog" output="screen" respawn="true"
        respawn_delay="1" machine="$(arg drone_machine)">
    <rosparam command="load" file="$(arg cmd_vel_watchdog_config)"/>
    <remap from="cmd_vel_in" to="controller/cmd_vel"/>
  </node>
  </group>

  <group if="$(arg ground_side)">
  <node pkg="uav_mdp_nav" type="mission_executive" name="mission_executive" output="screen"
        machine="$(arg ground_machine)">
    <rosparam command="load" file="$(arg mission_executive_config)"/>
    <param name="default_algorithm" value="$(arg algorithm)"/>
    <!-- '' with map_topic: pose goals are then checked against the roadmap only, not the walls. -->
    <param name="map_file" value="$(arg nodes_map_file)"/>
    <param name="collision_topic" value="$(arg collision_topic)"/>
    <param name="flight_phase_topic" value="$(arg flight_phase_topic)"/>
  </node>

  <node if="$(arg diagnostics_aggregator)" pkg="diagnostic_aggregator" type="aggregator_node"
        name="diagnostic_aggregator" machine="$(arg ground_machine)">
    <rosparam command="load" file="$(arg diagnostics_aggregator_config)"/>
  </node>
  </group>
</launch>
