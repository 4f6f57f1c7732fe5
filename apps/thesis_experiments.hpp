#pragma once

// The settings of the thesis's chapter 6 and 7 experiments, as `demo`, `corridor` and `figures` run them: one
// definition, so that the figures are made by the same code as the commands.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "tentacles/experiment.hpp"
#include "tentacles/io/scenario.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/replanning.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles/world.hpp"

namespace tentacles::cli {

/// The chapter 6 setting: one seeded random map, 100 x 100 m at 50 cells/m, start (20, 25) heading east,
/// destination (65, 55).
struct DemoSetting {
  RandomMapParams map_params;
  MotionState start{{20.0, 25.0, 0.0}, 0.0};
  Vec2 destination{65.0, 55.0};
  std::shared_ptr<const World> world;
};
DemoSetting demo_setting(std::uint64_t seed);

/// The demo drives each chain by the thesis's model and by the realistic one at its documented figures,
/// seeded by the map's seed.
struct DemoModels {
  RobotModelParams thesis;
  RobotModelParams realistic = documented_realistic_model();
  explicit DemoModels(std::uint64_t seed) { realistic.noise_seed = seed; }
};

/// The planner settings of one demo case: the thesis's, at speed set `k` with `method`, tentacle lengths in
/// whole periods of the loop's control rate.
PlannerConfig demo_planner_config(PlannerConfig base, int k, Method method, const LoopParams& loop);

/// How a demo case is driven: at the loop's control rate, enough poses per tick for the map's cells.
ExecutionParams demo_execution(const Planner& planner, const DemoSetting& setting, const LoopParams& loop);

/// One demo case planned once and driven open loop by `model` (the chapter 6 experiment).
Run drive_demo_open_loop(const Planner& planner, const DemoSetting& setting, const RobotModelParams& model,
                         const LoopParams& loop);

/// The thesis's biggest deviation of a demo case, as its text gives it (spec §9); empty when it has none.
std::optional<std::string> thesis_demo_deviation(int k, Method method);

/// The realistic model of the thesis's corridor runs: latency 0.05 s, motor lag 0.1 s, wheel speed noise 0.01
/// m/s.
RobotModelParams corridor_model();

/// Thesis Table 7.1: the biggest deviations [m] of tests 1-4 on Norma in its LIDAR-mapped corridor at 0.25
/// m/s.
inline constexpr double kThesisCorridorClassic[4] = {0.35, 0.40, 0.37, 0.42};
inline constexpr double kThesisCorridorModified[4] = {0.20, 0.18, 0.22, 0.24};

/// The corridor scenario as `corridor` runs it: the thesis's chair's controller (30 Hz).
io::Scenario corridor_scenario(const std::string& path);

/// Corridor test `test` (1, 2, ...) driven open loop by `model`, its noise seed `seed + test - 1`; throws
/// std::runtime_error naming the scenario when the plan does not arrive.
Run drive_corridor_open_loop(const Planner& planner, const io::Scenario& scenario, RobotModelParams model,
                             std::uint64_t seed, int test, const ExecutionParams& execution);

}  // namespace tentacles::cli
