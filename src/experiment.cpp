#include "tentacles/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>

#include "check.hpp"

namespace tentacles {

Run plan_and_drive(const Planner& planner, const MotionState& start, Vec2 destination,
                   const RobotModelParams& model, const ExecutionParams& execution) {
  Run run;
  run.plan = planner.plan(start, destination);
  DifferentialDriveSimulator simulator(model);
  run.execution = execute_open_loop(run.plan, start, simulator, execution);
  run.deviation = measure_deviation(run.plan, start, run.execution);
  run.collision = find_collision(run.execution, planner.checker(), execution);
  return run;
}

Spread spread(std::vector<double> values) {
  Spread s;
  s.count = values.size();
  if (values.empty()) return s;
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
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(index) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void run_in_parallel(int count, int jobs, const std::function<void(int index)>& work,
                     const std::function<void(int done)>& progress, const std::atomic<bool>* cancel) {
  if (count < 0) detail::fail("count", count, ">= 0");
  if (jobs < 1) detail::fail("jobs", jobs, ">= 1");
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

std::vector<SweepRow> run_sweep(const SweepParams& params, const std::function<void(int done)>& progress,
                                const std::atomic<bool>* cancel) {
  if (params.maps < 1) detail::fail("maps", params.maps, ">= 1");
  if (params.jobs < 1) detail::fail("jobs", params.jobs, ">= 1");
  if (params.speed_sets.empty()) throw InvalidArgument("speed_sets: must name at least one set");
  for (int k : params.speed_sets) validate_speed_set(params.planner.pattern, k);
  validate(params.map);
  validate(params.model);
  validate(params.execution);

  std::vector<std::vector<SweepRow>> per_map(params.maps);
  auto run_map = [&](int index) {
    RandomMapParams map_params = params.map;
    map_params.seed = sweep_map_seed(params.seed, index);
    auto world = std::make_shared<const World>(
        random_obstacle_world(map_params, {{params.start.pose.x, params.start.pose.y}, params.destination}));
    auto map = std::make_shared<const CollisionMap>(world);
    for (int k : params.speed_sets)
      for (Method method : {Method::modified, Method::classic}) {
        PlannerConfig config = params.planner;
        config.speed_set = k;
        config.method = method;
        const Planner planner(map, params.robot, config);
        const Run run =
            plan_and_drive(planner, params.start, params.destination, params.model, params.execution);
        SweepRow row;
        row.map = index;
        row.map_seed = map_params.seed;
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
