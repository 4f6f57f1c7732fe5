#include "model_options.hpp"

#include <cmath>

#include "cli_common.hpp"

namespace tentacles::cli {

void add_model_options(CLI::App& command, ModelOptions& o) {
  command
      .add_option("--robot-model", o.model, "thesis: yaw rate slews at α; realistic: plus the effects below")
      ->check(CLI::IsMember({"thesis", "realistic"}))
      ->capture_default_str();
  command.add_option("--latency", o.latency, "realistic: command latency [s]")
      ->check(finite_number())
      ->capture_default_str();
  command.add_option("--motor-lag", o.motor_lag, "realistic: first-order wheel time constant [s]")
      ->check(finite_number())
      ->capture_default_str();
  command
      .add_option("--wheel-accel", o.wheel_acceleration,
                  "realistic: wheel acceleration limit, 0 = none [m/s²]")
      ->check(finite_number())
      ->capture_default_str();
  command
      .add_option("--wheel-noise", o.wheel_noise, "realistic: wheel speed noise, standard deviation [m/s]")
      ->check(finite_number())
      ->capture_default_str();
  command.add_option("--noise-seed", o.noise_seed, "realistic: seed of the noise")->capture_default_str();
  command.add_option("--control-rate", o.control_rate, "commands per second [Hz]")
      ->check(finite_number())
      ->capture_default_str();
}

namespace {

void check_control_rate(double rate) {
  if (!(rate > 0.0 && rate <= 1000.0))
    throw UsageError("--control-rate = " + std::to_string(rate) + ": must be in (0, 1000] Hz");
}

}  // namespace

RobotModelParams robot_model(const ModelOptions& o, double track_width, double rotational_acceleration) {
  check_control_rate(o.control_rate);
  RobotModelParams p;
  p.kind = parse_robot_model(o.model);
  p.track_width = track_width;
  p.rotational_acceleration = rotational_acceleration;
  const bool realistic = p.kind == RobotModelKind::realistic;
  if (!realistic &&
      (o.latency != 0.0 || o.motor_lag != 0.0 || o.wheel_acceleration != 0.0 || o.wheel_noise != 0.0))
    throw UsageError("--latency, --motor-lag, --wheel-accel and --wheel-noise need --robot-model realistic");
  p.command_latency = o.latency;
  p.motor_time_constant = o.motor_lag;
  p.wheel_acceleration_limit = o.wheel_acceleration;
  p.wheel_speed_noise = o.wheel_noise;
  p.seed = o.noise_seed;
  validate(p);
  return p;
}

ExecutionParams execution_params(const ModelOptions& o, double max_speed, double resolution) {
  ExecutionParams e;
  check_control_rate(o.control_rate);
  e.control_rate = o.control_rate;
  // Record the true path finely enough that its collision check cannot step over a cell.
  e.substeps = std::max(1, static_cast<int>(std::ceil(max_speed / o.control_rate / (0.5 * resolution))));
  return e;
}

}  // namespace tentacles::cli
