// core.hpp's implementation with the library (C++20). No ROS here.

#include "tentacles_ros/core.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string_view>

#include "tentacles/collision.hpp"
#include "tentacles/error.hpp"
#include "tentacles/follower.hpp"
#include "tentacles/io/map_server.hpp"
#include "tentacles/limits.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/session.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles/speed_set.hpp"
#include "tentacles/world.hpp"

namespace tentacles_ros::core {

namespace t = tentacles;

namespace {

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

t::Pose to_library(const Pose& p) {
  return {p.x, p.y, p.theta};
}
Pose from_library(const t::Pose& p) {
  return {p.x, p.y, p.theta};
}
t::MotionState to_library(const State& s) {
  return {to_library(s.pose), s.yaw_rate};
}

/// Runs `f`, turning the library's InvalidArgument (and map_server's runtime_error) into Error.
template <class F>
auto translated(F&& f) {
  try {
    return f();
  } catch (const t::InvalidArgument& e) {
    throw Error(e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const Error*>(&e)) throw;
    throw Error(e.what());
  }
}

t::PlannerConfig to_library(const PlannerSettings& s) {
  t::PlannerConfig c;
  try {
    c.method = t::parse_method(s.method);
  } catch (const t::InvalidArgument&) {
    throw Error("method = \"" + s.method + "\": must be modified or classic");
  }
  if (s.check == "fast")
    c.check_mode = t::CheckMode::fast;
  else if (s.check == "reference")
    c.check_mode = t::CheckMode::reference;
  else
    throw Error("check = \"" + s.check + "\": must be fast or reference");
  c.speed_set = s.speed_set;
  c.candidate_checks = t::CandidateChecks::all;  // the candidate markers show every verdict
  c.pattern.speed_scale = s.speed_scale;
  c.pattern.length_scale = s.length_scale;
  c.sigma = s.sigma;
  c.goal_weight = s.goal_weight;
  c.time_weight = s.time_weight;
  c.clearance_weight = s.clearance_weight;
  c.wanted_clearance = s.wanted_clearance;
  c.arrival_tolerance = s.arrival_tolerance;
  c.max_iterations = s.max_iterations;
  c.progress_window = s.progress_window;
  c.min_progress = s.min_progress;
  c.control_period = s.control_period;
  c.dead_end_check = s.dead_end_check;
  translated([&] {
    t::validate(c);
    return 0;
  });
  return c;
}

t::Robot to_library(const Robot& r) {
  t::Robot robot;
  robot.name = r.name;
  robot.track_width = r.track_width;
  for (const Point& p : r.footprint) robot.footprint.vertices.push_back({p.x, p.y});
  return robot;
}

// The library's robot owns α: the planner's is the settings'.
t::Robot planned_robot(const Robot& r, const PlannerSettings& s) {
  t::Robot robot = to_library(r);
  robot.rotational_acceleration = s.rotational_acceleration;
  return robot;
}

// The simulated robot's limits, which the library's simulator takes from a Robot.
t::Robot model_robot(const ModelSettings& s) {
  t::Robot robot;
  robot.track_width = s.track_width;
  robot.rotational_acceleration = s.rotational_acceleration;
  return robot;
}

t::RobotModelParams to_library(const ModelSettings& s) {
  t::RobotModelParams p;
  try {
    p.kind = t::parse_robot_model(s.kind);
  } catch (const t::InvalidArgument&) {
    throw Error("robot_model = \"" + s.kind + "\": must be thesis or realistic");
  }
  p.command_latency = s.latency;
  p.motor_time_constant = s.motor_lag;
  p.wheel_acceleration_limit = s.wheel_accel;
  p.wheel_speed_noise = s.wheel_noise;
  p.noise_seed = s.seed;
  if (p.kind == t::RobotModelKind::thesis &&
      (s.latency != 0.0 || s.motor_lag != 0.0 || s.wheel_accel != 0.0 || s.wheel_noise != 0.0))
    throw Error(
        "robot_model = \"thesis\": latency, motor_lag, wheel_accel and wheel_noise are the realistic "
        "model's; set robot_model realistic or leave them 0");
  translated([&] {
    t::validate(p);
    return 0;
  });
  return p;
}

Verdict from_library(t::Elimination reason) {
  switch (reason) {
    case t::Elimination::none:
      return Verdict::feasible;
    case t::Elimination::obstacle:
      return Verdict::obstacle;
    case t::Elimination::boundary:
      return Verdict::boundary;
    case t::Elimination::off_map:
      return Verdict::off_map;
  }
  return Verdict::obstacle;
}

/// The first `length` metres of a tentacle, every `spacing` metres and at the end.
std::vector<t::MotionState> sample(const t::Tentacle& tentacle, double length, double spacing) {
  length = std::clamp(length, 0.0, tentacle.length());
  std::vector<t::MotionState> states;
  t::TentacleSample cursor{0.0, 0.0, tentacle.start()};
  states.push_back(cursor.state);
  const auto steps = std::max(1L, static_cast<long>(std::ceil(length / spacing - 1e-9)));
  for (long n = 1; n <= steps; ++n) {
    cursor = tentacle.step(cursor, n == steps ? length : length * static_cast<double>(n) / steps);
    states.push_back(cursor.state);
  }
  return states;
}

std::vector<Candidate> candidates_of(const t::StepResult& step, int points_per_candidate) {
  std::vector<Candidate> out;
  out.reserve(step.tentacles.size());
  for (std::size_t i = 0; i < step.tentacles.size(); ++i) {
    const t::CandidateVerdict& v = step.verdicts[i];
    Candidate c;
    c.index = step.tentacles[i].index();
    c.verdict = from_library(v.reason);
    c.chosen = step.chosen && *step.chosen == static_cast<int>(i);
    c.dead_end = v.dead_end;
    c.checked_length = v.checked_length;
    if (points_per_candidate > 1) {
      const double spacing = std::max(v.checked_length / (points_per_candidate - 1), 1e-9);
      for (const auto& s : sample(step.tentacles[i], v.checked_length, spacing))
        c.points.push_back({s.pose.x, s.pose.y});
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::string counts_text(const t::EliminationCounts& counts) {
  return std::to_string(counts[1]) + " by obstacles, " + std::to_string(counts[2]) + " by boundaries, " +
         std::to_string(counts[3]) + " off the map";
}

bool inside_convex(const std::vector<t::Vec2>& polygon, t::Vec2 p) {
  if (polygon.size() < 3) return false;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const t::Vec2 a = polygon[i], b = polygon[(i + 1) % polygon.size()];
    if (t::cross(b - a, p - a) < 0.0) return false;
  }
  return true;
}

// The distance between two convex polygons given counter-clockwise (either may be a single point); 0 when
// they touch or overlap.
double polygon_distance(const std::vector<t::Vec2>& a, const std::vector<t::Vec2>& b) {
  for (const auto& p : a)
    if (inside_convex(b, p)) return 0.0;
  for (const auto& p : b)
    if (inside_convex(a, p)) return 0.0;
  double best = INFINITY;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const t::Vec2 a0 = a[i], a1 = a[(i + 1) % a.size()];
    for (std::size_t j = 0; j < b.size(); ++j) {
      const t::Vec2 b0 = b[j], b1 = b[(j + 1) % b.size()];
      if (t::segments_intersect(a0, a1, b0, b1)) return 0.0;
      best = std::min({best, t::distance_to_segment(a0, b0, b1), t::distance_to_segment(b0, a0, a1)});
    }
  }
  return best;
}

}  // namespace

// --- settings
// ------------------------------------------------------------------------------------------------

PlannerSettings default_planner_settings() {
  const t::PlannerConfig c;
  PlannerSettings s;
  s.method = std::string(t::to_string(c.method));
  s.speed_set = c.speed_set;
  s.rotational_acceleration = t::Robot{}.rotational_acceleration;  // the robot's α
  s.speed_scale = c.pattern.speed_scale;
  s.length_scale = c.pattern.length_scale;
  s.sigma = c.sigma;
  s.goal_weight = c.goal_weight;
  s.time_weight = c.time_weight;
  s.clearance_weight = c.clearance_weight;
  s.wanted_clearance = c.wanted_clearance;
  s.arrival_tolerance = c.arrival_tolerance;
  s.max_iterations = c.max_iterations;
  s.progress_window = c.progress_window;
  s.min_progress = c.min_progress;
  s.control_period = c.control_period;
  s.dead_end_check = c.dead_end_check;
  s.check = c.check_mode == t::CheckMode::fast ? "fast" : "reference";
  return s;
}

void validate(const PlannerSettings& settings) {
  to_library(settings);
  translated([&] {
    t::validate(planned_robot(Robot{"", {}, t::Robot{}.track_width}, settings));  // its α
    return 0;
  });
}

double set_speed(const PlannerSettings& settings) {
  const t::PlannerConfig c = to_library(settings);
  return translated([&] { return t::SpeedSet(c.pattern, c.speed_set).speed(); });
}

double library_max_speed() {
  return t::kMaxSpeed;
}
double library_max_yaw_rate() {
  return t::kMaxYawRate;
}

double ramp_yaw_rate(double target, std::optional<double> last, double measured, double max_step) {
  const double from = last.value_or(measured);
  return std::clamp(target, from - max_step, from + max_step);
}

double max_step_yaw_rate(const PlannerSettings& settings) {
  const t::PlannerConfig c = to_library(settings);
  return translated([&] {
    const t::SpeedSet set(c.pattern, c.speed_set);
    double fastest = 0.0;
    for (int j = 0; j < set.tentacle_count(); ++j) fastest = std::max(fastest, std::abs(set.yaw_rate(j)));
    return fastest / c.sigma;
  });
}

Robot named_robot(const std::string& name) {
  t::Robot r;
  if (name == "norma")
    r = t::norma();
  else if (name == "point")
    r = t::point_robot();
  else
    throw Error("robot = \"" + name + "\": must be norma or point");
  Robot robot;
  robot.name = r.name;
  robot.track_width = r.track_width;
  for (const t::Vec2& v : r.footprint.vertices) robot.footprint.push_back({v.x, v.y});
  return robot;
}

void validate(const Robot& robot) {
  translated([&] {
    t::validate(to_library(robot));
    return 0;
  });
}

std::vector<Point> footprint_at(const Robot& robot, const Pose& pose) {
  std::vector<Point> out;
  for (const t::Vec2& v : to_library(robot).footprint.at(to_library(pose))) out.push_back({v.x, v.y});
  return out;
}

Robot padded(const Robot& robot, double padding) {
  if (!(padding >= 0.0) || !std::isfinite(padding))
    throw Error("footprint_padding = " + number(padding) + ": must be a finite number >= 0 [m]");
  validate(robot);
  if (padding == 0.0) return robot;
  Robot out = robot;
  out.footprint.clear();
  for (const t::Vec2& v : t::inflate(to_library(robot).footprint, padding).vertices)
    out.footprint.push_back({v.x, v.y});
  return out;
}

ModelSettings default_model_settings() {
  const t::RobotModelParams p;
  ModelSettings s;
  s.kind = std::string(t::to_string(p.kind));
  s.track_width = t::Robot{}.track_width;
  s.rotational_acceleration = t::Robot{}.rotational_acceleration;
  s.latency = p.command_latency;
  s.motor_lag = p.motor_time_constant;
  s.wheel_accel = p.wheel_acceleration_limit;
  s.wheel_noise = p.wheel_speed_noise;
  s.seed = p.noise_seed;
  return s;
}

void validate(const ModelSettings& settings) {
  to_library(settings);
  translated([&] {
    t::validate(model_robot(settings));
    return 0;
  });
}

// --- maps
// ----------------------------------------------------------------------------------------------------

struct Map::Impl {
  std::shared_ptr<const t::CollisionMap> map;
};

Map Map::from_grid(const Grid& grid, bool unknown_is_free) {
  if (grid.width <= 0 || grid.height <= 0)
    throw Error("map is " + std::to_string(grid.width) + " x " + std::to_string(grid.height) +
                " cells: must have at least one");
  const double cells = static_cast<double>(grid.width) * grid.height;
  if (static_cast<double>(grid.data.size()) != cells)
    throw Error("map data has " + std::to_string(grid.data.size()) + " cells, width x height = " +
                std::to_string(grid.width) + " x " + std::to_string(grid.height));
  auto world = std::make_shared<t::World>();
  world->unknown_is_free = unknown_is_free;
  translated([&] {
    t::GridInfo info;
    info.width = grid.width;
    info.height = grid.height;
    info.resolution = grid.resolution;
    info.origin = to_library(grid.origin);
    world->grid = t::OccupancyGrid(info);
    std::copy(grid.data.begin(), grid.data.end(), world->grid.data().begin());
    return 0;
  });
  auto impl = std::make_shared<Impl>();
  impl->map = std::make_shared<const t::CollisionMap>(std::move(world));
  return Map(std::move(impl));
}

Map Map::load(const std::string& yaml_path, bool unknown_is_free) {
  auto world = std::make_shared<t::World>();
  world->unknown_is_free = unknown_is_free;
  world->grid = translated([&] { return t::io::load_map_server(yaml_path); });
  auto impl = std::make_shared<Impl>();
  impl->map = std::make_shared<const t::CollisionMap>(std::move(world));
  return Map(std::move(impl));
}

Grid Map::grid() const {
  const t::OccupancyGrid& g = impl_->map->grid();
  Grid out;
  out.width = g.width();
  out.height = g.height();
  out.resolution = g.resolution();
  out.origin = from_library(g.info().origin);
  out.data = g.data();
  return out;
}

bool Map::obstacle(int x, int y) const {
  return impl_->map->grid().contains_cell(x, y) && impl_->map->obstacle(x, y);
}

std::string Map::collision(const Robot& robot, const Pose& pose) const {
  const t::CollisionChecker checker(impl_->map, to_library(robot));
  const t::Elimination reason = checker.check_pose(to_library(pose));
  return reason == t::Elimination::none ? "" : std::string(t::to_string(reason));
}

double Map::clearance(const Robot& robot, const Pose& pose, double limit) const {
  const t::CollisionMap& map = *impl_->map;
  const t::OccupancyGrid& grid = map.grid();
  const double r = grid.resolution();
  // In continuous cell coordinates every cell is a unit square.
  std::vector<t::Vec2> outline;
  for (const t::Vec2& v : to_library(robot).footprint.at(to_library(pose))) {
    const t::GridPoint g = grid.to_grid(v.x, v.y);
    outline.push_back({g.x, g.y});
  }
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const auto& v : outline) {
    x0 = std::min(x0, v.x), y0 = std::min(y0, v.y);
    x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
  }
  const double reach = limit / r;
  const int i0 = std::max(0, static_cast<int>(std::floor(x0 - reach)));
  const int j0 = std::max(0, static_cast<int>(std::floor(y0 - reach)));
  const int i1 = std::min(grid.width() - 1, static_cast<int>(std::floor(x1 + reach)));
  const int j1 = std::min(grid.height() - 1, static_cast<int>(std::floor(y1 + reach)));
  double best = reach;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      if (!map.obstacle(i, j)) continue;
      // A cheap bound first: the gap between the square and the outline's bounding box.
      const double dx = std::max({0.0, x0 - (i + 1), i - x1}), dy = std::max({0.0, y0 - (j + 1), j - y1});
      if (std::hypot(dx, dy) >= best) continue;
      const double fi = i, fj = j;
      best =
          std::min(best, polygon_distance(outline, {{fi, fj}, {fi + 1, fj}, {fi + 1, fj + 1}, {fi, fj + 1}}));
      if (best == 0.0) return 0.0;
    }
  }
  return std::min(best * r, limit);
}

