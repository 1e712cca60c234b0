cmake_minimum_required(VERSION 3.16)
project(uav_mdp_nav LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Warnings apply to this package's own targets only (system and ROS headers are not ours to fix).
set(UAV_WARNINGS -Wall -Wextra)

set(ROS_COMPONENTS
  roscpp std_msgs geometry_msgs nav_msgs sensor_msgs visualization_msgs actionlib_msgs move_base_msgs
  rosgraph_msgs actionlib tf2 tf2_ros tf2_geometry_msgs cv_bridge image_transport rosbag)
list(APPEND ROS_COMPONENTS diagnostic_msgs diagnostic_updater)  # every node's /diagnostics
list(APPEND ROS_COMPONENTS dynamic_reconfigure)  # its messages only: ros/reconfigurable_params.h serves them
find_package(catkin REQUIRED COMPONENTS message_generation ${ROS_COMPONENTS})

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/core_dependencies.cmake)
find_package(CLI11 REQUIRED)  # the tools' command lines

# ---------------------------------------------------------------- messages, services, actions
set(UAV_MSG_FILES
  ControllerStatus.msg
  Roadmap.msg
  RoadmapEdge.msg
  RoadmapNode.msg
  MarkerObservation.msg
  MarkerObservationArray.msg
  Policy.msg
  MissionStatus.msg
  # bebop_autonomy's, vendored under their own names and fields (same md5sums as the driver's): bebop_adapter
  Ardrone3PilotingStateFlyingStateChanged.msg
  CommonCommonStateBatteryStateChanged.msg
)
add_message_files(FILES ${UAV_MSG_FILES})
add_service_files(FILES Plan.srv)
add_action_files(FILES NavigateToState.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs nav_msgs actionlib_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES uav_mdp_nav_core
  CATKIN_DEPENDS message_runtime ${ROS_COMPONENTS}
  DEPENDS EIGEN3 OpenCV
)
# The generated Python messages live here. catkin's cached environment (used to run the tests) lists the directory
# only if it exists at configure time, which on a first build it does not: rostests could not import
# uav_mdp_nav.msg on a fresh clone. Create it and refresh the cache, as catkin_python_setup() does.
file(MAKE_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION})
safe_execute_process(COMMAND ${GENERATE_ENVIRONMENT_CACHE_COMMAND})

