// Issue 14 point 3: what the prediction of moving obstacles costs a planning cycle. The scene: an open hall
// 20 x 20 m at 0.05 m/cell, the chair standing at its middle facing east, a 270° LIDAR at 0.25° (1081
// beams), 10 m range, 1 cm noise, 10 scans a second, and 5 pedestrians (0.3 m discs, 0.5-1.4 m/s) walking
// across the chair's way 1.5-5 m ahead. The scans are simulated before the benchmarks; they replay them.
// - BM_TrackerUpdate: MovingObstacleTracker::update() of one scan (clustering, association, filters);
// - BM_PlanningStepPredicted: the planning step (every candidate checked) with PredictedContact holding the
//   tracks, and BM_PlanningStepUnpredictedReference the same steps without it: the ratio is what the
//   prediction adds to a step.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "tentacles/crowd.hpp"
#include "tentacles/moving_obstacles.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/world.hpp"

namespace {

using namespace tentacles;

constexpr int kScans = 200;

struct Scene {
  std::shared_ptr<const World> world = std::make_shared<const World>(empty_world(20.0, 20.0, 0.05));
  std::shared_ptr<const CollisionMap> map = std::make_shared<const CollisionMap>(world);
  Pose chair{10.0, 10.0, 0.0};
  std::vector<RangeScan> scans;
  Scene() {
    Crowd crowd;
    for (int i = 0; i < 5; ++i) {
      Pedestrian p;
      const double x = 11.5 + 0.8 * i;
      p.from = {x, 5.0 + 0.5 * i};
      p.to = {x, 15.0 - 0.3 * i};
      p.speed = 0.5 + 0.2 * i;
      p.phase = 1.7 * i;
      crowd.people.push_back(p);
    }
    LidarParams lidar;
    lidar.beams = 1081;
    for (int k = 0; k < kScans; ++k)
      scans.push_back(simulate_scan(*world, crowd, chair, 0.1 * k, lidar, static_cast<std::uint64_t>(k)));
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

void BM_TrackerUpdate(benchmark::State& state) {
  const Scene& s = scene();
  MovingObstacleTracker tracker(s.map);
  int k = 0;
  double time = 0.0;
  for (auto _ : state) {
    RangeScan scan = s.scans[static_cast<std::size_t>(k)];
    scan.time = time;  // the replay goes on in time
    tracker.update(scan);
    benchmark::DoNotOptimize(tracker.tracks().data());
    k = (k + 1) % kScans;
    time += 0.1;
  }
  state.counters["tracks"] = static_cast<double>(tracker.tracks().size());
}
BENCHMARK(BM_TrackerUpdate)->Unit(benchmark::kMicrosecond);

// Planning steps, one a scan, with the tracks that the scans gave (predicted) or none (the reference).
void planning_step(benchmark::State& state, bool predicted) {
  const Scene& s = scene();
  PlannerConfig config;
  config.candidate_checks = CandidateChecks::all;
  const Planner planner(s.map, norma(), config);
  MovingObstacleTracker tracker(s.map);
  std::vector<Planner> planners;
  for (const RangeScan& scan : s.scans) {
    tracker.update(scan);
    std::vector<Track> moving = predicted ? tracker.moving(0.2) : std::vector<Track>{};
    planners.push_back(planner.with_prerequisite(
        std::make_shared<PredictedContact>(std::move(moving), scan.time, scan.time)));
  }
  const MotionState start{s.chair, 0.0};
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planners[k].step(start, {19.0, 10.0}, 1.0, 0.0));
    k = (k + 1) % planners.size();
  }
}
void BM_PlanningStepPredicted(benchmark::State& state) {
  planning_step(state, true);
}
void BM_PlanningStepUnpredictedReference(benchmark::State& state) {
  planning_step(state, false);
}
BENCHMARK(BM_PlanningStepPredicted)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanningStepUnpredictedReference)->Unit(benchmark::kMicrosecond);

}  // namespace
