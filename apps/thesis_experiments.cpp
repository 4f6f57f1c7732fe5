#include "thesis_experiments.hpp"

#include <fmt/format.h>

#include <map>
#include <stdexcept>
#include <utility>

#include "model_options.hpp"
#include "planning_options.hpp"

namespace tentacles::cli {

DemoSetting demo_setting(std::uint64_t seed) {
  DemoSetting setting;
  setting.map_params.seed = seed;
  setting.world = std::make_shared<const World>(random_obstacle_world(
      setting.map_params, {{setting.start.pose.x, setting.start.pose.y}, setting.destination}));
  return setting;
}

PlannerConfig demo_planner_config(PlannerConfig base, int k, Method method, const LoopParams& loop) {
  base.speed_set = k;
  base.method = method;
  base.control_period = 1.0 / loop.closed_loop.control_rate;
  return base;
}

ExecutionParams demo_execution(const Planner& planner, const DemoSetting& setting, const LoopParams& loop) {
  return execution_params(loop.closed_loop.control_rate, planner.speed_set().speed(),
                          setting.map_params.resolution, "demo map");
}

Run drive_demo_open_loop(const Planner& planner, const DemoSetting& setting, const RobotModelParams& model,
                         const LoopParams& loop) {
  return plan_and_drive(planner, setting.start, setting.destination, model,
                        demo_execution(planner, setting, loop));
}

std::optional<std::string> thesis_demo_deviation(int k, Method method) {
  static const std::map<std::pair<int, Method>, std::string> kThesis = {
      {{0, Method::modified}, "~0.1"}, {{0, Method::classic}, "~0.9"}, {{4, Method::modified}, "~0.4"},
      {{4, Method::classic}, "~0.9"},  {{8, Method::modified}, "0.3"}, {{8, Method::classic}, "4"}};
  const auto found = kThesis.find({k, method});
  if (found == kThesis.end()) return std::nullopt;
  return found->second;
}

RobotModelParams corridor_model() {
  return {.kind = RobotModelKind::realistic,
          .command_latency = 0.05,
          .motor_time_constant = 0.1,
          .wheel_speed_noise = 0.01};
}

io::Scenario corridor_scenario(const std::string& path) {
  io::Scenario scenario = io::read_scenario(path);
  scenario.planner.control_period = 1.0 / kDefaultControlRate;
  return scenario;
}

Run drive_corridor_open_loop(const Planner& planner, const io::Scenario& scenario, RobotModelParams model,
                             std::uint64_t seed, int test, const ExecutionParams& execution) {
  model.noise_seed = seed + static_cast<std::uint64_t>(test) - 1;
  Run run = plan_and_drive(planner, scenario.start, scenario.destination, model, execution);
  if (run.plan.status != PlanStatus::arrived)
    throw std::runtime_error(fmt::format("{}: the {} plan did not arrive: {}", scenario.path.string(),
                                         to_string(planner.config().method), run.plan.message));
  return run;
}

}  // namespace tentacles::cli
