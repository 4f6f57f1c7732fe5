find_package(benchmark REQUIRED)

add_executable(tentacles_bench
  bench_pattern.cpp
  bench_scaling.cpp
  bench_route.cpp
  # Issue 14 point 1: the live obstacle layer.
  bench_live_layer.cpp
  # Issue 14 point 3: the tracker and the prediction.
  bench_moving_obstacles.cpp
)
target_link_libraries(tentacles_bench PRIVATE tentacles::tentacles benchmark::benchmark benchmark::benchmark_main)

if(TENTACLES_BUILD_APPS)
  # The planning step needs the map_server loader for the BARN and MRPB worlds.
  target_sources(tentacles_bench PRIVATE bench_planning.cpp bench_dwa.cpp)
  # BM_PlanningStep/barn plans with bench-nav's settings (apps/bench_nav_settings.hpp).
  target_link_libraries(tentacles_bench PRIVATE tentacles::io tentacles_cli_commands)
  target_compile_definitions(tentacles_bench PRIVATE TENTACLES_BENCHMARKS_DIR="${CMAKE_SOURCE_DIR}/../shared/benchmarks")
endif()