# ---------------------------------------------------------------- ROS-free core library
# No catkin include directories or libraries here: the core must build without ROS (docs/style.md 1).
set(UAV_CORE_SOURCES
  # common
  src/core/common/stable_hash.cpp
  src/core/common/statistics.cpp
  # map
  src/core/map/footprint_collision.cpp
  src/core/map/free_space_regions.cpp
  src/core/map/map_fingerprint.cpp
  src/core/map/line_of_sight.cpp
  src/core/map/occupancy_map.cpp
  # motion
  src/core/motion/closed_loop.cpp
  src/core/motion/switching_controller.cpp
  src/core/motion/turn_time.cpp
  src/core/motion/unicycle_model.cpp
  src/core/motion/unicycle_simulator.cpp
  # localization
  src/core/localization/aruco_detector.cpp
  src/core/localization/camera_renderer.cpp
  src/core/localization/detector_error.cpp
  src/core/localization/ekf.cpp
  src/core/localization/ideal_observation_sampler.cpp
  src/core/localization/ideal_observations.cpp
  src/core/localization/localization_flight.cpp
  src/core/localization/simulated_localization.cpp
  src/core/localization/marker_coverage.cpp
  src/core/localization/marker_map.cpp
  src/core/localization/marker_map_check.cpp
  src/core/localization/marker_placement.cpp
  src/core/localization/marker_sheet.cpp
  src/core/localization/observation_model.cpp
  src/core/localization/pinhole_camera.cpp
  src/core/localization/timed_ekf.cpp
  # roadmap
  src/core/roadmap/goal_approach.cpp
  src/core/roadmap/goal_snap.cpp
  src/core/roadmap/hop.cpp
  src/core/roadmap/map_bundle.cpp
  src/core/roadmap/prm_builder.cpp
  src/core/roadmap/region_coverage.cpp
  src/core/roadmap/seeded_samplers.cpp
  src/core/roadmap/sparse_roadmap.cpp
  src/core/roadmap/roadmap.cpp
  # mission
  src/core/mission/heartbeat_watchdog.cpp
  src/core/mission/hop_evidence.cpp
  src/core/mission/localization_hold.cpp
  src/core/mission/node_liveness.cpp
  src/core/mission/mission_supervisor.cpp
  src/core/mission/planner_reply.cpp
  src/core/mission/policy_follower.cpp
  # estimation
  src/core/estimation/ekf_rollout.cpp
  src/core/estimation/supervised_rollout.cpp
  src/core/estimation/phase_continuation.cpp
  src/core/estimation/phase_risk_estimation.cpp
  src/core/estimation/hop_start_measurement.cpp
  src/core/estimation/hop_estimate_store.cpp
  src/core/estimation/hop_reach.cpp
  src/core/estimation/roadmap_estimation.cpp
  src/core/estimation/roadmap_transitions_file.cpp
  src/core/estimation/rollout_lanes.cpp
  src/core/estimation/transition_cache.cpp
  src/core/estimation/transition_estimator.cpp
  src/core/estimation/transitions_parts.cpp
  # planning
  src/core/planning/approach_pricing.cpp
  src/core/planning/arrival_heading_mdp.cpp
  src/core/planning/astar.cpp
  src/core/planning/mdp_json.cpp
  src/core/planning/mdp_model.cpp
  src/core/planning/planner.cpp
  src/core/planning/policy_iteration.cpp
  src/core/planning/policy_path.cpp
  src/core/planning/random_geometric_graph.cpp
  src/core/planning/roadmap_graph.cpp
  src/core/planning/transition_graph.cpp
  src/core/planning/value_iteration.cpp
  # evaluation
  src/core/evaluation/mission_simulation.cpp
  src/core/evaluation/mission_statistics.cpp
  # bebop
  src/core/bebop/bebop_command_scaling.cpp
  src/core/bebop/bebop_odometry.cpp
  src/core/bebop/battery_monitor.cpp
  src/core/bebop/command_mux.cpp
  src/core/bebop/estop_latch.cpp
  src/core/bebop/flight_phases.cpp
  src/core/bebop/flight_state_gate.cpp
  src/core/bebop/safe_command.cpp
  # visualization
  src/core/visualization/policy_arrows.cpp
  src/core/visualization/trajectory_decimator.cpp
  # learning
  src/core/learning/hop_attempts.cpp
  src/core/learning/learned_transitions.cpp
  src/core/learning/motion_noise_fit.cpp
  src/core/learning/belief_smoother.cpp
)
add_library(uav_mdp_nav_core ${UAV_CORE_SOURCES})
target_include_directories(uav_mdp_nav_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> ${EIGEN3_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
target_include_directories(uav_mdp_nav_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS} ${Boost_INCLUDE_DIRS})
target_link_libraries(uav_mdp_nav_core PUBLIC ${OpenCV_LIBS} ${OMPL_LIBRARIES} fcl yaml-cpp TBB::tbb)
target_compile_options(uav_mdp_nav_core PRIVATE ${UAV_WARNINGS})
target_link_libraries(uav_mdp_nav_core PUBLIC nlohmann_json::nlohmann_json)
set_target_properties(uav_mdp_nav_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The rollout lanes are compiled for one SIMD target, this file alone (the scalar path keeps the default flags, so
# its results do not change with the machine): the target's name enters the transition cache's key.
# HWY_COMPILE_ONLY_STATIC: Highway's static dispatch, HWY_STATIC_TARGET chosen by these flags.
set(UAV_MDP_NAV_LANES_ARCH "native" CACHE STRING "-march of the rollout lanes (native, x86-64-v3, x86-64-v4, ...)")
set_source_files_properties(src/core/estimation/rollout_lanes.cpp PROPERTIES
  COMPILE_OPTIONS "-march=${UAV_MDP_NAV_LANES_ARCH}" COMPILE_DEFINITIONS "HWY_COMPILE_ONLY_STATIC=1")
target_link_libraries(uav_mdp_nav_core PRIVATE hwy::hwy)

# ---------------------------------------------------------------- ROS glue (conversions, parameter loading)
add_library(uav_mdp_nav_ros
  src/ros/conversions.cpp
  src/ros/frame_transforms.cpp
  src/ros/param_loading.cpp
  src/ros/map_conversions.cpp
  src/ros/map_source.cpp
  src/ros/observation_conversions.cpp
  src/ros/plan_client.cpp
  src/ros/plan_conversions.cpp
  src/ros/planner_params.cpp
  src/ros/visualization_conversions.cpp
  src/ros/sim_camera.cpp
  src/ros/executive_supervision.cpp
  src/ros/mission_conversions.cpp
  src/ros/mission_executive_params.cpp
  src/ros/mission_goal_inbox.cpp
  src/ros/mission_goal_resolution.cpp
  src/ros/mission_reporter.cpp
  src/ros/node_diagnostics.cpp
  src/ros/estimate_fields.cpp
  src/ros/flight_bag.cpp
)
target_include_directories(uav_mdp_nav_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(uav_mdp_nav_ros PUBLIC uav_mdp_nav_core ${catkin_LIBRARIES})
target_compile_options(uav_mdp_nav_ros PRIVATE ${UAV_WARNINGS})
add_dependencies(uav_mdp_nav_ros ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})

# ---------------------------------------------------------------- nodes
function(uav_add_node name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} uav_mdp_nav_ros)
  target_compile_options(${name} PRIVATE ${UAV_WARNINGS})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

uav_add_node(unicycle_sim src/nodes/unicycle_sim_node.cpp)
uav_add_node(switching_controller src/nodes/switching_controller_node.cpp)
uav_add_node(waypoint_follower src/nodes/waypoint_follower_node.cpp)
uav_add_node(roadmap_builder src/nodes/roadmap_builder_node.cpp)
uav_add_node(aruco_detector src/nodes/aruco_detector_node.cpp)
uav_add_node(ekf_localization src/nodes/ekf_localization_node.cpp)
uav_add_node(mdp_planner src/nodes/mdp_planner_node.cpp)
uav_add_node(bebop_adapter src/nodes/bebop_adapter_node.cpp)
uav_add_node(mission_visualizer src/nodes/mission_visualizer_node.cpp)
uav_add_node(mission_executive src/nodes/mission_executive_node.cpp)
uav_add_node(cmd_vel_watchdog src/nodes/cmd_vel_watchdog_node.cpp)

# ---------------------------------------------------------------- command-line tools (ROS-free)
function(uav_add_tool name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} uav_mdp_nav_core nlohmann_json::nlohmann_json CLI11::CLI11)
  target_compile_options(${name} PRIVATE ${UAV_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

uav_add_tool(controller_compare src/tools/controller_compare.cpp)
uav_add_tool(roadmap_tool src/tools/roadmap_tool.cpp)
uav_add_tool(localization_eval src/tools/localization_eval.cpp)
uav_add_tool(plan src/tools/plan.cpp)
uav_add_tool(evaluate src/tools/evaluate.cpp)
uav_add_tool(param_docs src/tools/param_docs.cpp)
uav_add_tool(marker_tool src/tools/marker_tool.cpp src/tools/marker_sheet_pdf.cpp)
# The sheets' PDF (cairo's PDF surface): the tool only, the core stays without it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(marker_tool PkgConfig::CAIRO)
uav_add_tool(map_bundle src/tools/map_bundle.cpp)
# Reads bags: the ROS glue's bag reader (ros/flight_bag.h), still no ROS graph.
uav_add_tool(learn_from_bags src/tools/learn_from_bags.cpp)
target_link_libraries(learn_from_bags uav_mdp_nav_ros)

# ---------------------------------------------------------------- benchmarks (Google Benchmark)
find_package(benchmark QUIET)
if(benchmark_FOUND)
  function(uav_add_benchmark name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} uav_mdp_nav_core benchmark::benchmark)
    target_compile_options(${name} PRIVATE ${UAV_WARNINGS})
    target_compile_definitions(${name} PRIVATE UAV_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test/support)  # the paper_room fixture
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  endfunction()
  uav_add_benchmark(bench_closed_loop bench/closed_loop_bench.cpp)
  uav_add_benchmark(bench_roadmap bench/roadmap_bench.cpp)
  uav_add_benchmark(bench_localization bench/localization_bench.cpp)
  uav_add_benchmark(bench_mdp bench/mdp_bench.cpp)
  uav_add_benchmark(bench_planning bench/planning_bench.cpp)
  uav_add_benchmark(bench_mission bench/mission_bench.cpp)
  uav_add_benchmark(bench_replan bench/replan_bench.cpp)
else()
  message(WARNING "Google Benchmark not found (libbenchmark-dev): benchmarks are not built")
endif()

# ---------------------------------------------------------------- tests
if(CATKIN_ENABLE_TESTING)
  # Unit tests: core only, no ROS master.
  function(uav_add_unit_test name)
    catkin_add_gtest(${name} ${ARGN})
    target_link_libraries(${name} uav_mdp_nav_core ${GTEST_MAIN_LIBRARIES})
    target_compile_options(${name} PRIVATE ${UAV_WARNINGS})
    target_compile_definitions(${name} PRIVATE UAV_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test/support)
  endfunction()
  uav_add_unit_test(test_random test/unit/core/test_random.cpp)
  uav_add_unit_test(test_unicycle_model test/unit/core/test_unicycle_model.cpp)
  uav_add_unit_test(test_switching_controller test/unit/core/test_switching_controller.cpp)
  uav_add_unit_test(test_core_is_ros_free test/unit/core/test_core_is_ros_free.cpp)
  uav_add_unit_test(test_core_layering test/unit/core/test_core_layering.cpp)
  uav_add_unit_test(test_formatting test/unit/core/test_formatting.cpp)
  uav_add_unit_test(test_transition_estimator test/unit/core/test_transition_estimator.cpp)
  uav_add_unit_test(test_rollout_lanes test/unit/core/test_rollout_lanes.cpp)
  uav_add_unit_test(test_occupancy_map test/unit/core/test_occupancy_map.cpp)
  uav_add_unit_test(test_footprint_collision test/unit/core/test_footprint_collision.cpp)
  uav_add_unit_test(test_roadmap test/unit/core/test_roadmap.cpp)
  uav_add_unit_test(test_prm_builder test/unit/core/test_prm_builder.cpp)
  uav_add_unit_test(test_narrow_passage_roadmaps test/unit/core/test_narrow_passage_roadmaps.cpp)
  uav_add_unit_test(test_sparse_roadmap test/unit/core/test_sparse_roadmap.cpp)
  uav_add_unit_test(test_observation_model test/unit/core/test_observation_model.cpp)
  uav_add_unit_test(test_marker_map test/unit/core/test_marker_map.cpp)
  uav_add_unit_test(test_marker_placement test/unit/core/test_marker_placement.cpp)
  uav_add_unit_test(test_aruco_detection test/unit/core/test_aruco_detection.cpp)
  uav_add_unit_test(test_ekf test/unit/core/test_ekf.cpp)
  uav_add_unit_test(test_shipped_files test/unit/core/test_shipped_files.cpp)
  uav_add_unit_test(test_policy_follower test/unit/core/test_policy_follower.cpp)
  uav_add_unit_test(test_localization_hold test/unit/core/test_localization_hold.cpp)
  uav_add_unit_test(test_heartbeat_watchdog test/unit/core/test_heartbeat_watchdog.cpp)
  uav_add_unit_test(test_policy_outcomes test/unit/core/test_policy_outcomes.cpp)
  uav_add_unit_test(test_goal_snap test/unit/core/test_goal_snap.cpp)
  uav_add_unit_test(test_goal_approach test/unit/core/test_goal_approach.cpp)
  uav_add_unit_test(test_map_bundle test/unit/core/test_map_bundle.cpp)
  # The command-line tools, run as a user would (exit codes, JSON, files): uav_add_tool_test(name file TOOLS...).
  function(uav_add_tool_test name file)
    uav_add_unit_test(${name} ${file})
    target_link_libraries(${name} nlohmann_json::nlohmann_json)
    target_compile_definitions(${name} PRIVATE UAV_TOOL_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
    add_dependencies(${name} ${ARGN})
  endfunction()
  uav_add_tool_test(test_tools test/unit/tools/test_tools.cpp controller_compare roadmap_tool localization_eval)
  uav_add_unit_test(test_mdp_solver test/unit/core/test_mdp_solver.cpp)
  uav_add_unit_test(test_astar test/unit/core/test_astar.cpp)
  uav_add_unit_test(test_line_of_sight test/unit/core/test_line_of_sight.cpp)
  uav_add_unit_test(test_timed_ekf test/unit/core/test_timed_ekf.cpp)
  uav_add_unit_test(test_estimation_error test/unit/core/test_estimation_error.cpp)
  uav_add_unit_test(test_planner test/unit/core/test_planner.cpp)
  uav_add_unit_test(test_turn_pricing test/unit/core/test_turn_pricing.cpp)
  uav_add_unit_test(test_planner_clock test/unit/core/test_planner_clock.cpp)
  uav_add_unit_test(test_transition_cache test/unit/core/test_transition_cache.cpp)
  uav_add_unit_test(test_incremental_estimation test/unit/core/test_incremental_estimation.cpp)
  uav_add_unit_test(test_paper_room_planning test/unit/core/test_paper_room_planning.cpp)
  uav_add_unit_test(test_ekf_rollout test/unit/core/test_ekf_rollout.cpp)
  uav_add_unit_test(test_phase_risk_estimation test/unit/core/test_phase_risk_estimation.cpp)
  uav_add_unit_test(test_hop_start_measurement test/unit/core/test_hop_start_measurement.cpp)
  uav_add_tool_test(test_plan_tool test/unit/tools/test_plan_tool.cpp plan)
  uav_add_unit_test(test_bebop_command_scaling test/unit/core/test_bebop_command_scaling.cpp)
  uav_add_unit_test(test_bebop_safety test/unit/core/test_bebop_safety.cpp)
  uav_add_unit_test(test_aruco_distortion test/unit/core/test_aruco_distortion.cpp)
  uav_add_unit_test(test_trajectory_decimator test/unit/core/test_trajectory_decimator.cpp)
  uav_add_unit_test(test_policy_arrows test/unit/core/test_policy_arrows.cpp)
  uav_add_unit_test(test_mission_simulation test/unit/core/test_mission_simulation.cpp)
  uav_add_unit_test(test_mission_supervisor test/unit/core/test_mission_supervisor.cpp)
  uav_add_unit_test(test_hop_attempts test/unit/core/test_hop_attempts.cpp)
  uav_add_unit_test(test_motion_noise_fit test/unit/core/test_motion_noise_fit.cpp)
  uav_add_unit_test(test_belief_smoother test/unit/core/test_belief_smoother.cpp)
  uav_add_unit_test(test_live_replanning test/unit/core/test_live_replanning.cpp)
  uav_add_tool_test(test_evaluate_tool test/unit/tools/test_evaluate_tool.cpp evaluate)
  uav_add_unit_test(test_param_fields test/unit/core/test_param_fields.cpp)
  uav_add_tool_test(test_param_docs test/unit/tools/test_param_docs.cpp param_docs)
  uav_add_tool_test(test_marker_tool test/unit/tools/test_marker_tool.cpp marker_tool)
  uav_add_tool_test(test_map_bundle_tool test/unit/tools/test_map_bundle_tool.cpp map_bundle)
  # The documentation: README.md at most 300 lines, its docs/ paths and every relative link of the pages resolve,
  # a page per node and tool linked from the README. A Python unittest; rosunit writes the JUnit result.
  set(UAV_DOCS_RESULT ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-test_docs.xml)
  catkin_run_tests_target(python test_docs rosunit-test_docs.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/tools/test_docs.py --gtest_output=xml:${UAV_DOCS_RESULT}")

  # The calibration study's short version (scripts/calibration_study.py --quick, seconds) and its JSON's consistency.
  set(UAV_STUDY_RESULT ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-test_calibration_study.xml)
  catkin_run_tests_target(python test_calibration_study rosunit-test_calibration_study.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/tools/test_calibration_study.py --evaluate ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/evaluate --gtest_output=xml:${UAV_STUDY_RESULT}"
    DEPENDENCIES evaluate)

  # Sharded estimation: plan --shard I/4 run by GNU parallel, merged, compared byte for byte with one process.
  set(UAV_SHARD_RESULT ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-test_sharded_estimation.xml)
  catkin_run_tests_target(python test_sharded_estimation rosunit-test_sharded_estimation.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/tools/test_sharded_estimation.py --plan ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}/plan --gtest_output=xml:${UAV_SHARD_RESULT}"
    DEPENDENCIES plan)
  # A mission on a map the test draws outside the package (mission.launch with map_file, start_xy, goal_xy; the
  # roadmap and markers generated), and the launch refusing a goal no path reaches and a marker map of another map.
  set(UAV_OWN_MAP_RESULT ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-test_own_map_mission.xml)
  catkin_run_tests_target(python test_own_map_mission rosunit-test_own_map_mission.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/tools/test_own_map_mission.py --gtest_output=xml:${UAV_OWN_MAP_RESULT}"
    DEPENDENCIES map_bundle unicycle_sim roadmap_builder mdp_planner ekf_localization switching_controller mission_executive)

  # The rosdep keys of package.xml against a copy of rosdistro's entries (test/data/rosdep_base_subset.yaml).
  set(UAV_ROSDEP_RESULT ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-test_rosdep_keys.xml)
  catkin_run_tests_target(python test_rosdep_keys rosunit-test_rosdep_keys.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/tools/test_rosdep_keys.py --gtest_output=xml:${UAV_ROSDEP_RESULT}")
  # Every config/*.yaml of the launch files is a launch argument, passed through where navigation.launch is included.
  set(UAV_LAUNCH_ARGS_RESULT ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-test_launch_config_args.xml)
  catkin_run_tests_target(python test_launch_config_args rosunit-test_launch_config_args.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/tools/test_launch_config_args.py --gtest_output=xml:${UAV_LAUNCH_ARGS_RESULT}")

  # The vendored bebop_msgs definitions have the driver's md5sums (the upstream definitions' as genmsg computes them).
  set(UAV_BEBOP_MSGS_RESULT ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-test_vendored_bebop_msgs.xml)
  catkin_run_tests_target(python test_vendored_bebop_msgs rosunit-test_vendored_bebop_msgs.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/unit/tools/test_vendored_bebop_msgs.py --gtest_output=xml:${UAV_BEBOP_MSGS_RESULT}")

  # The install space alone (only its setup.bash sourced): no symlinks, the libraries, every launch file's files and
  # nodes, and a short ideal-observation mission. Needs the install target run first (colcon build does).
  set(UAV_INSTALL_RESULT ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-test_install_space.xml)
  catkin_run_tests_target(python test_install_space rosunit-test_install_space.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/install/test_install_space.py --install-prefix ${CMAKE_INSTALL_PREFIX} --gtest_output=xml:${UAV_INSTALL_RESULT}")

  # Two hosts in two network namespaces (root: ip netns; skipped otherwise), one master, the link dropped for 3 s
  # mid-flight: the drone stops within the watchdog's timeout and the mission ends cleanly (docs/two_hosts.md).
  set(UAV_TWO_HOSTS_RESULT ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-test_two_hosts.xml)
  catkin_run_tests_target(python test_two_hosts rosunit-test_two_hosts.xml
    COMMAND "${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/two_hosts/test_two_hosts.py --gtest_output=xml:${UAV_TWO_HOSTS_RESULT}")

  # ROS glue tests (message conversions, parameter loading; no master needed either).
  function(uav_add_ros_unit_test name)
    uav_add_unit_test(${name} ${ARGN})
    target_link_libraries(${name} uav_mdp_nav_ros)
  endfunction()
  uav_add_ros_unit_test(test_ros_conversions test/unit/ros/test_ros_conversions.cpp)
  uav_add_ros_unit_test(test_plan_conversions test/unit/ros/test_plan_conversions.cpp)
  uav_add_ros_unit_test(test_visualization_conversions test/unit/ros/test_visualization_conversions.cpp)
  uav_add_ros_unit_test(test_mission_conversions test/unit/ros/test_mission_conversions.cpp)
  # learn_from_bags on bags written from the core simulator (test/support/noise_flight.h).
  uav_add_ros_unit_test(test_learn_from_bags test/unit/tools/test_learn_from_bags.cpp)
  target_link_libraries(test_learn_from_bags nlohmann_json::nlohmann_json)
  target_compile_definitions(test_learn_from_bags PRIVATE UAV_TOOL_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  add_dependencies(test_learn_from_bags learn_from_bags)
  uav_add_ros_unit_test(test_supervisor_drivers test/unit/ros/test_supervisor_drivers.cpp)
  uav_add_ros_unit_test(test_reconfigurable_params test/unit/ros/test_reconfigurable_params.cpp)

  # Node contract and closed-loop tests with a real roscore.
  find_package(rostest REQUIRED)
  add_rostest(test/rostest/controller_sim.test)
  add_rostest(test/rostest/controller_bad_input.test)
  add_rostest(test/rostest/cmd_vel_watchdog.test)
  add_rostest(test/rostest/roadmap_builder.test)
  add_rostest(test/rostest/localization_sim.test)
  add_rostest(test/rostest/localization_bad_input.test)
  add_rostest(test/rostest/localization_lossy_odom.test)
  add_rostest(test/rostest/sim_camera.test)
  add_rostest(test/rostest/sim_ideal_observations.test)
  add_rostest(test/rostest/mdp_planner.test)
  add_rostest(test/rostest/map_topic.test)
  add_rostest(test/rostest/planner_transitions_file.test)
  add_rostest(test/rostest/mission_map_topic.test)
  add_rostest(test/rostest/bebop_adapter.test)
  add_rostest(test/rostest/bebop_adapter_safety.test)
  add_rostest(test/rostest/mission_flight_phase.test)
  add_rostest(test/rostest/bebop_mission.test)
  add_rostest(test/rostest/replay_rviz.test)
  add_rostest(test/rostest/mission_sim.test)
  add_rostest(test/rostest/mission_interfaces.test)
  add_rostest(test/rostest/mission_goal_frames.test)
  add_rostest(test/rostest/mission_approach.test)
  add_rostest(test/rostest/mission_faults.test)
  add_rostest(test/rostest/mission_node_loss.test)
  add_rostest(test/rostest/sim_faults.test)
  add_rostest(test/rostest/sim_hold_back.test)
  add_rostest(test/rostest/mission_diagnostics.test)
  add_rostest(test/rostest/reconfigure.test)
  add_rostest(test/rostest/estimate_mismatch.test)
  add_rostest(test/rostest/load_floods.test)
  add_rostest(test/rostest/clock_jump.test)
endif()

# ---------------------------------------------------------------- install space
# The nodes and tools (installed by uav_add_node / uav_add_tool) load both libraries at run time; catkin_package
# exports uav_mdp_nav_core to dependent packages.
install(TARGETS uav_mdp_nav_core uav_mdp_nav_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY launch config maps rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# Python nodes started by the launch files (rosrun / roslaunch find them in devel and install space).
catkin_install_python(PROGRAMS scripts/mission_client.py scripts/bag_latched_publisher.py scripts/play_bag.py
  scripts/static_transform.py
  scripts/plot_mission.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
