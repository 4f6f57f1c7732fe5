find_package(benchmark REQUIRED)

add_executable(tentacles_bench
  bench_pattern.cpp
)
target_link_libraries(tentacles_bench PRIVATE tentacles::tentacles benchmark::benchmark benchmark::benchmark_main)
