#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tentacles/closed_loop.hpp"
#include "tentacles/experiment.hpp"
#include "tentacles/world.hpp"

namespace tentacles {

// Safety at scale: seeded random chair-sized maps and states, each driven in closed loop (closed_loop.hpp) by
// both methods and every robot model, counting collisions of the driven footprint while the planner vouches
// for the command (chosen or committed) and while it stops.

/// A robot model under test, by name.
struct SafetyModel {
  std::string name;
  RobotModelParams params;  // its seed is replaced per run
};

/// The models every case is driven by: `thesis` (the yaw rate slews at α) and `realistic` at its documented
/// figures (documented_realistic_model()).
std::vector<SafetyModel> safety_models();

/// The planner at wheelchair scale, as scenarios/corridor.yaml and the ROS node's config/norma_corridor.yaml
/// set it: the pattern's lengths and radii at a tenth (set 0: 0.8-2.8 m tentacles, tightest radius 0.42 m),
/// α2 = 0.25, arrival within 0.5 m.
PlannerConfig chair_planner_config();

/// The random maps: a rectangle of chair-sized clutter (discs, boxes, thin walls), sometimes a sidewalk's
/// boundary or a road's two.
struct SafetyMapParams {
  double min_side = 20.0, max_side = 30.0;  // each side of the map [m], in (0, 1000], max >= min; the largest
                                            // map at most 1e9 cells
  double resolution = 0.05;                 // [m/cell], in [0.001, 10]
  int min_obstacles = 8, max_obstacles = 30;      // discs and boxes, in 0..1000, max >= min
  double min_obstacle = 0.2, max_obstacle = 2.0;  // disc radius and box side [m], in (0, 1e9], max >= min
  int max_walls = 4;                              // thin walls, 0..max_walls of them, in 0..100
  double min_wall = 2.0, max_wall = 8.0;          // wall length [m], in (0, 1e9], max >= min
  double min_goal_distance = 4.0, max_goal_distance = 12.0;  // start to destination [m], in (0, 1000],
                                                             // max >= min and < min_side - 2 edge_margin
  double keep_clear = 1.0;   // no obstacle or boundary this near the start or the destination [m], [0, 1000]
  double edge_margin = 1.5;  // the start and the destination keep this far from the map's edge [m], [0, 1000]
};

/// Throws InvalidArgument naming the field and the value.
void validate(const SafetyMapParams& params);

struct SafetyParams {
  int cases = 1000;                         // in 1..100000; cases x methods x models x robots at most 1e6
  std::uint64_t seed = 1;                   // any
  int jobs = 2;                             // worker threads, in 1..256; the rows do not depend on it
  std::vector<int> speed_sets = {0, 1, 2};  // each case draws one (0.25, 0.63, 1.12 m/s); each valid
  double min_alpha = 0.1, max_alpha = 0.3;  // each case draws α (the thesis's comfortable range) [rad/s²],
                                            // in [0.01, 100], max >= min
  std::vector<Method> methods = {Method::modified, Method::classic};  // each at most once
  std::vector<SafetyModel> models = safety_models();                  // names each at most once
  std::vector<Robot> robots = {norma()};                              // names each at most once
  PlannerConfig planner = chair_planner_config();  // method and speed set are set per run, and each robot's α
  ClosedLoopParams loop;
  SafetyMapParams map;
};

/// Throws InvalidArgument naming the field and the value. Every planner that the runs will build (each speed
/// set, method, model and robot, at both ends of α, the footprint padded by its tracking margin) is built
/// first on a one-cell map of the cases' resolution, so that a configuration that no run could use fails
/// before any case is made; the message then says which run it is.
void validate(const SafetyParams& params);

/// One random case: its world, start and destination, the speed set and α. The same seed and parameters
/// give the same case on every machine. `index` in 0..99999.
struct SafetyCase {
  int index = 0;
  std::uint64_t seed = 0;
  std::shared_ptr<const World> world;
  MotionState start;  // free for Norma's footprint, at least keep_clear from everything
  Vec2 destination;   // valid for Norma (Planner::check_destination)
  int speed_set = 0;
  double alpha = 0.2;  // [rad/s²]
};

SafetyCase make_safety_case(const SafetyParams& params, int index);

struct SafetyRow {
  int case_index = 0;
  std::uint64_t case_seed = 0;
  int speed_set = 0;
  double alpha = 0.0;
  Method method = Method::modified;
  std::string model;
  std::string robot;
  MotionState start;
  Vec2 destination;
  ClosedLoopResult result;
};

/// Runs every case with every method, model and robot; rows come back sorted by case, then in the order of
/// params.methods, params.models and params.robots. `progress` (may be empty) is called from the workers,
/// serialised, with the number of cases done; `cancel`, when set, stops the workers early.
std::vector<SafetyRow> run_safety(const SafetyParams& params,
                                  const std::function<void(int done)>& progress = {},
                                  const std::atomic<bool>* cancel = nullptr);

/// Per method, model and robot.
struct SafetySummary {
  Method method = Method::modified;
  std::string model;
  std::string robot;
  int runs = 0;
  int arrived = 0, blocked = 0, no_progress = 0, time_limit = 0;
  long steps = 0, vetoed = 0;  // planning steps, and chosen tentacles refused for what the robot would drive
  long unusable_measurements = 0;  // planning steps skipped for a measured state out of the core's range
  std::array<int, kClaimKinds> collided{};  // runs whose footprint collided under each claim
  int claimed = 0;  // runs that collided while chosen or committed: the number that must be 0
  std::array<double, kClaimKinds> closest{};  // least clearance under each claim over the runs [m]
};

std::vector<SafetySummary> summarize_safety(const std::vector<SafetyRow>& rows, const SafetyParams& params);

}  // namespace tentacles
