# The rosdep keys package.xml may use, copied from ros/rosdistro (rosdep cannot reach its sources here):
#   base:   the debian and ubuntu entries of https://github.com/ros/rosdistro/blob/86734b04f97de54e91450ba05ea1bdd83e6322c0/rosdep/base.yaml
#   python: the debian and ubuntu entries of https://github.com/ros/rosdistro/blob/b045bb798698b128867db5a3a81e515ecf32d38e/rosdep/python.yaml
#   noetic_packages: packages released in https://github.com/ros/rosdistro/blob/32a3f75da64f349cf9faa8dafb4b918c7901d38b/noetic/distribution.yaml
#     (name: its release repository and version there)
# The three files as of rosdistro master 8468e88ccd523427f9131e39d2af0938f1c298b2 (2026-08-22).
# test/unit/tools/test_rosdep_keys.py accepts a key of package.xml only if it is a noetic package here or a base /
# python key that resolves on Debian bookworm or Ubuntu focal. cli11 resolves on bookworm only (focal: null).
base:
  benchmark:
    debian:
      '*': [libbenchmark-dev]
      stretch: null
    ubuntu:
      '*': [libbenchmark-dev]
  boost:
    debian: [libboost-all-dev]
    ubuntu: [libboost-all-dev]
  cli11:
    debian: [libcli11-dev]
    ubuntu:
      '*': [libcli11-dev]
      focal: null
  eigen:
    debian: [libeigen3-dev]
    ubuntu: [libeigen3-dev]
  gtest:
    debian: [libgtest-dev]
    ubuntu: [libgtest-dev]
  libcairo2-dev:
    ubuntu: [libcairo2-dev]
  libfcl-dev:
    debian: [libfcl-dev]
    ubuntu:
      '*': [libfcl-dev]
  libopencv-contrib-dev:
    debian: [libopencv-contrib-dev]
    ubuntu: [libopencv-contrib-dev]
  libopencv-dev:
    debian: [libopencv-dev]
    ubuntu: [libopencv-dev]
  nlohmann-json-dev:
    debian:
      '*': [nlohmann-json3-dev]
      stretch: [nlohmann-json-dev]
    ubuntu:
      '*': [nlohmann-json3-dev]
      bionic: [nlohmann-json-dev]
  tbb:
    debian: [libtbb-dev]
    ubuntu: [libtbb-dev]
  yaml-cpp:
    debian: [libyaml-cpp-dev]
    ubuntu: [libyaml-cpp-dev]
python:
  python3-matplotlib:
    debian: [python3-matplotlib]
    ubuntu: [python3-matplotlib]
  python3-numpy:
    debian: [python3-numpy]
    ubuntu: [python3-numpy]
  python3-pil:
    debian: [python3-pil]
    ubuntu: [python3-pil]
  python3-yaml:
    debian: [python3-yaml]
    ubuntu: [python3-yaml]
noetic_packages:
  actionlib: actionlib 1.14.3-1
  actionlib_msgs: common_msgs 1.13.2-1
  catkin: catkin 0.8.12-1
  cv_bridge: vision_opencv 1.16.2-1
  diagnostic_msgs: common_msgs 1.13.2-1
  diagnostic_aggregator: diagnostics 1.12.1-1
  diagnostic_updater: diagnostics 1.12.1-1
  dynamic_reconfigure: dynamic_reconfigure 1.7.5-1
  geometry_msgs: common_msgs 1.13.2-1
  image_transport: image_common 1.12.1-1
  message_generation: message_generation 0.4.1-1
  message_runtime: message_runtime 0.4.13-1
  move_base_msgs: navigation_msgs 1.14.2-1
  nav_msgs: common_msgs 1.13.2-1
  ompl: ompl 1.6.0-1
  rosbag: ros_comm 1.17.4-1
  roscpp: ros_comm 1.17.4-1
  rosgraph_msgs: ros_comm_msgs 1.11.4-1
  roslaunch: ros_comm 1.17.4-1
  rospy: ros_comm 1.17.4-1
  rostest: ros_comm 1.17.4-1
  rviz: rviz 1.14.26-1
  sensor_msgs: common_msgs 1.13.2-1
  std_msgs: std_msgs 0.5.14-1
  tf2: geometry2 0.7.10-1
  tf2_geometry_msgs: geometry2 0.7.10-1
  tf2_ros: geometry2 0.7.10-1
  visualization_msgs: common_msgs 1.13.2-1
