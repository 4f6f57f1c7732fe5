#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <string_view>

#include "cli_common.hpp"
#include "tentacles/execution.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles::cli {

/// The robot-model options that simulate and sweep share.
struct ModelOptions {
  std::string model = "thesis";
  double latency = 0.0;
  double motor_lag = 0.0;
  double wheel_acceleration = 0.0;
  double acceleration = 0.0;  // of the speed [m/s²], 0 = none
  double braking = 0.0;       // of the speed [m/s²], 0 = none
  double wheel_noise = 0.0;
  std::uint64_t noise_seed = 1;
  double control_rate = 30.0;
};

/// Commands per second [Hz]: a slower controller would stretch each tentacle to whole periods of seconds, a
/// faster one records more than a run can hold.
inline constexpr double kMinControlRate = 1.0, kMaxControlRate = 1000.0;
inline constexpr Range kControlRates{kMinControlRate, kMaxControlRate, false, false, "Hz"};

void add_model_options(CLI::App& command, ModelOptions& options);

/// The model's parameters for a robot of this track width and a planner of this α; throws UsageError naming
/// the option of a bad value.
RobotModelParams robot_model(const ModelOptions& options, double track_width, double rotational_acceleration);

/// The control rate, and enough recorded poses per tick for the fastest speed on a map of this resolution
/// (which came from `resolution_source`, named if it is too fine).
ExecutionParams execution_params(const ModelOptions& options, double max_speed, double resolution,
                                 std::string_view resolution_source);

/// The core's names of the realistic model's fields, and the options that set them.
void validate_model(const RobotModelParams& model, std::string_view latency_option = "--latency",
                    std::string_view motor_lag_option = "--motor-lag",
                    std::string_view wheel_noise_option = "--wheel-noise");

}  // namespace tentacles::cli
