// Issue 14 point 1: the live obstacle layer on a building-sized map at 0.05 m/cell.
//
// The map: a generated 50 x 50 m office (1000 x 1000 cells): outer walls, rooms of 10 x 10 m with 1 m doors
// off two 2 m corridors that cross in the middle. What the laser sees besides it: 3 unmapped boxes and 5
// pedestrians (0.3 m discs at 0.5-1.4 m/s) walking along and across the corridors. The sensor: a 270° LIDAR
// at 0.25° (1081 beams), 30 m range, 1 cm noise, 10 scans a second, on a chair driving 1 m/s back and forth
// along the corridor, so that cells are marked and cleared in every scan. The scans are ray-cast before the
// benchmark (cells_crossed against the true grid of each frame); the benchmarks replay them in a loop.
// - BM_LiveLayerIntegrate: LiveObstacleLayer::integrate() of one scan (the target: at most 1 ms);
// - BM_LiveLayerMerged: merged() after a scan, the snapshot that a planner takes;
// - BM_PlannerWithMap: Planner::with_map() on that snapshot;
// - BM_LiveLayerPlanningStep: the planning step on the merged map that follows each scan, and
//   BM_LiveLayerPlanningStepRebuiltReference the same steps on maps rebuilt from scratch (an exact, uncapped
//   distance field): what the cap costs the collision check's fast path; BM_LiveLayerPlanningStepStaticMap
//   the same steps on the static map alone, blind to the boxes and people: what seeing them costs;
// - BM_LiveLayerRebuildReference: what the layer avoids, a full DistanceField of the same map's mask.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "tentacles/distance_field.hpp"
#include "tentacles/live_layer.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/world.hpp"

