#pragma once

#include <CLI/CLI.hpp>

#include "cli_common.hpp"

namespace tentacles::cli {

// Each subcommand registers its options and a callback that throws UsageError (or a core InvalidArgument) on
// bad input and leaves its exit code in the context. run_cli() turns those into one error line and an exit
// code.
void add_pattern_command(CLI::App& app, Context& context);
void add_plan_command(CLI::App& app, Context& context);
void add_simulate_command(CLI::App& app, Context& context);
void add_demo_command(CLI::App& app, Context& context);
void add_sweep_command(CLI::App& app, Context& context);
void add_corridor_command(CLI::App& app, Context& context);
void add_safety_command(CLI::App& app, Context& context);
void add_bench_nav_command(CLI::App& app, Context& context);
void add_figures_command(CLI::App& app, Context& context);

}  // namespace tentacles::cli
