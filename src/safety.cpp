#include "tentacles/safety.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "check.hpp"
#include "tentacles/speed_set.hpp"

namespace tentacles {

std::vector<SafetyModel> safety_models() {
  return {{"thesis", RobotModelParams{}}, {"realistic", documented_realistic_model()}};
}

PlannerConfig chair_planner_config() {
  PlannerConfig config;
  config.pattern.length_scale = 0.1;
  config.goal_weight = 4.0;
  config.time_weight = 0.25;
  config.arrival_tolerance = 0.5;
  return config;
}

void validate(const SafetyMapParams& m) {
  detail::require_above("min_side", m.min_side, 0.0, kMaxSafetyMapSide, "m");
  detail::require_in("max_side", m.max_side, m.min_side, kMaxSafetyMapSide, "m");
  detail::require_in("resolution", m.resolution, kMinResolution, kMaxResolution, "m/cell");
  const double side_cells = std::ceil(m.max_side / m.resolution - 1e-9);
  detail::require_at_most("cells", side_cells * side_cells, kMaxCells,
                          "the largest map, " + detail::format_number(m.max_side) + " m square at " +
                              detail::format_number(m.resolution) + " m/cell");
  detail::require_count("min_obstacles", m.min_obstacles, 0, kMaxRandomObstacles);
  detail::require_count("max_obstacles", m.max_obstacles, m.min_obstacles, kMaxRandomObstacles);
  detail::require_above("min_obstacle", m.min_obstacle, 0.0, kMaxShapeSize, "m");
  detail::require_in("max_obstacle", m.max_obstacle, m.min_obstacle, kMaxShapeSize, "m");
  detail::require_count("max_walls", m.max_walls, 0, kMaxSafetyWalls);
  detail::require_above("min_wall", m.min_wall, 0.0, kMaxShapeSize, "m");
  detail::require_in("max_wall", m.max_wall, m.min_wall, kMaxShapeSize, "m");
  detail::require_above("min_goal_distance", m.min_goal_distance, 0.0, kMaxSafetyMapSide, "m");
  detail::require_in("max_goal_distance", m.max_goal_distance, m.min_goal_distance, kMaxSafetyMapSide, "m");
  detail::require_in("keep_clear", m.keep_clear, 0.0, kMaxSafetyMapSide, "m");
  detail::require_in("edge_margin", m.edge_margin, 0.0, kMaxSafetyMapSide, "m");
  // The start and a destination must fit: the smallest map holds the longest start-to-destination distance.
  if (!(m.max_goal_distance < m.min_side - 2.0 * m.edge_margin))
    detail::fail(
        "max_goal_distance", m.max_goal_distance,
        "< min_side - 2 edge_margin = " + detail::format_number(m.min_side - 2.0 * m.edge_margin) + " m");
}

namespace {

// A run's planner configuration and robot model, the robot at the case's α, and the robot as its planner
// checks it: the footprint grown by what the robot may stray from the checked path.
struct RunSetup {
  PlannerConfig config;
  RobotModelParams model;
  Robot robot;
  Robot padded;
};

RunSetup run_setup(const SafetyParams& p, Method method, int speed_set, double alpha,
                   const SafetyModel& model, const Robot& robot) {
  RunSetup run;
  run.config = p.planner;
  run.config.method = method;
  run.config.speed_set = speed_set;
  run.model = model.params;
  run.robot = robot;
  run.robot.rotational_acceleration = alpha;
  run.padded = run.robot;
  run.padded.footprint =
      inflate(robot.footprint,
              tracking_margin(run.robot, run.model, p.loop, SpeedSet(run.config.pattern, speed_set).speed(),
                              robot.footprint.circumscribed_radius()));
  return run;
}

// What a case draws from: the speed sets, α and the map.
void validate_draws(const SafetyParams& p) {
  if (p.speed_sets.empty()) throw InvalidArgument("speed_sets: must name at least one set");
  for (int k : p.speed_sets) validate_speed_set(p.planner.pattern, k);
  detail::require_in("min_alpha", p.min_alpha, kMinRotationalAcceleration, kMaxRotationalAcceleration,
                     "rad/s^2");
  detail::require_in("max_alpha", p.max_alpha, p.min_alpha, kMaxRotationalAcceleration, "rad/s^2");
  validate(p.map);
}

template <typename T, typename Key>
void require_each_once(std::string_view field, const std::vector<T>& items, Key key) {
  for (std::size_t i = 0; i < items.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (key(items[i]) == key(items[j]))
        throw InvalidArgument(std::string(field) + ": must name each once (" + std::string(key(items[i])) +
                              " twice)");
}

}  // namespace

void validate(const SafetyParams& p) {
  detail::require_count("cases", p.cases, 1, kMaxSafetyCases);
  detail::require_count("jobs", p.jobs, 1, kMaxSweepJobs);
  validate_draws(p);
  if (p.methods.empty()) throw InvalidArgument("methods: must name at least one method");
  if (p.models.empty()) throw InvalidArgument("models: must name at least one robot model");
  if (p.robots.empty()) throw InvalidArgument("robots: must name at least one robot");
  require_each_once("methods", p.methods, [](Method m) { return to_string(m); });
  require_each_once("models", p.models, [](const SafetyModel& m) { return std::string_view(m.name); });
  require_each_once("robots", p.robots, [](const Robot& r) { return std::string_view(r.name); });
  detail::require_at_most("runs",
                          static_cast<double>(p.cases) * static_cast<double>(p.methods.size()) *
                              static_cast<double>(p.models.size()) * static_cast<double>(p.robots.size()),
                          kMaxSafetyRuns, "cases x methods x models x robots");
  validate(p.loop);
  validate(p.planner);
  for (const SafetyModel& model : p.models) validate(model.params);
  for (const Robot& robot : p.robots) validate(robot);
  const auto probe = std::make_shared<const CollisionMap>(
      std::make_shared<const World>(empty_world(p.map.resolution, p.map.resolution, p.map.resolution)));
  for (int k : p.speed_sets)
    for (Method method : p.methods)
      for (const SafetyModel& model : p.models)
        for (const Robot& robot : p.robots)
          for (double alpha : {p.min_alpha, p.max_alpha}) try {
              const RunSetup run = run_setup(p, method, k, alpha, model, robot);
              const Planner planner(probe, run.padded, run.config);
              validate(run.model);
            } catch (const InvalidArgument& e) {
              throw InvalidArgument("speed set " + std::to_string(k) + ", " + std::string(to_string(method)) +
                                    ", model " + model.name + ", robot " + robot.name + ", alpha " +
                                    detail::format_number(alpha) + ": " + e.what());
            }
}

SafetyCase make_safety_case(const SafetyParams& p, int index) {
  detail::require_count("case index", index, 0, kMaxSafetyCases - 1);
  validate_draws(p);
  const SafetyMapParams& m = p.map;
  SafetyCase c;
  c.index = index;
  c.seed = sweep_map_seed(p.seed, index);
  // std::mt19937_64 is specified bit for bit; the distributions are not, so draw uniforms by hand.
  std::mt19937_64 rng(c.seed);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  };
  auto count = [&](int lo, int hi) {  // lo..hi
    return std::min(hi, lo + static_cast<int>(uniform(0.0, 1.0) * (hi - lo + 1)));
  };
  const auto set_count = static_cast<int>(p.speed_sets.size());
  c.speed_set = p.speed_sets[static_cast<std::size_t>(count(0, set_count - 1))];
  c.alpha = uniform(p.min_alpha, p.max_alpha);
  const double width = uniform(m.min_side, m.max_side), height = uniform(m.min_side, m.max_side);

