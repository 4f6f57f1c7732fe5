add_executable(tentacles_cli
  main.cpp
  cli_common.cpp
  pattern_command.cpp
  plan_command.cpp
  model_options.cpp
  simulate_command.cpp
  demo_command.cpp
  sweep_command.cpp
  corridor_command.cpp
  safety_command.cpp
  progress.cpp
)
set_target_properties(tentacles_cli PROPERTIES OUTPUT_NAME tentacles)
target_link_libraries(tentacles_cli PRIVATE tentacles::tentacles tentacles::io tentacles::plot CLI11::CLI11 fmt::fmt)
target_compile_options(tentacles_cli PRIVATE -Wall -Wextra -Wpedantic)
install(TARGETS tentacles_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
