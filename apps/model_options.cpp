#include "model_options.hpp"

#include "cli_common.hpp"
#include "work_bounds.hpp"

namespace tentacles::cli {

void add_model_options(CLI::App& command, ModelOptions& o) {
  command
      .add_option("--robot-model", o.model, "thesis: yaw rate slews at α; realistic: plus the effects below")
      ->check(CLI::IsMember({"thesis", "realistic"}))
      ->capture_default_str();
  command.add_option("--latency", o.latency, "realistic: command latency [s]")
      ->transform(number_in("--latency"))
      ->capture_default_str();
  command.add_option("--motor-lag", o.motor_lag, "realistic: first-order wheel time constant [s]")
      ->transform(number_in("--motor-lag"))
      ->capture_default_str();
  command
      .add_option("--wheel-accel", o.wheel_acceleration,
                  "realistic: wheel acceleration limit, 0 = none [m/s²]")
      ->transform(number_in("--wheel-accel"))
      ->capture_default_str();
  command
      .add_option("--accel", o.acceleration, "realistic: acceleration limit of the speed, 0 = none [m/s²]")
      ->transform(number_in("--accel"))
      ->capture_default_str();
  command.add_option("--braking", o.braking, "realistic: braking limit of the speed, 0 = none [m/s²]")
      ->transform(number_in("--braking"))
      ->capture_default_str();
  command
      .add_option("--wheel-noise", o.wheel_noise, "realistic: wheel speed noise, standard deviation [m/s]")
      ->transform(number_in("--wheel-noise"))
      ->capture_default_str();
  command.add_option("--noise-seed", o.noise_seed, "realistic: seed of the noise")
      ->transform(seed_number("--noise-seed"))
      ->capture_default_str();
  command.add_option("--control-rate", o.control_rate, "commands per second [Hz]")
      ->transform(number_in("--control-rate", kControlRates))
      ->capture_default_str();
}

void validate_model(const RobotModelParams& model, std::string_view latency_option,
                    std::string_view motor_lag_option, std::string_view wheel_noise_option) {
  naming_options({{"command_latency", latency_option},
                  {"motor_time_constant", motor_lag_option},
                  {"wheel_acceleration_limit", "--wheel-accel"},
                  {"max_acceleration", "--accel"},
                  {"max_deceleration", "--braking"},
                  {"wheel_speed_noise", wheel_noise_option}},
                 [&] { validate(model); });
}

RobotModelParams robot_model(const ModelOptions& o, double track_width, double rotational_acceleration) {
  RobotModelParams p;
  p.kind = parse_robot_model(o.model);
  p.track_width = track_width;
  p.rotational_acceleration = rotational_acceleration;
  const bool realistic = p.kind == RobotModelKind::realistic;
  if (!realistic && (o.latency != 0.0 || o.motor_lag != 0.0 || o.wheel_acceleration != 0.0 ||
                     o.wheel_noise != 0.0 || o.acceleration != 0.0 || o.braking != 0.0))
    throw UsageError(
        "--latency, --motor-lag, --wheel-accel, --accel, --braking and --wheel-noise need --robot-model "
        "realistic");
  p.command_latency = o.latency;
  p.motor_time_constant = o.motor_lag;
  p.wheel_acceleration_limit = o.wheel_acceleration;
  p.max_acceleration = o.acceleration;
  p.max_deceleration = o.braking;
  p.wheel_speed_noise = o.wheel_noise;
  p.seed = o.noise_seed;
  validate_model(p);
  return p;
}

ExecutionParams execution_params(const ModelOptions& o, double max_speed, double resolution,
                                 std::string_view resolution_source) {
  ExecutionParams e;
  e.control_rate = o.control_rate;
  e.substeps = recorded_substeps(max_speed, o.control_rate, resolution, resolution_source);
  return e;
}

}  // namespace tentacles::cli