namespace {

using namespace tentacles;

constexpr double kSide = 50.0, kResolution = 0.05, kScanPeriod = 0.1;
constexpr int kBeams = 1081;
constexpr double kCorridorLow = 24.0, kCorridorHigh = 26.0;  // both corridors span [24, 26] m

World office() {
  World world = empty_world(kSide, kSide, kResolution);
  auto wall = [&](double x0, double y0, double x1, double y1) {
    world.obstacles.push_back(Rectangle{{0.5 * (x0 + x1), 0.5 * (y0 + y1)}, x1 - x0, y1 - y0, 0.0});
    rasterize(world.grid, world.obstacles.back());
  };
  const double t = 0.2;  // wall thickness [m]
  wall(0, 0, kSide, t), wall(0, kSide - t, kSide, kSide), wall(0, 0, t, kSide),
      wall(kSide - t, 0, kSide, kSide);
  // Room walls every 10 m, except across the corridors, with a 1 m door into the corridor for each room.
  for (double c = 10.0; c < kSide; c += 10.0) {
    for (const auto& [lo, hi] : {std::pair{0.0, kCorridorLow}, std::pair{kCorridorHigh, kSide}}) {
      wall(c - t / 2, lo, c + t / 2, hi);
      wall(lo, c - t / 2, hi, c + t / 2);
    }
  }
  for (double c = 5.0; c < kSide; c += 10.0) {
    // The corridor's walls with doors centred on each room.
    for (const double y : {kCorridorLow, kCorridorHigh}) {
      wall(c - 5.0, y - t / 2, c - 0.5, y + t / 2);
      wall(c + 0.5, y - t / 2, c + 5.0, y + t / 2);
    }
    for (const double x : {kCorridorLow, kCorridorHigh}) {
      wall(x - t / 2, c - 5.0, x + t / 2, c - 0.5);
      wall(x - t / 2, c + 0.5, x + t / 2, c + 5.0);
    }
  }
  // The crossing stays open.
  for (int y = static_cast<int>(kCorridorLow / kResolution) + 3; y < kCorridorHigh / kResolution - 3; ++y)
    for (int x = static_cast<int>(kCorridorLow / kResolution) + 3; x < kCorridorHigh / kResolution - 3; ++x)
      world.grid.set(x, y, 0);
  return world;
}

struct Replay {
  std::shared_ptr<const World> world;
  std::vector<RangeScan> scans;
};

// The sensor at frame k: back and forth along the corridor between x = 12 and 38 m at 1 m/s.
Pose sensor_at(int k) {
  const double s = std::fmod(k * kScanPeriod, 52.0);
  const bool back = s > 26.0;
  const double x = back ? 38.0 - (s - 26.0) : 12.0 + s;
  return {x, 25.0, back ? std::numbers::pi : 0.0};
}

const Replay& replay() {
  static const Replay r = [] {
    Replay out;
    out.world = std::make_shared<const World>(office());
    std::mt19937_64 rng(14);
    struct Walker {
      Vec2 from, to;
      double speed;
    };
    // Three walk along the corridor beside the chair's lane, two cross it.
    // Clear of the chair's lane (its footprint's cells at y = 25 +- 0.32 m).
    const std::vector<Walker> walkers = {{{14, 25.67}, {36, 25.67}, 1.4},
                                         {{36, 24.33}, {14, 24.33}, 0.8},
                                         {{25.2, 10}, {25.2, 40}, 1.2},
                                         {{24.8, 40}, {24.8, 12}, 0.5},
                                         {{30, 25.69}, {18, 25.69}, 1.0}};
    const std::vector<Vec2> boxes = {{20.0, 24.3}, {31.0, 25.65}, {25.5, 33.0}};
    std::normal_distribution<double> noise(0.0, 0.01);
    const int frames = 520;  // one whole lap of the sensor
    for (int k = 0; k < frames; ++k) {
      World truth = *out.world;
      for (const Vec2& b : boxes) rasterize(truth.grid, Rectangle{b, 0.5, 0.4, 0.3});
      for (const Walker& w : walkers) {
        const double length = norm(w.to - w.from);
        const double s = std::fmod(k * kScanPeriod * w.speed, 2.0 * length);
        const double along = s < length ? s : 2.0 * length - s;
        rasterize(truth.grid, Circle{w.from + (along / length) * (w.to - w.from), 0.3});
      }
      RangeScan scan;
      scan.sensor = sensor_at(k);
      scan.time = k * kScanPeriod;
      scan.angle_min = -0.75 * std::numbers::pi;
      scan.angle_increment = 0.25 * std::numbers::pi / 180.0;
      scan.range_min = 0.05;
      scan.range_max = 30.0;
      scan.ranges.assign(kBeams, std::numeric_limits<float>::infinity());
      for (int i = 0; i < kBeams; ++i) {
        const GridSegment beam = beam_segment(truth.grid, scan, i, scan.range_max);
        float range = std::numeric_limits<float>::infinity();
        for (const auto& [x, y] : cells_crossed(beam, truth.grid.width(), truth.grid.height()))
          if (truth.grid.at(x, y) >= kOccupiedValue) {
            // Where the beam enters the cell: the later of its two slab entries.
            const double dx = beam.to.x - beam.from.x, dy = beam.to.y - beam.from.y;
            double enter = 0.0;
            if (dx != 0.0) enter = std::max(enter, ((dx > 0 ? x : x + 1) - beam.from.x) / dx);
            if (dy != 0.0) enter = std::max(enter, ((dy > 0 ? y : y + 1) - beam.from.y) / dy);
            range = static_cast<float>(enter * scan.range_max + noise(rng));
            break;
          }
        scan.ranges[i] = range;
      }
      out.scans.push_back(std::move(scan));
    }
    return out;
  }();
  return r;
}

// A layer that has integrated `warm` scans of the replay.
struct LiveRun {
  LiveObstacleLayer layer;
  int next = 0;
  explicit LiveRun(int warm, LiveLayerParams params = {}) : layer(replay().world, params) {
    for (; next < warm; ++next) layer.integrate(scan(next));
  }
  RangeScan scan(int k) const {
    const auto& scans = replay().scans;
    RangeScan s = scans[k % scans.size()];
    s.time = k * kScanPeriod;  // time goes on past a lap
    return s;
  }
};

void integrate_scans(benchmark::State& state, bool track_observed) {
  LiveLayerParams params;
  params.track_observed = track_observed;
  LiveRun run(20, params);
  std::vector<RangeScan> scans;
  for (int k = 0; k < 520; ++k) scans.push_back(run.scan(run.next + k));
  std::size_t k = 0;
  double marks = 0.0, changed = 0.0, cleared = 0.0;
  for (auto _ : state) {
    RangeScan& scan = scans[k % scans.size()];
    scan.time = (run.next + static_cast<double>(k)) * kScanPeriod;
    run.layer.integrate(scan);
    marks += static_cast<double>(run.layer.live_marks());
    changed += run.layer.last_update().changed;
    cleared += run.layer.last_update().cleared;
    ++k;
  }
  state.counters["changed_cells"] = changed / static_cast<double>(k);
  state.counters["cleared"] = cleared / static_cast<double>(k);
  state.counters["beams"] = kBeams;
  state.counters["cells"] = static_cast<double>(run.layer.live_grid().data().size());
  state.counters["live_marks"] = marks / static_cast<double>(k);
}
void BM_LiveLayerIntegrate(benchmark::State& state) {
  integrate_scans(state, false);
}
BENCHMARK(BM_LiveLayerIntegrate)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// Issue 14: the same with the layer keeping when each cell was seen free (the rear-aware turn's record), to
// be read as a ratio to BM_LiveLayerIntegrate in the same run.
void BM_LiveLayerIntegrateTrackingObserved(benchmark::State& state) {
  integrate_scans(state, true);
}
BENCHMARK(BM_LiveLayerIntegrateTrackingObserved)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void BM_LiveLayerMerged(benchmark::State& state) {
  LiveRun run(20);
  for (auto _ : state) {
    state.PauseTiming();
    run.layer.integrate(run.scan(run.next++));
    state.ResumeTiming();
    benchmark::DoNotOptimize(run.layer.merged());
  }
}
BENCHMARK(BM_LiveLayerMerged)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

PlannerConfig chair_config() {
  // The wheelchair-scale pattern (bench_planning.cpp's from_map), toward the route's cost-to-go on the static
  // map (which with_map keeps).
  PlannerConfig config;
  config.pattern.length_scale = 0.1;
  config.arrival_tolerance = 0.5;
  config.heuristic = Heuristic::route;
  return config;
}

// Where the chair heads: the end of the corridor it drives toward (two destinations, which the route cache
// keeps).
Vec2 corridor_end(const Pose& sensor) {
  return {sensor.theta == 0.0 ? 40.0 : 10.0, 25.0};
}

void BM_PlannerWithMap(benchmark::State& state) {
  LiveRun run(20);
  const Planner planner(std::make_shared<const CollisionMap>(replay().world), simulated_norma(),
                        chair_config());
  const auto merged = run.layer.merged();
  for (auto _ : state) benchmark::DoNotOptimize(planner.with_map(merged));
}
BENCHMARK(BM_PlannerWithMap)->Unit(benchmark::kMicrosecond);

// Which map the steps plan on: the layer's merged map; the same mask rebuilt from scratch (an exact, uncapped
// distance field), what the cap costs the collision check's fast path; the static map alone, what the live
// obstacles cost the step.
enum class StepMap { merged, rebuilt, static_only };

void live_layer_planning_step(benchmark::State& state, StepMap which) {
  LiveRun run(20);
  const auto static_map = std::make_shared<const CollisionMap>(replay().world);
  const Planner planner(static_map, simulated_norma(), chair_config());
  // Each scan's merged map and the step from the chair's pose there toward the corridor's end.
  struct Cycle {
    Planner planner;
    MotionState state;
    Vec2 destination;
  };
  std::vector<Cycle> cycles;
  for (int k = 0; k < 64; ++k) {
    const RangeScan scan = run.scan(run.next++);
    run.layer.integrate(scan);
    const Pose& p = scan.sensor;
    std::shared_ptr<const CollisionMap> map = run.layer.merged();
    if (which == StepMap::static_only) map = static_map;
    if (which == StepMap::rebuilt) {
      auto world = std::make_shared<World>(*replay().world);
      for (int y = 0; y < world->grid.height(); ++y)
        for (int x = 0; x < world->grid.width(); ++x)
          if (map->obstacle(x, y)) world->grid.set(x, y, OccupancyGrid::kOccupied);
      map = std::make_shared<const CollisionMap>(world);
    }
    cycles.push_back({planner.with_map(map), {p, 0.0}, corridor_end(p)});
  }
  // Of the 64 steps, how many choose a tentacle (the same on the merged and the rebuilt maps).
  int chosen = 0;
  for (const Cycle& c : cycles)
    chosen += c.planner.step(c.state, c.destination, 1.0, 0.0).status == StepStatus::chosen;
  std::size_t k = 0;
  for (auto _ : state) {
    const Cycle& c = cycles[k++ % cycles.size()];
    benchmark::DoNotOptimize(c.planner.step(c.state, c.destination, 1.0, 0.0));
  }
  state.counters["chosen_of_64"] = chosen;
}
BENCHMARK_CAPTURE(live_layer_planning_step, merged, StepMap::merged)
    ->Name("BM_LiveLayerPlanningStep")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(live_layer_planning_step, rebuilt, StepMap::rebuilt)
    ->Name("BM_LiveLayerPlanningStepRebuiltReference")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(live_layer_planning_step, static_only, StepMap::static_only)
    ->Name("BM_LiveLayerPlanningStepStaticMap")
    ->Unit(benchmark::kMicrosecond);

void BM_LiveLayerRebuildReference(benchmark::State& state) {
  LiveRun run(20);
  const auto merged = run.layer.merged();
  const OccupancyGrid& grid = merged->grid();
  std::vector<std::uint8_t> mask(grid.data().size());
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x)
      mask[static_cast<std::size_t>(y) * grid.width() + x] = merged->obstacle(x, y);
  for (auto _ : state) {
    const DistanceField field(mask, grid.width(), grid.height());
    benchmark::DoNotOptimize(field.at(0, 0));
  }
  state.counters["cells"] = static_cast<double>(mask.size());
}
BENCHMARK(BM_LiveLayerRebuildReference)->Unit(benchmark::kMicrosecond);

}  // namespace