// --- planning
// ------------------------------------------------------------------------------------------------

struct PlanRun::Impl {
  t::PlanResult plan;
  t::MotionState start;
  std::optional<t::PlanFollower> follower;
  std::string status;
};

PlanRun::PlanRun(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PlanRun::~PlanRun() = default;

bool PlanRun::arrived() const {
  return impl_->plan.status == t::PlanStatus::arrived;
}
const std::string& PlanRun::status() const {
  return impl_->status;
}
const std::string& PlanRun::message() const {
  return impl_->plan.message;
}
int PlanRun::segment_count() const {
  return static_cast<int>(impl_->plan.segments.size());
}
int PlanRun::segment_tentacle(int segment) const {
  return impl_->plan.segments.at(static_cast<std::size_t>(segment)).tentacle.index();
}
double PlanRun::length() const {
  return impl_->plan.length();
}
double PlanRun::duration() const {
  return impl_->plan.duration();
}
double PlanRun::last_speed() const {
  return impl_->plan.segments.empty() ? 0.0 : impl_->plan.segments.back().tentacle.speed();
}

std::vector<Pose> PlanRun::path(double spacing) const {
  std::vector<Pose> out;
  for (const t::PathPoint& p : translated([&] { return t::path_points(impl_->plan, impl_->start, spacing); }))
    out.push_back({p.x, p.y, p.theta});
  return out;
}

std::vector<Candidate> PlanRun::candidates(int segment, int points_per_candidate) const {
  const t::Segment& s = impl_->plan.segments.at(static_cast<std::size_t>(segment));
  return candidates_of(impl_->plan.steps.at(static_cast<std::size_t>(s.step)), points_per_candidate);
}

FollowOutput PlanRun::follow(const Pose& measured, double control_period) {
  if (!impl_->follower) throw Error("follow: the plan has no segments to follow");
  const t::PlanFollower::Output o = impl_->follower->update(to_library(measured), control_period);
  FollowOutput out;
  out.command = {o.command.speed, o.command.yaw_rate};
  out.segment = o.segment;
  out.progress = o.progress;
  out.path_error = o.path_error;
  out.lateral_error = o.lateral_error;
  out.finished = o.finished;
  out.off_path = o.off_path;
  return out;
}

double PlanRun::progress() const {
  return impl_->follower ? impl_->follower->progress() : 0.0;
}

struct Planner::Impl {
  t::Planner planner;
};

Planner::Planner(const Map& map, const Robot& robot, const PlannerSettings& settings) {
  const t::PlannerConfig config = to_library(settings);
  impl_ = translated([&] {
    return std::make_unique<Impl>(Impl{t::Planner(map.impl().map, planned_robot(robot, settings), config)});
  });
}

Planner::~Planner() = default;
Planner::Planner(Planner&&) noexcept = default;
Planner& Planner::operator=(Planner&&) noexcept = default;

std::optional<std::string> Planner::check_destination(const Point& goal) const {
  const t::DestinationCheck check = impl_->planner.check_destination({goal.x, goal.y});
  if (check.valid) return std::nullopt;
  return check.reason;
}

double Planner::zoom(double distance_to_goal, double total_distance) const {
  return t::zoom_in_rate(distance_to_goal, total_distance, impl_->planner.config().sigma);
}

Step Planner::step(const State& state, const Point& goal, double zoom, double travelled,
                   int points_per_candidate, double path_spacing) const {
  const t::StepResult r = translated([&] {
    return impl_->planner.step(to_library(state), {goal.x, goal.y}, zoom, travelled);
  });
  Step out;
  out.zoom = r.zoom;
  out.chosen = r.chosen;
  out.candidates = candidates_of(r, points_per_candidate);
  for (std::size_t i = 0; i < 4; ++i) out.counts[i] = r.counts[i];
  out.dead_ends = r.dead_ends;
  if (r.chosen) {
    const t::Tentacle& chosen = r.tentacles[*r.chosen];
    out.command = {chosen.speed(), chosen.yaw_rate()};
    for (const auto& s : sample(chosen, r.verdicts[*r.chosen].checked_length, path_spacing))
      out.chosen_path.push_back(from_library(s.pose));
  } else {
    // Planner::plan's wording, so that the node and the CLI say the same.
    out.message = r.feasible() == 0 ? "every one of the " + std::to_string(r.tentacles.size()) +
                                          " tentacles is blocked (" + counts_text(r.counts) + "): stopping"
                                    : "all " + std::to_string(r.feasible()) +
                                          " feasible tentacles lead into dead ends, the other " +
                                          std::to_string(r.tentacles.size() - r.feasible()) +
                                          " are blocked (" + counts_text(r.counts) + "): stopping";
  }
  return out;
}

std::unique_ptr<PlanRun> Planner::plan(const State& start, const Point& goal,
                                       const FollowerGains& gains) const {
  auto impl = std::make_unique<PlanRun::Impl>();
  impl->start = to_library(start);
  impl->plan = translated([&] { return impl_->planner.plan(impl->start, {goal.x, goal.y}); });
  impl->status = std::string(t::to_string(impl->plan.status));
  if (impl->plan.status == t::PlanStatus::arrived && !impl->plan.segments.empty())
    impl->follower.emplace(impl->plan, impl->start,
                           tentacles::FollowerGains{gains.lateral, gains.heading, gains.max_path_error});
  return std::unique_ptr<PlanRun>(new PlanRun(std::move(impl)));
}

// --- the receding horizon
// ------------------------------------------------------------------------------------

namespace {

SessionStatus from_library(t::SessionStatus status) {
  switch (status) {
    case t::SessionStatus::driving:
      return SessionStatus::driving;
    case t::SessionStatus::committed:
      return SessionStatus::committed;
    case t::SessionStatus::arrived:
      return SessionStatus::arrived;
    case t::SessionStatus::blocked:
      return SessionStatus::blocked;
    case t::SessionStatus::no_progress:
      return SessionStatus::no_progress;
    case t::SessionStatus::iteration_limit:
      return SessionStatus::iteration_limit;
    case t::SessionStatus::destination_invalid:
      return SessionStatus::destination_invalid;
    case t::SessionStatus::unusable_measurement:
      return SessionStatus::unusable_measurement;
  }
  return SessionStatus::blocked;
}

t::SessionStatus to_library(SessionStatus status) {
  for (const t::SessionStatus s :
       {t::SessionStatus::driving, t::SessionStatus::committed, t::SessionStatus::arrived,
        t::SessionStatus::blocked, t::SessionStatus::no_progress, t::SessionStatus::iteration_limit,
        t::SessionStatus::destination_invalid, t::SessionStatus::unusable_measurement})
    if (from_library(s) == status) return s;
  return t::SessionStatus::blocked;
}

t::SessionParams to_library(const SessionSettings& s) {
  t::SessionParams p;
  p.progress_timeout = s.progress_timeout;
  p.commitment_tolerance = s.commitment_tolerance;
  p.min_commitment_length = s.min_commitment_length;
  translated([&] {
    t::validate(p);
    return 0;
  });
  return p;
}

}  // namespace

std::string to_string(SessionStatus status) {
  return std::string(t::to_string(to_library(status)));
}

bool is_final(SessionStatus status) {
  return t::is_final(to_library(status));
}

void validate(const SessionSettings& settings) {
  to_library(settings);
}

struct Session::Impl {
  // The session's own copy of the planner, which the library's session refers to: use() replaces it in
  // place, so that a new map changes the world and nothing of the session's state.
  t::Planner planner;
  t::PlanningSession session;
  t::Vec2 goal;

  Impl(const t::Planner& p, t::Vec2 g, const t::MotionState& start, const t::SessionParams& params)
      : planner(p), session(planner, g, start, params), goal(g) {}
};

Session::Session(const Planner& planner, const Point& goal, const State& start,
                 const SessionSettings& settings) {
  const t::SessionParams params = to_library(settings);
  impl_ = translated([&] {
    return std::make_unique<Impl>(planner.impl_->planner, t::Vec2{goal.x, goal.y}, to_library(start), params);
  });
}

Session::~Session() = default;

SessionUpdate Session::update(const State& measured, double speed, double time, bool plan,
                              int points_per_candidate, double path_spacing) {
  t::SessionInput input;
  input.time = time;
  input.measured = to_library(measured);
  input.measured_speed = speed;
  input.plan = plan;
  const t::SessionUpdate u = translated([&] { return impl_->session.update(input); });
  SessionUpdate out;
  out.status = from_library(u.status);
  out.command = {u.command.speed, u.command.yaw_rate};
  out.zoom = u.zoom;
  out.message = u.message;
  out.distance = std::hypot(impl_->goal.x - measured.pose.x, impl_->goal.y - measured.pose.y);
  if (u.tentacle) {
    out.tentacle = u.tentacle->index();
    if (u.step) {
      if (!(path_spacing > 0.0)) throw Error("path_spacing = " + number(path_spacing) + ": must be > 0 [m]");
      for (const auto& s : sample(*u.tentacle, u.checked_length, path_spacing))
        out.path.push_back(from_library(s.pose));
    }
  }
  if (u.step) {
    out.planned = true;
    out.candidates = candidates_of(*u.step, points_per_candidate);
  }
  return out;
}

void Session::use(const Planner& planner) {
  impl_->planner = planner.impl_->planner;
}

SessionStatus Session::status() const {
  return from_library(impl_->session.status());
}
double Session::total_distance() const {
  return impl_->session.total_distance();
}
double Session::travelled() const {
  return impl_->session.travelled();
}
int Session::steps() const {
  return impl_->session.steps();
}
int Session::committed_steps() const {
  return impl_->session.committed_steps();
}

// --- simulation
// ----------------------------------------------------------------------------------------------

struct Simulator::Impl {
  t::DifferentialDriveSimulator simulator;
};

Simulator::Simulator(const ModelSettings& settings) {
  const t::RobotModelParams p = to_library(settings);
  impl_ = translated(
      [&] { return std::make_unique<Impl>(Impl{t::DifferentialDriveSimulator(model_robot(settings), p)}); });
}

Simulator::~Simulator() = default;

void Simulator::reset(const State& state, double speed) {
  translated([&] {
    impl_->simulator.reset(to_library(state), speed);
    return 0;
  });
}

void Simulator::command(const Command& command) {
  translated([&] {
    impl_->simulator.command({command.speed, command.yaw_rate});
    return 0;
  });
}

void Simulator::advance(double duration) {
  translated([&] {
    impl_->simulator.advance(duration);
    return 0;
  });
}

SimState Simulator::state() const {
  const t::RobotState& s = impl_->simulator.state();
  return {s.time, from_library(s.pose), s.speed, s.yaw_rate};
}

}  // namespace tentacles_ros::core
