# The tool's commands as a library, so that the command_line fuzz target (fuzz/) can run them in-process; the
# executable adds main(), which turns signals into a clean stop.
add_library(tentacles_cli_commands STATIC
  cli.cpp
  cli_common.cpp
  pattern_command.cpp
  plan_command.cpp
  model_options.cpp
  planning_options.cpp
  loop_options.cpp
  crowd_options.cpp
  work_bounds.cpp
  simulate_command.cpp
  demo_command.cpp
  sweep_command.cpp
  corridor_command.cpp
  safety_command.cpp
  bench_nav_command.cpp
  figures_command.cpp
  thesis_experiments.cpp
  progress.cpp
)
target_include_directories(tentacles_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tentacles_cli_commands PUBLIC tentacles::tentacles tentacles::io tentacles::plot CLI11::CLI11
                      fmt::fmt)
target_compile_options(tentacles_cli_commands PRIVATE -Wall -Wextra -Wpedantic)

add_executable(tentacles_cli main.cpp)
set_target_properties(tentacles_cli PROPERTIES OUTPUT_NAME tentacles)
target_link_libraries(tentacles_cli PRIVATE tentacles_cli_commands)
target_compile_options(tentacles_cli PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS tentacles_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
