#pragma once

#include <CLI/CLI.hpp>

namespace tentacles::cli {

// Each subcommand registers its options and a callback that throws UsageError (or a core InvalidArgument) on
// bad input. main() turns those into one error line and an exit code.
void add_pattern_command(CLI::App& app, int& exit_code);
void add_plan_command(CLI::App& app, int& exit_code);
void add_simulate_command(CLI::App& app, int& exit_code);
void add_demo_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);
void add_corridor_command(CLI::App& app, int& exit_code);
void add_safety_command(CLI::App& app, int& exit_code);

}  // namespace tentacles::cli
