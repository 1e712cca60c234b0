cmake_minimum_required(VERSION 3.16)
project(uav_mdp_nav CXX)

# Plain CMake for now; the targets below are written as self-contained blocks so they can be moved into the
# catkin CMakeLists unchanged.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

set(UAV_WARNINGS -Wall -Wextra)

# ---- core library (ROS-free) ----
set(UAV_CORE_SOURCES
  src/core/occupancy_map.cpp
  src/core/footprint_collision.cpp
  src/core/roadmap.cpp
  src/core/prm_builder.cpp
)
add_library(uav_mdp_nav_core ${UAV_CORE_SOURCES})
target_include_directories(uav_mdp_nav_core PUBLIC include)
target_include_directories(uav_mdp_nav_core SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(uav_mdp_nav_core PUBLIC
  Eigen3::Eigen ${OpenCV_LIBS} ${OMPL_LIBRARIES} fcl yaml-cpp TBB::tbb)
target_compile_options(uav_mdp_nav_core PRIVATE ${UAV_WARNINGS})

# ---- tools ----
add_executable(roadmap_tool src/tools/roadmap_tool.cpp)
target_link_libraries(roadmap_tool uav_mdp_nav_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(roadmap_tool PRIVATE ${UAV_WARNINGS})

# ---- unit tests (plain gtest, no ROS master) ----
enable_testing()
foreach(test_name test_occupancy_map test_footprint_collision test_roadmap test_prm_builder test_core_is_ros_free)
  add_executable(${test_name} test/unit/${test_name}.cpp)
  target_link_libraries(${test_name} uav_mdp_nav_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE UAV_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(${test_name} PRIVATE ${UAV_WARNINGS})
  add_test(NAME ${test_name} COMMAND ${test_name})
endforeach()

# Tool smoke tests: the shipped paper_room roadmap validates; a roadmap on the wrong map must fail.
add_test(NAME roadmap_tool_validates_paper_room
  COMMAND roadmap_tool --map ${CMAKE_CURRENT_SOURCE_DIR}/maps/paper_room.yaml
          --roadmap ${CMAKE_CURRENT_SOURCE_DIR}/maps/paper_room_roadmap.yaml)
add_test(NAME roadmap_tool_rejects_roadmap_on_wrong_map
  COMMAND roadmap_tool --map ${CMAKE_CURRENT_SOURCE_DIR}/maps/paper_room.yaml
          --roadmap ${CMAKE_CURRENT_SOURCE_DIR}/maps/office_roadmap.yaml)
set_tests_properties(roadmap_tool_rejects_roadmap_on_wrong_map PROPERTIES WILL_FAIL TRUE)
# Same seed, fresh process: the shipped corridor roadmap must come out byte for byte.
add_test(NAME roadmap_tool_reproduces_corridor_roadmap
  COMMAND sh -c "$<TARGET_FILE:roadmap_tool> --map ${CMAKE_CURRENT_SOURCE_DIR}/maps/corridor.yaml --nodes 200 \
--seed 1 --planner prm --k 8 --out ${CMAKE_CURRENT_BINARY_DIR}/corridor_rebuilt.yaml > /dev/null && \
${CMAKE_COMMAND} -E compare_files ${CMAKE_CURRENT_BINARY_DIR}/corridor_rebuilt.yaml \
${CMAKE_CURRENT_SOURCE_DIR}/maps/corridor_roadmap.yaml")

# ---- benchmarks ----
add_executable(roadmap_bench bench/roadmap_bench.cpp)
target_link_libraries(roadmap_bench uav_mdp_nav_core benchmark::benchmark)
target_compile_definitions(roadmap_bench PRIVATE UAV_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(roadmap_bench PRIVATE ${UAV_WARNINGS})
