#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "tentacles/replanning.hpp"

namespace tentacles::cli {

/// The loop-mode options that simulate, demo, sweep and corridor share.
struct LoopOptions {
  std::string loop = "open";
  std::optional<double> replan_rate;       // [Hz], receding only
  std::optional<double> replan_deviation;  // [m], replan-on-deviation only
};

inline constexpr double kDefaultReplanRate = 10.0;       // [Hz], as the ROS node's
inline constexpr double kDefaultReplanDeviation = 0.25;  // [m]

/// --loop open|receding|replan-on-deviation, --replan-rate HZ, --replan-deviation M.
void add_loop_options(CLI::App& command, LoopOptions& options);

/// The loop's parameters at this control rate; throws UsageError naming the option of a bad value (a replan
/// rate that is not the control rate divided by a whole number of ticks, an option that the mode does not
/// use).
LoopParams loop_params(const LoopOptions& options, double control_rate);

/// The exit code of a run: 0 arrived, 6 arrived but the footprint collided on the way, 3 destination invalid,
/// 4 blocked, 5 any other end short of the goal.
int exit_code_for(const LoopRun& run);

/// "open", "receding" or "replan-on-deviation", as --loop spells it.
std::string loop_option_name(LoopMode mode);

}  // namespace tentacles::cli
