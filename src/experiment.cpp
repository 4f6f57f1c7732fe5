#include "tentacles/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>
#include <thread>

#include "check.hpp"

namespace tentacles {

double cell_substeps(double max_speed, double control_rate, double resolution) {
  const double substeps = std::ceil(max_speed / control_rate / (0.5 * resolution));
  return substeps < 1.0 ? 1.0 : substeps;  // a NaN stays a NaN, for the caller's bound to refuse
}

Run plan_and_drive(const Planner& planner, const MotionState& start, Vec2 destination,
                   const RobotModelParams& model, const ExecutionParams& execution) {
  Run run;
  run.plan = planner.plan(start, destination);
  DifferentialDriveSimulator simulator(planner.checker().robot(), model);
  // The realistic model sets off from standing, as a chair does; the thesis model keeps the chapter-6 moving
  // start that its consistency check (the modified chain driven exactly) needs.
  ExecutionParams from = execution;
  from.start_at_rest = starts_at_rest(model);
  run.execution = execute_open_loop(run.plan, start, simulator, from);
  run.deviation = measure_deviation(run.plan, start, run.execution);
  run.collision = find_collision(run.execution, planner.checker(), execution);
  return run;
}

Spread spread(std::vector<double> values) {
  Spread s;
  s.count = values.size();
  if (values.empty()) return s;
  // A NaN has no rank (and would break the sort's ordering).
  for (std::size_t i = 0; i < values.size(); ++i)
    detail::require_finite("values[" + std::to_string(i) + "]", values[i]);
  std::sort(values.begin(), values.end());
  auto rank = [&](double p) {
    const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
    return values[std::clamp<std::size_t>(k, 1, values.size()) - 1];
  };
  s.median = rank(0.5);
  s.p95 = rank(0.95);
  s.max = values.back();
  return s;
}

std::uint64_t sweep_map_seed(std::uint64_t seed, int index) {
  detail::require_count("map index", index, 0, kMaxSweepMaps - 1);
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(index) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t sweep_noise_seed(std::uint64_t map_seed, std::uint64_t model_seed) {
  return sweep_map_seed(map_seed ^ model_seed, 1);
}

void run_in_parallel(int count, int jobs, const std::function<void(int index)>& work,
                     const std::function<void(int done)>& progress, const std::atomic<bool>* cancel) {
  if (count < 0) detail::fail("count", count, ">= 0");
  detail::require_count("jobs", jobs, 1, kMaxSweepJobs);
  std::atomic<int> next{0};
  std::mutex mutex;
  int done = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    while (true) {
      if (cancel && cancel->load()) return;
      const int index = next.fetch_add(1);
      if (index >= count) return;
      try {
        work(index);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        next = count;
        return;
      }
      std::lock_guard lock(mutex);
      ++done;
      if (progress) progress(done);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min(jobs, count); ++j) threads.emplace_back(worker);
  for (auto& thread : threads) thread.join();
  if (failure) std::rethrow_exception(failure);
}

namespace {

PlannerConfig run_config(const SweepParams& params, int speed_set, Method method) {
  PlannerConfig config = params.planner;
  config.speed_set = speed_set;
  config.method = method;
  return config;
}

// One run of a sweep in a loop mode other than open.
SweepRow loop_row(const Planner& planner, const SweepParams& params, const RobotModelParams& model, int index,
                  std::uint64_t map_seed, int speed_set, Method method) {
  const LoopRun run =
      run_loop(planner, planner.checker(), params.start, params.destination, model, params.loop);
  SweepRow row;
  row.map = index;
  row.map_seed = map_seed;
  row.speed_set = speed_set;
  row.method = method;
  row.loop = params.loop.mode;
  row.outcome = run.outcome;
  if (!run.plans.empty()) {
    row.status = run.plans.front().plan.status;
    row.segments = static_cast<int>(run.plans.front().plan.segments.size());
    row.length = run.plans.front().plan.length();
  } else if (run.outcome == DriveOutcome::arrived) {
    row.status = PlanStatus::arrived;
  }
  row.replans = static_cast<int>(run.replans.size());
  row.deviation_replans = run.replans_for(ReplanReason::deviation);
  row.driven_length = run.driven_length;
  row.time = run.time;
  row.max_path_error = run.max_deviation.value_or(0.0);
  row.footprint_collided = run.collision.has_value();
  return row;
}

}  // namespace

std::vector<SweepRow> run_sweep(const SweepParams& params, const std::function<void(int done)>& progress,
                                const std::atomic<bool>* cancel) {
  detail::require_count("maps", params.maps, 1, kMaxSweepMaps);
  detail::require_count("jobs", params.jobs, 1, kMaxSweepJobs);
  if (params.speed_sets.empty()) throw InvalidArgument("speed_sets: must name at least one set");
  detail::require_at_most("runs", 2.0 * params.maps * static_cast<double>(params.speed_sets.size()),
                          kMaxSweepRuns, "maps x speed sets x 2 methods");
  validate(params.map);
  // Every planner the workers will build, on a one-cell map of the sweep's resolution: the config, the robot
  // and the work bound that depends on the cell size, before any map is made.
  const auto probe = std::make_shared<const CollisionMap>(std::make_shared<const World>(
      empty_world(params.map.resolution, params.map.resolution, params.map.resolution)));
  for (int k : params.speed_sets)
    for (Method method : {Method::modified, Method::classic})
      const Planner planner(probe, params.robot, run_config(params, k, method));
  validate(params.start, "start");
  detail::require_coordinate("destination.x", params.destination.x);
  detail::require_coordinate("destination.y", params.destination.y);
  validate(params.model);
  validate(params.execution);
  validate(params.loop);
  if (params.loop.mode != LoopMode::open &&
      params.loop.closed_loop.control_rate != params.execution.control_rate)
    detail::fail("loop.closed_loop.control_rate", params.loop.closed_loop.control_rate,
                 "execution.control_rate = " + detail::format_number(params.execution.control_rate));

  std::vector<std::vector<SweepRow>> per_map(params.maps);
  auto run_map = [&](int index) {
    RandomMapParams map_params = params.map;
    map_params.seed = sweep_map_seed(params.seed, index);
    auto world = std::make_shared<const World>(
        random_obstacle_world(map_params, {{params.start.pose.x, params.start.pose.y}, params.destination}));
    auto map = std::make_shared<const CollisionMap>(world);
    // The wheels' noise of this map's runs: its own per map (drawn from the sweep's seed, the map and the
    // model's seed), the same for every set and method on it, so that the methods meet the same wheels.
    RobotModelParams model = params.model;
    model.noise_seed = sweep_noise_seed(map_params.seed, params.model.noise_seed);
    for (int k : params.speed_sets)
      for (Method method : {Method::modified, Method::classic}) {
        const Planner planner(map, params.robot, run_config(params, k, method));
        if (params.loop.mode != LoopMode::open) {
          per_map[static_cast<std::size_t>(index)].push_back(
              loop_row(planner, params, model, index, map_params.seed, k, method));
          continue;
        }
        const Run run = plan_and_drive(planner, params.start, params.destination, model, params.execution);
        SweepRow row;
        row.map = index;
        row.map_seed = map_params.seed;
        row.noise_seed = model.noise_seed;
        row.speed_set = k;
        row.method = method;
        row.status = run.plan.status;
        row.segments = static_cast<int>(run.plan.segments.size());
        row.length = run.plan.length();
        row.max_deviation = run.deviation.max_time_aligned;
        row.rms_deviation = run.deviation.rms_time_aligned;
        row.max_cross_track = run.deviation.max_cross_track;
        row.collided = run.collision.has_value();
        per_map[static_cast<std::size_t>(index)].push_back(row);
      }
  };
  run_in_parallel(params.maps, params.jobs, run_map, progress, cancel);
  std::vector<SweepRow> rows;
  for (auto& map_rows : per_map) rows.insert(rows.end(), map_rows.begin(), map_rows.end());
  return rows;
}

}  // namespace tentacles