  // A third of the maps have no boundary, a third a sidewalk's line, a third a road's two (4-10 m apart),
  // across the map at any angle.
  std::vector<Boundary> boundaries;
  const double kind = uniform(0.0, 1.0);
  if (kind >= 1.0 / 3.0) {
    const Vec2 centre{uniform(0.3 * width, 0.7 * width), uniform(0.3 * height, 0.7 * height)};
    const double angle = uniform(0.0, std::numbers::pi);
    const Vec2 along{std::cos(angle), std::sin(angle)}, left{-along.y, along.x};
    const double reach = width + height;  // past the map at both ends
    if (kind < 2.0 / 3.0) {
      boundaries.push_back({{centre - reach * along, centre + reach * along}, DrivableSide::left});
    } else {
      const double half_width = uniform(2.0, 5.0);
      const Vec2 right_edge = centre - half_width * left, left_edge = centre + half_width * left;
      boundaries.push_back({{right_edge - reach * along, right_edge + reach * along}, DrivableSide::left});
      boundaries.push_back({{left_edge - reach * along, left_edge + reach * along}, DrivableSide::right});
    }
  }
  auto placeable = [&](Vec2 q) {
    if (!(q.x >= m.edge_margin && q.x <= width - m.edge_margin && q.y >= m.edge_margin &&
          q.y <= height - m.edge_margin))
      return false;
    return std::all_of(boundaries.begin(), boundaries.end(), [&](const Boundary& b) {
      return !violates(b, {q}) && distance_to(b, q) >= m.keep_clear;
    });
  };
  constexpr int kAttempts = 10000;
  bool placed = false;
  Vec2 start{}, goal{};
  for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
    start = {uniform(0.0, width), uniform(0.0, height)};
    const double distance = uniform(m.min_goal_distance, m.max_goal_distance);
    const double bearing = uniform(-std::numbers::pi, std::numbers::pi);
    goal = start + distance * Vec2{std::cos(bearing), std::sin(bearing)};
    placed = placeable(start) && placeable(goal);
  }
  if (!placed)
    throw InvalidArgument("case " + std::to_string(index) + ": cannot place a start and a destination " +
                          detail::format_number(m.min_goal_distance) + "-" +
                          detail::format_number(m.max_goal_distance) + " m apart on the map");
  const SpeedSet set(p.planner.pattern, c.speed_set);
  // The tightest tentacle's, unzoomed, in the core's range.
  const double max_yaw_rate = std::min(kMaxYawRate, set.speed() * std::abs(set.curvature(0)));
  c.start = {{start.x, start.y, uniform(-std::numbers::pi, std::numbers::pi)},
             uniform(-max_yaw_rate, max_yaw_rate)};
  c.destination = goal;

