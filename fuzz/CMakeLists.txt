# The parsers' fuzz targets (libFuzzer): a project of its own, built with clang by scripts/fuzz_parsers.sh, so the
# package's gcc build is untouched. The whole ROS-free core is compiled with coverage and sanitizer instrumentation.
cmake_minimum_required(VERSION 3.16)
project(uav_mdp_nav_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (CXX=clang++-14); scripts/fuzz_parsers.sh sets it")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_BUILD_TYPE RelWithDebInfo)

include(${CMAKE_CURRENT_SOURCE_DIR}/../cmake/core_dependencies.cmake)

# vptr checks need every library instrumented; the system's are not.
set(SANITIZERS -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all -fno-omit-frame-pointer)

set(root ${CMAKE_CURRENT_SOURCE_DIR}/..)
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${root}/src/core/*.cpp)
add_library(fuzzed_core STATIC ${CORE_SOURCES})
target_include_directories(fuzzed_core PUBLIC ${root}/include ${EIGEN3_INCLUDE_DIR} ${OMPL_INCLUDE_DIRS})
target_include_directories(fuzzed_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS} ${Boost_INCLUDE_DIRS})
target_compile_options(fuzzed_core PUBLIC ${SANITIZERS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(fuzzed_core PUBLIC ${OpenCV_LIBS} ${OMPL_LIBRARIES} fcl yaml-cpp TBB::tbb
                                         nlohmann_json::nlohmann_json hwy::hwy)

foreach(name fuzz_map_yaml fuzz_map_image fuzz_roadmap fuzz_marker_map fuzz_transitions fuzz_cache_files
             fuzz_transitions_parts fuzz_params)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} fuzzed_core ${SANITIZERS} -fsanitize=fuzzer)
  # The mini roadmap the cache and parts targets match their inputs to.
  target_compile_definitions(${name} PRIVATE UAV_FUZZ_SEEDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/seeds")
endforeach()
