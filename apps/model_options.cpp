#include "model_options.hpp"

#include <fmt/format.h>

#include <vector>

#include "cli_common.hpp"
#include "work_bounds.hpp"

namespace tentacles::cli {

namespace {

// The realistic model's effects: the option is the field's name.
struct Effect {
  const char* field;
  const char* old_option;  // the option's spelling before the library's vocabulary
  double RobotModelParams::*value;
  const char* help;
};

constexpr Effect kEffects[] = {
    {"command_latency", "--latency", &RobotModelParams::command_latency, "command latency [s]"},
    {"motor_time_constant", "--motor-lag", &RobotModelParams::motor_time_constant,
     "first-order wheel time constant [s]"},
    {"wheel_acceleration_limit", "--wheel-accel", &RobotModelParams::wheel_acceleration_limit,
     "wheel acceleration limit, 0 = none [m/s²]"},
    {"max_acceleration", "--accel", &RobotModelParams::max_acceleration,
     "acceleration limit of the speed, 0 = none [m/s²]"},
    {"max_deceleration", "--braking", &RobotModelParams::max_deceleration,
     "braking limit of the speed, 0 = none [m/s²]"},
    {"wheel_speed_noise", "--wheel-noise", &RobotModelParams::wheel_speed_noise,
     "wheel speed noise, standard deviation [m/s]"},
};

std::string option_of(std::string_view field) {
  std::string option = "--" + std::string(field);
  for (char& c : option)
    if (c == '_') c = '-';
  return option;
}

}  // namespace

void add_model_effect_options(CLI::App& command, RobotModelParams& params) {
  for (const Effect& effect : kEffects) {
    const std::string option = option_of(effect.field);
    command.add_option(option + "," + effect.old_option, params.*effect.value, effect.help)
        ->transform(number_in(option))
        ->capture_default_str();
  }
}

void add_model_options(CLI::App& command, ModelOptions& o) {
  command
      .add_option("--robot-model", o.kind, "thesis: yaw rate slews at α; realistic: plus the effects below")
      ->check(CLI::IsMember({"thesis", "realistic"}))
      ->capture_default_str();
  add_model_effect_options(command, o.params);
  for (const Effect& effect : kEffects)
    command.get_option(option_of(effect.field))->description(std::string("realistic: ") + effect.help);
  command.add_option("--noise-seed", o.params.noise_seed, "realistic: seed of the noise")
      ->transform(seed_number("--noise-seed"))
      ->capture_default_str();
  command.add_option("--control-rate", o.control_rate, "commands per second [Hz]")
      ->transform(number_in("--control-rate", kControlRates))
      ->capture_default_str();
}

void validate_model(const RobotModelParams& model) {
  std::vector<std::string> options;
  for (const Effect& effect : kEffects) options.push_back(option_of(effect.field));
  std::vector<std::pair<std::string_view, std::string_view>> names;
  for (std::size_t i = 0; i < options.size(); ++i) names.emplace_back(kEffects[i].field, options[i]);
  naming_options(names, [&] { validate(model); });
}

RobotModelParams robot_model(const ModelOptions& o) {
  RobotModelParams p = o.params;
  p.kind = parse_robot_model(o.kind);
  if (p.kind != RobotModelKind::realistic) {
    std::string options;
    bool set = false;
    for (std::size_t i = 0; i < std::size(kEffects); ++i) {
      set = set || p.*kEffects[i].value != 0.0;
      options += (i == 0 ? "" : i + 1 == std::size(kEffects) ? " and " : ", ") + option_of(kEffects[i].field);
    }
    if (set) throw UsageError(options + " need --robot-model realistic");
  }
  validate_model(p);
  return p;
}

ExecutionParams execution_params(double control_rate, double max_speed, double resolution,
                                 std::string_view resolution_source) {
  ExecutionParams e;
  e.control_rate = control_rate;
  e.substeps = recorded_substeps(max_speed, control_rate, resolution, resolution_source);
  return e;
}

}  // namespace tentacles::cli
