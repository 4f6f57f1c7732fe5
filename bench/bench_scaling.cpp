// How the planning step's cost grows: with the map's resolution, the tentacles per set, the tentacles' length
// (the speed set) and the footprint's size. All on the Fig. 6.2 world (seed 62), fast path, Norma unless
// scaled; the second argument `all` is 0 for the default step (CandidateChecks::until_chosen) and 1 for every
// candidate checked (CandidateChecks::all, the whole work of a step).

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "tentacles/planner.hpp"

namespace {

using namespace tentacles;

std::shared_ptr<const CollisionMap> fig6_2_at(double cells_per_metre) {
  static std::mutex mutex;
  static std::map<double, std::shared_ptr<const CollisionMap>> cache;
  std::lock_guard lock(mutex);
  auto& map = cache[cells_per_metre];
  if (!map) {
    RandomMapParams params;
    params.seed = 62;
    params.resolution = 1.0 / cells_per_metre;
    map = std::make_shared<const CollisionMap>(
        std::make_shared<const World>(random_obstacle_world(params, {{20.0, 25.0}, {65.0, 55.0}})));
  }
  return map;
}

PlannerConfig config_for(const benchmark::State& state) {
  PlannerConfig config;
  config.candidate_checks = state.range(1) ? CandidateChecks::all : CandidateChecks::until_chosen;
  return config;
}

void run_step(benchmark::State& state, const Planner& planner) {
  int feasible = 0, checked = 0;
  for (auto _ : state) {
    const StepResult step = planner.step({{20.0, 25.0, 0.6}, 0.0}, {65.0, 55.0}, 1.0, 0.0);
    feasible = step.tally.feasible;
    checked = static_cast<int>(step.tentacles.size()) - step.unchecked;
    benchmark::DoNotOptimize(feasible);
  }
  state.counters["checked"] = checked;
  state.counters["feasible"] = feasible;
}

void BM_StepByResolution(benchmark::State& state) {
  const Planner planner(fig6_2_at(static_cast<double>(state.range(0))), simulated_norma(), config_for(state));
  run_step(state, planner);
}
BENCHMARK(BM_StepByResolution)
    ->ArgsProduct({{10, 20, 50, 100}, {0, 1}})
    ->ArgNames({"cells_per_m", "all"})
    ->Unit(benchmark::kMicrosecond);

void BM_StepByTentacleCount(benchmark::State& state) {
  PlannerConfig config = config_for(state);
  const int count = static_cast<int>(state.range(0));
  config.pattern.tentacles_per_set = count;
  // Keep the pattern's span: the widest tentacle stays ρ^40 R_k wide whatever the count.
  config.pattern.radius_growth = std::pow(1.15, 40.0 / ((count - 1) / 2));
  const Planner planner(fig6_2_at(50.0), simulated_norma(), config);
  run_step(state, planner);
}
BENCHMARK(BM_StepByTentacleCount)
    ->ArgsProduct({{21, 41, 81, 161}, {0, 1}})
    ->ArgNames({"tentacles", "all"})
    ->Unit(benchmark::kMicrosecond);

void BM_StepBySpeedSet(benchmark::State& state) {
  PlannerConfig config = config_for(state);
  config.speed_set = static_cast<int>(state.range(0));
  const Planner planner(fig6_2_at(50.0), simulated_norma(), config);
  run_step(state, planner);
}
BENCHMARK(BM_StepBySpeedSet)
    ->ArgsProduct({{0, 4, 8, 12}, {0, 1}})
    ->ArgNames({"set", "all"})
    ->Unit(benchmark::kMicrosecond);

void BM_StepByFootprint(benchmark::State& state) {
  const double scale = static_cast<double>(state.range(0)) / 100.0;
  Robot robot = scale == 0.0 ? point_robot() : simulated_norma();
  if (scale > 0.0) robot.footprint = rectangle_footprint(0.915 * scale, 0.635 * scale);
  const Planner planner(fig6_2_at(50.0), robot, config_for(state));
  run_step(state, planner);
}
BENCHMARK(BM_StepByFootprint)
    ->ArgsProduct({{0, 50, 100, 200, 400}, {0, 1}})
    ->ArgNames({"percent_of_norma", "all"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
