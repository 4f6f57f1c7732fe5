#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "tentacles/deviation.hpp"
#include "tentacles/execution.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/replanning.hpp"
#include "tentacles/true_path_collision.hpp"
#include "tentacles/world.hpp"

namespace tentacles {

/// The sub-step rule of every experiment (demo, corridor, simulate, sweep): the poses recorded per control
/// tick so that the collision check of the true path cannot step over a map cell, the distance driven in a
/// tick at up to `max_speed` [m/s] over half a cell of `resolution` [m/cell], rounded up, at least 1. Not
/// bounded here: ExecutionParams takes at most kMaxSubsteps, a tool may allow fewer.
double cell_substeps(double max_speed, double control_rate, double resolution);

/// One run of the thesis's chapter 6 experiment: plan the chain once, then drive it without re-planning.
struct Run {
  PlanResult plan;
  Execution execution;
  Deviation deviation;
  std::optional<TruePathCollision> collision;  // of the true path, swept by the footprint
};

/// The robot driven is the planner's (its α and track width drive the model): plan and model share them.
Run plan_and_drive(const Planner& planner, const MotionState& start, Vec2 destination,
                   const RobotModelParams& model, const ExecutionParams& execution);

/// Median, 95th percentile and maximum of a sample of finite values (nearest-rank percentiles); zeros when
/// empty.
struct Spread {
  double median = 0.0, p95 = 0.0, max = 0.0;
  std::size_t count = 0;
};
Spread spread(std::vector<double> values);

/// A Monte-Carlo sweep over random maps (thesis §5.1.2 maps, chapter 6 setting), both methods on the same
/// maps.
struct SweepParams {
  int maps = 100;                           // in 1..100000; maps x speed sets x 2 at most 1e6 runs
  std::uint64_t seed = 1;                   // any
  std::vector<int> speed_sets = {0, 4, 8};  // at least one, each valid for `planner`
  int jobs = 2;                             // worker threads, in 1..256
  RandomMapParams map;                      // per map, its seed is derived from `seed` and the map's number
  MotionState start{{20.0, 25.0, 0.6}, 0.0};
  Vec2 destination{65.0, 55.0};
  Robot robot = simulated_norma();  // the thesis's simulated chair: the default sets 4 and 8 are beyond Norma
  PlannerConfig planner;            // method and speed set are overwritten per run
  RobotModelParams model;  // its noise_seed and each map's give that map's noise seed (sweep_noise_seed)
  ExecutionParams execution;
  // How each run is driven. open (the default): plan_and_drive, as the thesis's chapter 6; else run_loop()
  // in that mode, at execution.control_rate, the driven footprint checked against the map without gaps.
  LoopParams loop;
};

struct SweepRow {
  int map = 0;
  std::uint64_t map_seed = 0;
  std::uint64_t noise_seed = 0;  // of the robot model's wheel noise on this map (sweep_noise_seed)
  int speed_set = 0;
  Method method = Method::modified;
  PlanStatus status = PlanStatus::iteration_limit;
  int segments = 0;
  double length = 0.0;           // [m]
  double max_deviation = 0.0;    // time-aligned [m]
  double rms_deviation = 0.0;    // [m]
  double max_cross_track = 0.0;  // [m]
  bool collided = false;
  // A loop mode's run (SweepParams::loop.mode other than open); the fields above then stay at their
  // defaults, but for status: the first chain's (replan_on_deviation) or arrived when the robot did
  // (receding).
  LoopMode loop = LoopMode::open;
  DriveOutcome outcome = DriveOutcome::time_limit;
  int replans = 0;                  // every re-plan after the first plan (receding: every planning step)
  int deviation_replans = 0;        // those for a path error beyond D
  double driven_length = 0.0;       // [m]
  double time = 0.0;                // robot time at the end [s]
  double max_path_error = 0.0;      // from the plan in force (replan_on_deviation) [m]
  bool footprint_collided = false;  // of the true path, gapless
};

/// Runs work(i) once for each i in [0, count) on `jobs` threads (in 1..256, at most count used). `progress`
/// (may be empty) is called from the workers, serialised, with the number done; `cancel`, when set, stops
/// them early. The first exception thrown by work stops the others and is rethrown.
void run_in_parallel(int count, int jobs, const std::function<void(int index)>& work,
                     const std::function<void(int done)>& progress, const std::atomic<bool>* cancel);

/// The seed of map number `index` (in 0..99999) in a sweep seeded with `seed` (splitmix64, so neighbouring
/// maps are unrelated).
std::uint64_t sweep_map_seed(std::uint64_t seed, int index);

/// The seed of the wheels' noise on a sweep's map of seed `map_seed` (sweep_map_seed's), for a model seeded
/// with `model_seed`: every map draws its own noise, and the same for both methods and every speed set on it.
std::uint64_t sweep_noise_seed(std::uint64_t map_seed, std::uint64_t model_seed);

/// Runs the sweep; rows come back sorted by map, speed set and method. `progress` (may be empty) is called
/// from the workers, serialised, with the number of maps done. `cancel`, when set, stops the workers early.
std::vector<SweepRow> run_sweep(const SweepParams& params, const std::function<void(int done)>& progress = {},
                                const std::atomic<bool>* cancel = nullptr);

}  // namespace tentacles
