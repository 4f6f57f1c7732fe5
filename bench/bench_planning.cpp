// The planning step on three worlds, the fast path against the straightforward reference in the same binary,
// and the preparation of a map for collision checks. For each <scenario>:
// - BM_PlanningStep/<scenario>: the step as a control loop runs it (the library's defaults: fast checks, in
//   order of cost, stopping at the chosen tentacle);
// - BM_PlanningStepAllVerdicts/<scenario>: fast checks of every candidate (pictures, markers, counts);
// - BM_PlanningStepReference/<scenario>: the straightforward step, the exact footprint against the grid at
//   every sample of every candidate (CheckMode::reference, CandidateChecks::all).
// All three choose the same tentacle (the `chosen` counter; over many states, `chosen_sum`).
//
// BM_PlanningStep/barn is issue 13's target 7 (at most 100 us median, at least 20x faster than
// BM_PlanningStepReference/barn): the step as `tentacles bench-nav --suite barn` takes it, with its settings
// (nav_settings(), shared with the command: the Jackal padded, the route critic with its wall cost, speed
// sets 1 and 2), over states deep in BARN's clutter recorded from seeded closed-loop runs of bench-nav's
// tasks, regenerated here when the benchmark starts. Its time is the mean over those states of one step.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_nav_settings.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/experiment.hpp"
#include "tentacles/io/map_server.hpp"
#include "tentacles/io/nav_tasks.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/route_critic.hpp"
#include "tentacles/speed_set.hpp"

