#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "tentacles/execution.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles::cli {

/// The robot-model options that simulate and sweep share.
struct ModelOptions {
  std::string model = "thesis";
  double latency = 0.0;
  double motor_lag = 0.0;
  double wheel_acceleration = 0.0;
  double wheel_noise = 0.0;
  std::uint64_t noise_seed = 1;
  double control_rate = 30.0;
};

void add_model_options(CLI::App& command, ModelOptions& options);

/// The model's parameters for a robot of this track width and a planner of this α; throws on bad values.
RobotModelParams robot_model(const ModelOptions& options, double track_width, double rotational_acceleration);
ExecutionParams execution_params(const ModelOptions& options, double max_speed, double resolution);

}  // namespace tentacles::cli
