<?xml version="1.0"?>
<package format="3">
  <name>uav_mdp_nav</name>
  <version>0.1.0</version>
  <description>
    Navigation of a small indoor UAV (Parrot Bebop2, 2D) under motion uncertainty: ArUco/EKF localization,
    an OMPL PRM roadmap checked with FCL, Monte Carlo transition estimation, an MDP solved by policy iteration
    (rewards R1/R2) with A* as baseline, and a DFL/heading switching controller, after Sheikhi Darani,
    Noormohammadi-Asl and Taghirad, "Path Planning for a UAV by Considering Motion Model Uncertainty".
  </description>
  <maintainer email="dev@uav-mdp-nav.invalid">uav_mdp_nav developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <!-- ROS -->
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>actionlib</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>rosbag</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <exec_depend>diagnostic_aggregator</exec_depend>
  <depend>dynamic_reconfigure</depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>roslaunch</exec_depend>

  <!-- Core library (ROS-free). rosdep keys of this file: test_rosdep_keys, docs/install.md -->
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>libopencv-contrib-dev</depend> <!-- the aruco module -->
  <depend>ompl</depend>
  <depend>libfcl-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>boost</depend>
  <depend>tbb</depend>
  <depend>libcairo2-dev</depend> <!-- marker_tool's PDF sheets -->
  <build_depend>nlohmann-json-dev</build_depend>
  <build_depend>cli11</build_depend> <!-- rosdep: Debian only, no Ubuntu focal binary -->
  <!-- Google Highway (libhwy-dev, the rollouts in SIMD lanes) has no rosdep key: scripts/setup.sh installs it -->

  <!-- Tests, benchmarks and scripts -->
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-pil</exec_depend>
</package>