namespace {

using namespace tentacles;

struct BenchScenario {
  std::shared_ptr<const CollisionMap> map;
  MotionState start;
  Vec2 destination;
  PlannerConfig config;
  Robot robot = simulated_norma();
};

const std::filesystem::path kBenchmarks = TENTACLES_BENCHMARKS_DIR;

// Thesis Fig. 6.2: 100 x 100 m at 50 cells/m, ten obstacles, start (20, 25), destination (65, 55), set 0.
const BenchScenario& fig6_2() {
  static const BenchScenario scenario = [] {
    RandomMapParams params;
    params.seed = 62;
    auto world = std::make_shared<const World>(random_obstacle_world(params, {{20.0, 25.0}, {65.0, 55.0}}));
    return BenchScenario{
        std::make_shared<const CollisionMap>(world), {{20.0, 25.0, 0.6}, 0.0}, {65.0, 55.0}, {}};
  }();
  return scenario;
}

// The wheelchair-scale pattern (a tenth of the car-sized lengths) on map_server maps.
BenchScenario from_map(const std::filesystem::path& yaml, MotionState start, Vec2 destination) {
  auto world = std::make_shared<World>();
  world->grid = io::load_map_server(yaml);
  PlannerConfig config;
  config.pattern.length_scale = 0.1;
  config.arrival_tolerance = 0.5;
  return {std::make_shared<const CollisionMap>(world), start, destination, config};
}

// BARN world 150 (of 0..299, easy to hard): its task starts at (-2.25, 3.0) heading north, goal 10 m ahead;
// the thesis's planner (euclidean d_g, the chair's footprint, set 0) from that start.
const BenchScenario& barn_euclidean() {
  static const BenchScenario scenario =
      from_map(kBenchmarks / "barn/maps/world_150.yaml", {{-2.25, 3.0, 1.5708}, 0.0}, {-2.25, 13.0});
  return scenario;
}

// One planning step as a closed loop asked for it.
struct RecordedStep {
  MotionState state;
  double zoom = 1.0;
  double travelled_length = 0.0;  // [m]
};

// A critic of weight 0 that scores nothing and keeps each step's state: every step scores every candidate
// first, so it sees every step. It adds 0 to each cost, so the run is the one that bench-nav drives. Not
// thread-safe: one run at a time.
class StepRecorder final : public Critic {
 public:
  std::string_view name() const override { return "step_recorder"; }
  double score(const StepContext& context, const CandidateView& candidate) const override {
    const RecordedStep step{candidate.tentacle->start(), context.zoom, context.travelled_length};
    // A step at the faster set and then at its own set plans from the same state: it is one step.
    const bool same = !steps.empty() && steps.back().zoom == step.zoom &&
                      steps.back().travelled_length == step.travelled_length &&
                      steps.back().state.pose.x == step.state.pose.x &&
                      steps.back().state.pose.y == step.state.pose.y &&
                      steps.back().state.pose.theta == step.state.pose.theta &&
                      steps.back().state.yaw_rate == step.state.yaw_rate;
    if (!same) steps.push_back(step);
    return 0.0;
  }
  mutable std::vector<RecordedStep> steps;
};

// The critics that Planner builds for `config` (heuristic route: a RouteCritic in place of d_g), and the
// recorder.
std::vector<WeightedCritic> recording_critics(const PlannerConfig& config,
                                              const std::shared_ptr<StepRecorder>& recorder) {
  if (config.heuristic != Heuristic::route || config.clearance_weight > 0.0 || config.method == Method::dwa)
    throw std::logic_error("bench: nav_settings() changed its critics; record with Planner's own");
  std::vector<WeightedCritic> critics = thesis_critics(config.goal_weight, config.time_weight);
  critics[0].critic = std::make_shared<RouteCritic>();
  critics.push_back({recorder, 0.0});
  return critics;
}

// BARN's clutter as bench-nav drives it: on each of these worlds (of 0..299, easy to hard), bench-nav's task
// driven in closed loop on the realistic model with its seed (sweep_map_seed(1, k), as --seed 1 gives it),
// and from its planning steps those where the planned footprint is within kClutterClearance of an obstacle
// (not the start, which is in the open), kStatesPerWorld of them evenly spaced in time.
constexpr int kBarnWorlds[] = {30, 90, 150, 210, 270, 299};
constexpr int kStatesPerWorld = 8;
constexpr double kClutterClearance = 0.3;  // [m]
constexpr int kBarnStates = static_cast<int>(std::size(kBarnWorlds)) * kStatesPerWorld;

struct BarnWorld {
  std::shared_ptr<const CollisionMap> map;
  Vec2 goal;
  std::vector<RecordedStep> steps;
};

struct BarnStates {
  cli::NavSettings settings;
  std::vector<BarnWorld> worlds;
};

const BarnStates& barn_states() {
  static const BarnStates states = [] {
    BarnStates out;
    cli::BenchNavOptions options;
    options.suite = "barn";
    const io::NavSuite suite = io::read_nav_suite(kBenchmarks / "barn");
    out.settings = cli::nav_settings(options, suite.layout);
    const cli::NavSettings& s = out.settings;
    for (const int k : kBarnWorlds) {
      const io::NavTask& task = suite.tasks.at(static_cast<std::size_t>(k));
      auto world = std::make_shared<World>();
      world->grid = io::load_map_server(task.map);
      auto map = std::make_shared<const CollisionMap>(std::move(world));
      auto recorder = std::make_shared<StepRecorder>();
      const Planner planner(map, s.planned, s.planner, recording_critics(s.planner, recorder));
      const CollisionChecker truth(map, s.robot);
      ClosedLoopParams loop = s.loop;
      loop.time_limit = s.rules.time_limit;
      RobotModelParams model = s.model;
      model.noise_seed = sweep_map_seed(options.seed, k);
      drive_closed_loop(planner, truth, {task.start, 0.0}, task.goal, model, loop);
      std::vector<RecordedStep> clutter;
      for (std::size_t i = 1; i < recorder->steps.size(); ++i)
        if (planner.checker().clearance(recorder->steps[i].state.pose) < kClutterClearance)
          clutter.push_back(recorder->steps[i]);
      if (clutter.size() < kStatesPerWorld)
        throw std::runtime_error("bench: BARN world " + std::to_string(k) + " has " +
                                 std::to_string(clutter.size()) + " planning steps in its clutter");
      BarnWorld picked{map, task.goal, {}};
      const std::size_t n = kStatesPerWorld;
      for (std::size_t i = 0; i < n; ++i)
        picked.steps.push_back(clutter[(2 * i + 1) * clutter.size() / (2 * n)]);
      out.worlds.push_back(std::move(picked));
    }
    return out;
  }();
  return states;
}

// BM_PlanningStep/barn and its reference: an iteration is one step, the iterations whole rounds over the
// states, so the time is a step's mean over them.
void barn_planning_step(benchmark::State& state, CheckMode mode, CandidateChecks checks) {
  const BarnStates* barn = nullptr;
  try {
    barn = &barn_states();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  PlannerConfig config = barn->settings.planner;
  config.check_mode = mode;
  config.candidate_checks = checks;
  std::vector<std::unique_ptr<const Planner>> planners;
  struct Planned {
    const Planner* planner;
    Vec2 goal;
    RecordedStep step;
  };
  std::vector<Planned> steps;
  for (const BarnWorld& world : barn->worlds) {
    planners.push_back(std::make_unique<const Planner>(world.map, barn->settings.planned, config));
    planners.back()->route(world.goal);  // a route is built once per goal, before the loop's first step
    for (const RecordedStep& step : world.steps) steps.push_back({planners.back().get(), world.goal, step});
  }
  double chosen_sum = 0, chosen = 0, checked = 0;
  // In batches of one round over the states, so that the iterations are whole rounds.
  while (state.KeepRunningBatch(kBarnStates)) {
    for (const Planned& planned : steps) {
      const StepResult step = planned.planner->step(planned.step.state, planned.goal, planned.step.zoom,
                                                    planned.step.travelled_length);
      chosen_sum += step.chosen.value_or(-1);
      chosen += step.chosen.has_value();
      checked += static_cast<double>(step.tentacles.size()) - step.unchecked;
      benchmark::DoNotOptimize(chosen_sum);
    }
  }
  // Per round over the states.
  const double rounds = static_cast<double>(state.iterations()) / kBarnStates;
  state.counters["states"] = kBarnStates;
  state.counters["chosen"] = chosen / rounds;
  state.counters["chosen_sum"] = chosen_sum / rounds;
  state.counters["checked"] = checked / static_cast<double>(state.iterations());
}

// MRPB office02, its first task.
const BenchScenario& mrpb_office() {
  static const BenchScenario scenario =
      from_map(kBenchmarks / "mrpb/office02/map.yaml", {{-12.547, 8.542, 0.0}, 0.0}, {13.059, 1.702});
  return scenario;
}

void planning_step(benchmark::State& state, const BenchScenario& (*make)(), CheckMode mode,
                   CandidateChecks checks) {
  const BenchScenario* scenario = nullptr;
  try {
    scenario = &make();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  PlannerConfig config = scenario->config;
  config.check_mode = mode;
  config.candidate_checks = checks;
  const Planner planner(scenario->map, scenario->robot, config);
  planner.route(scenario->destination);  // a route is built once per goal, before the loop's first step
  int chosen = -1, feasible = 0, checked = 0;
  for (auto _ : state) {
    const StepResult step = planner.step(scenario->start, scenario->destination, 1.0, 0.0);
    chosen = step.chosen.value_or(-1);
    feasible = step.tally.feasible;
    checked = static_cast<int>(step.tentacles.size()) - step.unchecked;
    benchmark::DoNotOptimize(chosen);
  }
  state.counters["chosen"] = chosen;
  state.counters["checked"] = checked;
  state.counters["feasible"] = feasible;
}

BENCHMARK_CAPTURE(planning_step, fig6_2, fig6_2, CheckMode::fast, CandidateChecks::until_chosen)
    ->Name("BM_PlanningStep/fig6_2")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(planning_step, fig6_2, fig6_2, CheckMode::fast, CandidateChecks::all)
    ->Name("BM_PlanningStepAllVerdicts/fig6_2")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(planning_step, fig6_2, fig6_2, CheckMode::reference, CandidateChecks::all)
    ->Name("BM_PlanningStepReference/fig6_2")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(planning_step, barn_euclidean, barn_euclidean, CheckMode::fast,
                  CandidateChecks::until_chosen)
    ->Name("BM_PlanningStep/barn_euclidean")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(planning_step, barn_euclidean, barn_euclidean, CheckMode::fast, CandidateChecks::all)
    ->Name("BM_PlanningStepAllVerdicts/barn_euclidean")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(planning_step, barn_euclidean, barn_euclidean, CheckMode::reference, CandidateChecks::all)
    ->Name("BM_PlanningStepReference/barn_euclidean")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(barn_planning_step, barn, CheckMode::fast, CandidateChecks::until_chosen)
    ->Name("BM_PlanningStep/barn")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(barn_planning_step, barn, CheckMode::fast, CandidateChecks::all)
    ->Name("BM_PlanningStepAllVerdicts/barn")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(barn_planning_step, barn, CheckMode::reference, CandidateChecks::all)
    ->Name("BM_PlanningStepReference/barn")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(planning_step, mrpb_office, mrpb_office, CheckMode::fast, CandidateChecks::until_chosen)
    ->Name("BM_PlanningStep/mrpb_office")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(planning_step, mrpb_office, mrpb_office, CheckMode::fast, CandidateChecks::all)
    ->Name("BM_PlanningStepAllVerdicts/mrpb_office")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(planning_step, mrpb_office, mrpb_office, CheckMode::reference, CandidateChecks::all)
    ->Name("BM_PlanningStepReference/mrpb_office")
    ->Unit(benchmark::kMicrosecond);

// Preparing a 5000 x 5000-cell grid (the Fig. 6.2 map) for collision checks: obstacle mask and distance
// field.
void BM_PrepareCollisionMap(benchmark::State& state) {
  RandomMapParams params;
  params.seed = 62;
  auto world = std::make_shared<const World>(random_obstacle_world(params, {{20.0, 25.0}, {65.0, 55.0}}));
  for (auto _ : state) {
    CollisionMap map(world);
    benchmark::DoNotOptimize(map.distance_field().at(0, 0));
  }
  state.counters["cells"] = static_cast<double>(world->grid.width()) * world->grid.height();
}
BENCHMARK(BM_PrepareCollisionMap)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
