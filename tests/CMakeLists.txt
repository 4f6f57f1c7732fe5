find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(tentacles_tests
  test_params.cpp
  test_speed_set.cpp
  test_tentacle.cpp
  test_collision.cpp
  test_planner.cpp
  test_simulator.cpp
  test_chair.cpp
  test_limits.cpp
  test_safety.cpp
  test_session.cpp
  test_replanning.cpp
  test_clearance.cpp
  test_sweep_summary.cpp
  test_pipeline.cpp
  test_obstacle_clearance.cpp
  test_route.cpp
  test_recovery.cpp
  test_dwa.cpp
  test_motion.cpp
  test_nav_metrics.cpp
  # Issue 13 point 4 (a): the speed transient.
  test_speed_transient.cpp
  test_mrpb.cpp
  # Issue 13 point 7: whether the footprint can reach the goal at all.
  test_footprint_reachability.cpp
  # Issue 14 point 2: pedestrians, unmapped obstacles, the simulated laser.
  test_crowd.cpp
  # Issue 14: pedestrians that react (the social force model).
  test_crowd_simulation.cpp
  # Issue 14 points 1 and 6: the live obstacle layer.
  test_live_layer.cpp
  # Issue 14 point 3: moving obstacles tracked and predicted.
  test_moving_obstacles.cpp
)
target_link_libraries(tentacles_tests PRIVATE tentacles::tentacles GTest::gtest GTest::gtest_main)
gtest_discover_tests(tentacles_tests DISCOVERY_TIMEOUT 60)

if(TENTACLES_BUILD_APPS)
  add_executable(tentacles_cli_tests
    test_cli_pattern.cpp
    test_cli_plan.cpp
    test_cli_simulate.cpp
    test_cli_plan_simulate.cpp
    test_cli_outputs.cpp
    test_cli_limits.cpp
    test_cli_errors.cpp
    test_cli_safety.cpp
    test_cli_loop.cpp
    test_cli_bench_nav.cpp
    test_cli_figures.cpp
    # Issue 14 point 2: --people, --unmapped, --seed.
    test_cli_crowd.cpp
  )
  # The real binary for most tests; the commands library for the in-process checks (check-only mode).
  target_link_libraries(tentacles_cli_tests PRIVATE tentacles::tentacles tentacles::io tentacles_cli_commands
                        nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(tentacles_cli_tests PRIVATE TENTACLES_CLI_PATH="$<TARGET_FILE:tentacles_cli>"
                             TENTACLES_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(tentacles_cli_tests tentacles_cli)
  gtest_discover_tests(tentacles_cli_tests DISCOVERY_TIMEOUT 60)
endif()

# find_package(tentacles) from another project, against an installed copy. Skipped in sanitizer builds, whose
# flags the consumer would not share.
if(NOT TENTACLES_SANITIZE)
  add_test(NAME InstallAndFindPackage
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/find_package_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(InstallAndFindPackage PROPERTIES PASS_REGULAR_EXPRESSION "tentacle 68 ends at")
endif()

# The core's public headers compile as C++17, so that the ROS nodes (C++17: Debian's ROS 1 headers are not C++20)
# can use the library's types directly.
add_test(NAME PublicHeaders.CompileAsCxx17
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cxx17_headers_test.sh ${CMAKE_CXX_COMPILER} ${CMAKE_SOURCE_DIR})
set_tests_properties(PublicHeaders.CompileAsCxx17 PROPERTIES PASS_REGULAR_EXPRESSION "public headers compile as C\\+\\+17")

# C++17 and C++20 objects mix: the same probe compiled as each standard, against the library (C++20).
foreach(standard 17 20)
  add_library(tentacles_abi_probe${standard} STATIC abi/probe_cxx${standard}.cpp)
  target_link_libraries(tentacles_abi_probe${standard} PRIVATE tentacles::tentacles)
  set_target_properties(tentacles_abi_probe${standard} PROPERTIES CXX_STANDARD ${standard} CXX_STANDARD_REQUIRED ON
                        CXX_EXTENSIONS OFF)
  target_compile_options(tentacles_abi_probe${standard} PRIVATE -Wall -Wextra -Wpedantic)
endforeach()
add_executable(tentacles_abi_tests abi/test_abi_mix.cpp)
target_link_libraries(tentacles_abi_tests PRIVATE tentacles_abi_probe17 tentacles_abi_probe20 tentacles::tentacles
                      GTest::gtest GTest::gtest_main)
gtest_discover_tests(tentacles_abi_tests DISCOVERY_TIMEOUT 60)

# scripts/ctest.sh, the runner of scripts/test.sh and .ci/run: a skipped test fails it and is named.
add_test(NAME ScriptsCtest.skips COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ctest_skip_test.sh ${CMAKE_SOURCE_DIR})

# The ROS map_server loader, against hand-made maps and the shared benchmark maps (read-only; a missing one fails).
# libpng writes the test's own PNGs.
if(TENTACLES_BUILD_APPS)
  add_executable(tentacles_io_tests
    test_map_server.cpp
    test_scenario.cpp
    test_closed_loop_corridor.cpp
    # Issue 14 points 2-3: the chair among people, closed loop.
    test_closed_loop_crowd.cpp
  )
  target_link_libraries(tentacles_io_tests PRIVATE tentacles::tentacles tentacles::io PkgConfig::PNG ZLIB::ZLIB
                        fmt::fmt
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(tentacles_io_tests PRIVATE
                             TENTACLES_BENCHMARKS_DIR="${CMAKE_SOURCE_DIR}/../shared/benchmarks"
                             TENTACLES_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(tentacles_io_tests PRIVATE -Wall -Wextra)
  gtest_discover_tests(tentacles_io_tests DISCOVERY_TIMEOUT 60)
endif()
