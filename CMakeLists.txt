cmake_minimum_required(VERSION 3.25)
project(tentacles VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Modified tentacles path planner for differential-drive robots")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TENTACLES_BUILD_APPS "Build the tentacles command-line tool (needs CLI11, cairo, yaml-cpp, nlohmann-json)" ON)
option(TENTACLES_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TENTACLES_BUILD_BENCHMARKS "Build the Google Benchmark cases" ON)
option(TENTACLES_BUILD_ROS "Build the ROS 1 nodes when roscpp is found" ON)
option(TENTACLES_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TENTACLES_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)

# The sanitizers of the CI's sanitizer build and of the fuzzers. UBSan's default set leaves out float-to-int casts
# out of range and float division by zero; both hide silent wrong answers, so they are on too.
set(TENTACLES_SANITIZERS address,undefined,float-cast-overflow,float-divide-by-zero)
if(TENTACLES_SANITIZE OR TENTACLES_BUILD_FUZZERS)
  add_compile_options(-fsanitize=${TENTACLES_SANITIZERS} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TENTACLES_SANITIZERS})
endif()
if(TENTACLES_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TENTACLES_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage for libFuzzer in every object; only the fuzz executables link its main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)

find_package(fmt REQUIRED)

# The core: geometry, world, selection, planner, simulator. No I/O; its one dependency is fmt, for messages.
add_library(tentacles
  src/params.cpp
  src/speed_set.cpp
  src/tentacle.cpp
  src/pattern.cpp
  src/grid.cpp
  src/geometry.cpp
  src/robot.cpp
  src/world.cpp
  src/distance_field.cpp
  src/collision.cpp
  src/critics.cpp
  src/selection_tally.cpp
  src/prerequisites.cpp
  src/clearance_critic.cpp
  src/route.cpp
  src/route_critic.cpp
  src/dwa.cpp
  src/step_result.cpp
  src/plan_result.cpp
  src/planner.cpp
  src/session.cpp
  src/sweep_summary.cpp
  src/simulator.cpp
  src/execution.cpp
  src/deviation.cpp
  src/true_path_collision.cpp
  src/follower.cpp
  src/experiment.cpp
  src/closed_loop.cpp
  src/obstacle_clearance.cpp
  src/replanning.cpp
  src/safety.cpp
  src/nav_metrics.cpp
  src/crowd.cpp
  src/crowd_simulation.cpp
  # Issue 14 point 1: range scans and the live obstacle layer.
  src/range_scan.cpp
  src/live_layer.cpp
  src/footprint_reachability.cpp
  src/moving_obstacles.cpp
)
add_library(tentacles::tentacles ALIAS tentacles)
target_include_directories(tentacles PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Built as C++20; its public headers are C++17 (tests/cxx17_headers_test.sh), so that C++17 code (the ROS nodes:
# Debian's ROS 1 message headers do not compile as C++20) can include them and link it. Mixing the two standards
# is safe with one GCC version: tests/abi/ compares the layouts and the answers (ros/README.md, "C++17 and C++20").
target_compile_features(tentacles PRIVATE cxx_std_20 INTERFACE cxx_std_17)
find_package(Threads REQUIRED)
target_link_libraries(tentacles PRIVATE fmt::fmt PUBLIC Threads::Threads)
target_compile_options(tentacles PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
set_target_properties(tentacles PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME tentacles)

install(TARGETS tentacles EXPORT tentaclesTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tentacles DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tentaclesTargets NAMESPACE tentacles:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tentacles)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/tentaclesConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tentaclesConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tentacles)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tentaclesConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tentaclesConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tentaclesConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tentacles)

if(TENTACLES_BUILD_APPS)
  # Found here, not in the subdirectories, so that the imported targets are visible to apps/ and tests/ too.
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-svg cairo-png)
  pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
  find_package(ZLIB REQUIRED)  # under libpng; the PNG tests and fuzz target write chunk CRCs with it
  find_package(yaml-cpp REQUIRED)
  add_subdirectory(adapters)
  add_subdirectory(apps)
endif()

if(TENTACLES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Fuzz targets: replayed on their corpus as tests in every build, fuzzed in a TENTACLES_BUILD_FUZZERS build.
if(TENTACLES_BUILD_APPS AND (TENTACLES_BUILD_TESTS OR TENTACLES_BUILD_FUZZERS))
  enable_testing()
  add_subdirectory(fuzz)
endif()

if(TENTACLES_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The ROS node is a thin adapter; everything else builds and tests without ROS (-DTENTACLES_BUILD_ROS=OFF). When
# it is on, a missing ROS package is an error, not a silent skip: a build without its ROS tests must say so.
if(TENTACLES_BUILD_ROS AND TENTACLES_BUILD_APPS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ROS QUIET IMPORTED_TARGET roscpp nav_msgs geometry_msgs visualization_msgs tf2_ros)
  if(NOT ROS_FOUND)
    message(FATAL_ERROR "ROS 1 not found by pkg-config (roscpp nav_msgs geometry_msgs visualization_msgs tf2_ros): "
                        "run scripts/install-deps.sh, or configure with -DTENTACLES_BUILD_ROS=OFF")
  endif()
  message(STATUS "ROS 1 found (roscpp ${ROS_roscpp_VERSION}): building ros/")
  add_subdirectory(ros)
endif()