  RandomMapParams clutter;
  clutter.obstacle_count = count(m.min_obstacles, m.max_obstacles);
  clutter.width = width;
  clutter.height = height;
  clutter.resolution = m.resolution;
  clutter.min_size = m.min_obstacle;
  clutter.max_size = m.max_obstacle;
  clutter.rotate_rectangles = true;
  clutter.keep_clear = m.keep_clear;
  clutter.seed = sweep_map_seed(c.seed, 0);
  World world = random_obstacle_world(clutter, {start, goal});
  const int walls = count(0, m.max_walls);
  for (int w = 0; w < walls; ++w)
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Shape wall = Rectangle{{uniform(0.0, width), uniform(0.0, height)},
                                   uniform(m.min_wall, m.max_wall),
                                   uniform(0.1, 0.3),
                                   uniform(0.0, std::numbers::pi)};
      if (distance_to(wall, start) < m.keep_clear || distance_to(wall, goal) < m.keep_clear) continue;
      world.obstacles.push_back(wall);
      rasterize(world.grid, wall);
      break;
    }
  world.boundaries = std::move(boundaries);
  c.world = std::make_shared<const World>(std::move(world));
  return c;
}

namespace {

// The noise seed of a run: its own per case and model (by name, so that it does not depend on which models
// run), the same for every method and robot, so that the methods meet the same wheels.
std::uint64_t noise_seed(const SafetyCase& c, const std::string& model) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;  // FNV-1a
  for (unsigned char ch : model) hash = (hash ^ ch) * 0x100000001b3ULL;
  return sweep_map_seed(c.seed ^ hash, 1);
}

