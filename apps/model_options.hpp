#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>

#include "cli_common.hpp"
#include "planning_options.hpp"
#include "tentacles/execution.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles::cli {

/// The robot-model options that simulate, sweep and corridor share. Each effect's option is its
/// RobotModelParams field's name (`--command-latency` sets command_latency), the library's vocabulary; the
/// old spellings (`--latency`, `--motor-lag`, `--wheel-accel`, `--accel`, `--braking`, `--wheel-noise`) still
/// work.
struct ModelOptions {
  std::string kind = "thesis";  // --robot-model: RobotModelParams::kind
  RobotModelParams params;      // the realistic effects and the noise seed
  double control_rate = kDefaultControlRate;
};

/// Commands per second [Hz]: a slower controller would stretch each tentacle to whole periods of seconds, a
/// faster one records more than a run can hold.
inline constexpr double kMinControlRate = 1.0, kMaxControlRate = 1000.0;
inline constexpr Range kControlRates{kMinControlRate, kMaxControlRate, false, false, "Hz"};

/// --robot-model, the realistic effects (add_model_effect_options), --noise-seed and --control-rate.
void add_model_options(CLI::App& command, ModelOptions& options);

/// The realistic model's effects alone, one option per field of `params`, defaulting to its values.
void add_model_effect_options(CLI::App& command, RobotModelParams& params);

/// The model's parameters; throws UsageError naming the option of a bad value, or the effects set on the
/// thesis model.
RobotModelParams robot_model(const ModelOptions& options);

/// How an experiment's runs are driven: the controller at `control_rate`, and enough recorded poses per tick
/// (cell_substeps(), at most kMaxSubsteps) for the fastest speed on a map of this resolution (which came from
/// `resolution_source`, named if it is too fine).
ExecutionParams execution_params(double control_rate, double max_speed, double resolution,
                                 std::string_view resolution_source);

/// validate(model), its messages naming the option of each field.
void validate_model(const RobotModelParams& model);

}  // namespace tentacles::cli
