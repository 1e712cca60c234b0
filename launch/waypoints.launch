<!-- The foundation's main job: the simulated drone flies config/waypoints.yaml with the switching controller on
     ground truth; the waypoint follower prints the final errors and ends the launch. -->
<launch>
  <arg name="unicycle_sim_config" default="$(find uav_mdp_nav)/config/unicycle_sim.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="switching_controller_config" default="$(find uav_mdp_nav)/config/switching_controller.yaml" doc="the node's parameter file (docs/launch.md)"/>
  <arg name="use_sim_time" default="true" doc="drive every node by the simulator's /clock"/>
  <arg name="real_time_factor" default="2.0" doc="sim time speed-up (only with use_sim_time)"/>
  <arg name="seed" default="1" doc="motion noise seed"/>
  <arg name="initial_theta" default="1.5" doc="start heading (rad); the start position is the origin"/>
  <arg name="waypoints" default="$(find uav_mdp_nav)/config/waypoints.yaml"/>
  <arg name="record" default="true" doc="record a bag"/>
  <arg name="bag" default="$(env HOME)/.ros/uav_mdp_nav_waypoints.bag" doc="bag file path"/>
  <arg name="summary_file" default="" doc="also write the final-error table here"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="uav_mdp_nav" type="unicycle_sim" name="unicycle_sim" output="screen">
    <rosparam command="load" file="$(arg unicycle_sim_config)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="initial_theta" value="$(arg initial_theta)"/>
  </node>

  <node pkg="uav_mdp_nav" type="switching_controller" name="switching_controller" output="screen">
    <rosparam command="load" file="$(arg switching_controller_config)"/>
  </node>

  <node pkg="uav_mdp_nav" type="waypoint_follower" name="waypoint_follower" output="screen" required="true">
    <rosparam command="load" file="$(arg waypoints)"/>
    <param name="summary_file" value="$(arg summary_file)"/>
  </node>

  <node if="$(arg record)" pkg="rosbag" type="record" name="recorder"
        args="-O $(arg bag) /clock /tf /cmd_vel /odom /ground_truth/odom /controller/target /controller/status"/>
</launch>