std::vector<SafetyRow> run_case(const SafetyParams& p, const SafetyCase& c) {
  const auto map = std::make_shared<const CollisionMap>(c.world);
  {
    // Every case is valid for Norma, the largest robot: a bug, not bad input, if not.
    PlannerConfig config = p.planner;
    config.speed_set = c.speed_set;
    const Planner check(map, norma(), config);
    const DestinationCheck destination = check.check_destination(c.destination);
    if (!destination.valid)
      throw std::logic_error("safety case " + std::to_string(c.index) + ": " + destination.reason);
    if (check.checker().check_pose(c.start.pose) != Elimination::none)
      throw std::logic_error("safety case " + std::to_string(c.index) + ": the start collides");
  }
  std::vector<SafetyRow> rows;
  for (Method method : p.methods)
    for (std::size_t k = 0; k < p.models.size(); ++k)
      for (const Robot& robot : p.robots) {
        RunSetup run = run_setup(p, method, c.speed_set, c.alpha, p.models[k], robot);
        run.model.noise_seed = noise_seed(c, p.models[k].name);
        const Planner planner(map, run.padded, run.config);
        const CollisionChecker truth(map, robot);
        SafetyRow row;
        row.case_index = c.index;
        row.case_seed = c.seed;
        row.speed_set = c.speed_set;
        row.alpha = c.alpha;
        row.method = method;
        row.model = p.models[k].name;
        row.robot = robot.name;
        row.start = c.start;
        row.destination = c.destination;
        // The realistic model's runs start from rest, as a chair does, and the case's start speed and yaw
        // rate then go unused; the thesis model's start already moving at them (drive_closed_loop,
        // starts_at_rest()).
        row.result = drive_closed_loop(planner, truth, c.start, c.destination, run.model, p.loop);
        rows.push_back(std::move(row));
      }
  return rows;
}

}  // namespace

std::vector<SafetyRow> run_safety(const SafetyParams& p, const std::function<void(int done)>& progress,
                                  const std::atomic<bool>* cancel) {
  validate(p);
  std::vector<std::vector<SafetyRow>> per_case(static_cast<std::size_t>(p.cases));
  run_in_parallel(
      p.cases, p.jobs,
      [&](int index) { per_case[static_cast<std::size_t>(index)] = run_case(p, make_safety_case(p, index)); },
      progress, cancel);
  std::vector<SafetyRow> rows;
  for (auto& case_rows : per_case)
    for (auto& row : case_rows) rows.push_back(std::move(row));
  return rows;
}

std::vector<SafetySummary> summarize_safety(const std::vector<SafetyRow>& rows, const SafetyParams& p) {
  std::vector<SafetySummary> summary;
  for (Method method : p.methods)
    for (const SafetyModel& model : p.models)
      for (const Robot& robot : p.robots) {
        SafetySummary s;
        s.method = method;
        s.model = model.name;
        s.robot = robot.name;
        s.closest.fill(p.loop.clearance_limit);
        for (const SafetyRow& row : rows) {
          if (row.method != method || row.model != model.name || row.robot != robot.name) continue;
          const ClosedLoopResult& r = row.result;
          ++s.runs;
          s.arrived += r.outcome == LoopOutcome::arrived;
          s.blocked += r.outcome == LoopOutcome::blocked;
          s.no_progress += r.outcome == LoopOutcome::no_progress;
          s.time_limit += r.outcome == LoopOutcome::time_limit;
          s.steps += r.steps;
          s.vetoed += r.vetoed;
          s.unusable_measurements += r.unusable_measurements;
          for (std::size_t c = 0; c < kClaimKinds; ++c) {
            s.collided[c] += r.collision[c].has_value();
            s.closest[c] = std::min(s.closest[c], r.closest[c]);
          }
          s.claimed += r.collision[static_cast<std::size_t>(Claim::chosen)].has_value() ||
                       r.collision[static_cast<std::size_t>(Claim::committed)].has_value();
        }
        summary.push_back(s);
      }
  return summary;
}

}  // namespace tentacles
