#include "tentacles/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "angles.hpp"
#include "check.hpp"
#include "footprint_monitor.hpp"
#include "grid_geometry.hpp"
#include "obstacle_distance.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/session.hpp"

namespace tentacles {

std::string_view to_string(Claim claim) {
  switch (claim) {
    case Claim::none:
      return "none";
    case Claim::chosen:
      return "chosen";
    case Claim::committed:
      return "committed";
    case Claim::stopping:
      return "stopping";
    case Claim::turning:
      return "turning";
  }
  return "unknown";
}

bool claims_safety(Claim claim) {
  return claim == Claim::chosen || claim == Claim::committed || claim == Claim::turning;
}

std::string_view to_string(LoopOutcome outcome) {
  switch (outcome) {
    case LoopOutcome::arrived:
      return "arrived";
    case LoopOutcome::blocked:
      return "blocked";
    case LoopOutcome::no_progress:
      return "no_progress";
    case LoopOutcome::time_limit:
      return "time_limit";
    case LoopOutcome::destination_invalid:
      return "destination_invalid";
  }
  return "unknown";
}

void validate(const ClosedLoopParams& p) {
  detail::require_in("control_rate", p.control_rate, kMinControlRate, kMaxControlRate, "Hz");
  detail::require_count("ticks_per_replan", p.ticks_per_replan, 1, kMaxTicksPerReplan);
  detail::require_above("progress_timeout", p.progress_timeout, 0.0, kMaxLoopTime, "s");
  detail::require_above("time_limit", p.time_limit, 0.0, kMaxLoopTime, "s");
  detail::require_at_most("control ticks", std::ceil(p.time_limit * p.control_rate), kMaxLoopTicks,
                          "time_limit x control_rate");
  detail::require_above("clearance_limit", p.clearance_limit, 0.0, kMaxClearanceLimit, "m");
  if (p.goal_yaw) detail::require_finite("goal_yaw", *p.goal_yaw);
  if (p.crowd) {
    validate(p.crowd->lidar);
    validate(p.crowd->layer);
    detail::require_in("moving_speed", p.crowd->moving_speed, 0.0, kMaxMovingSpeed, "m/s");
    detail::require_in("slow_distance", p.crowd->slow_distance, 0.0, kMaxCrowdObstacleSize, "m");
    detail::require_in("yield_distance", p.crowd->yield_distance, 0.0, kMaxCrowdObstacleSize, "m");
    detail::require_in("yield_time", p.crowd->yield_time, 0.0, kMaxPause, "s");
    validate(p.crowd->tracker);
    validate(p.crowd->prediction);
    detail::require_in("turn_seen_within", p.crowd->turn_seen_within, 0.0, kMaxPause, "s");
  }
}

namespace {

// The distance between two segments that do not cross [m].
double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return std::min({distance_to_segment(a, c, d), distance_to_segment(b, c, d), distance_to_segment(c, a, b),
                   distance_to_segment(d, a, b)});
}

}  // namespace

double footprint_clearance(const CollisionChecker& checker, const Pose& pose, double limit) {
  detail::require_above("limit", limit, 0.0, kMaxClearanceLimit, "m");
  // The covering discs give a cheap lower bound; far from everything it settles the answer.
  if (checker.free_arc_length(pose, 0.0) >= limit) return limit;
  const OccupancyGrid& grid = checker.map().grid();
  const double resolution = grid.resolution();
  const std::vector<Vec2> outline = checker.robot().footprint.at(pose);
  double best = limit;  // [m]
  for (const Boundary& boundary : checker.map().world().boundaries) {
    if (violates(boundary, outline)) return 0.0;
    for (std::size_t i = 0; i + 1 < boundary.points.size(); ++i) {
      const Vec2 a = boundary.points[i], b = boundary.points[i + 1];
      if (outline.size() == 1) best = std::min(best, distance_to_segment(outline[0], a, b));
      for (std::size_t k = 0; outline.size() > 1 && k < outline.size(); ++k)
        best = std::min(best, segment_distance(outline[k], outline[(k + 1) % outline.size()], a, b));
    }
  }
  // In cells from here: the map's edge (a convex outline is nearest to it at a vertex), then obstacle
  // squares, in squared distances.
  best /= resolution;
  std::vector<Vec2> polygon;
  polygon.reserve(outline.size());
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const Vec2& v : outline) {
    const GridPoint g = grid.to_grid(v.x, v.y);
    if (!(g.x >= 0.0 && g.y >= 0.0 && g.x < grid.width() && g.y < grid.height())) return 0.0;
    best = std::min({best, g.x, g.y, grid.width() - g.x, grid.height() - g.y});
    polygon.push_back({g.x, g.y});
    min_x = std::min(min_x, g.x), max_x = std::max(max_x, g.x);
    min_y = std::min(min_y, g.y), max_y = std::max(max_y, g.y);
  }
  const double best2 = detail::obstacle_distance2(checker.map(), polygon, min_x, max_x, min_y, max_y, best);
  return std::min(limit, std::sqrt(best2) * resolution);
}

double tracking_margin(const Robot& robot, const RobotModelParams& model, const ClosedLoopParams& params,
                       double speed, double footprint_radius) {
  validate(robot);
  validate(model);
  validate(params);
  detail::require_in("speed", speed, 0.0, kMaxSpeed, "m/s");
  detail::require_in("footprint_radius", footprint_radius, 0.0, 2.0 * kMaxFootprintExtent, "m");
  if (model.kind == RobotModelKind::thesis) return 0.0;
  constexpr double kDeviations = 6.0;
  const double horizon =
      model.command_latency + model.motor_time_constant + params.ticks_per_replan / params.control_rate;
  const double speed_error = kDeviations * model.wheel_speed_noise;
  const double yaw_rate_error = 2.0 * kDeviations * model.wheel_speed_noise / robot.track_width +
                                2.0 * robot.rotational_acceleration * model.motor_time_constant;
  return speed_error * horizon + (speed + speed_error) * yaw_rate_error * horizon * horizon / 2.0 +
         footprint_radius * yaw_rate_error * horizon;
}

namespace {

using detail::FootprintMonitor;

// Drives a pose for `duration` seconds at `speed` while the yaw rate moves linearly from w0 to w1.
Pose drive_ramp(const Pose& pose, double speed, double w0, double w1, double duration) {
  if (speed <= 0.0) return {pose.x, pose.y, wrap_angle(pose.theta + 0.5 * (w0 + w1) * duration)};
  return advance(pose, w0 / speed, (w1 - w0) / (duration * speed * speed), speed * duration);
}

bool at_rest(const RobotState& s) {
  constexpr double kWheelAtRest = 1e-3;  // [m/s]
  return std::abs(s.left_wheel) < kWheelAtRest && std::abs(s.right_wheel) < kWheelAtRest &&
         s.reference_speed == 0.0 && s.reference_yaw_rate == 0.0;
}

// What the loop knows of the robot: the commands it sent, and the robot model's documented figures (α, the
// linear and wheel limits, the latency and the motor lag; not its noise). From these it foresees where the
// robot will be when a command takes effect, and what the robot will drive under a decision.
class Forecast {
 public:
  struct Asked {
    VelocityCommand sent;
    // What the robot's reference reaches by the tick's end if the command took effect at once: the speed
    // within the model's limits (a start, a stop), the yaw rate slewed at α (along v κ while the speed
    // changes) [m/s], [rad/s]. Filled in by record().
    double speed = 0.0, yaw_rate = 0.0;
  };
  struct Ahead {
    MotionState state;
    double length = 0.0;  // driven meanwhile [m]
    double speed = 0.0;   // last asked for, as the yaw rate [m/s]
  };

  // `at_rest`: the robot stands at the start; else it moves at `speed` with the start's yaw rate.
  // `robot` (its α and track width) outlives the forecast.
  Forecast(const Robot& robot, const RobotModelParams& model, const MotionState& start, double speed,
           bool at_rest, double period, bool ramp)
      : robot_(&robot), model_(model), period_(period), alpha_(robot.rotational_acceleration), ramp_(ramp) {
    const double v = at_rest ? 0.0 : speed, w = at_rest ? 0.0 : start.yaw_rate;
    start_ = {{v, w}, v, w};
    latency_ = model.kind == RobotModelKind::realistic ? model.command_latency : 0.0;
    // The robot answers a command this late: the latency, then the motor lag, which turns a slew-limited yaw
    // rate into the same ramp about one time constant later.
    delay_ = latency_ + (model.kind == RobotModelKind::realistic ? model.motor_time_constant : 0.0);
    // The robot's reference (speed and yaw rate) depends on nothing but the commands and the model's limits:
    // `reference_` follows it exactly, late by the latency as the robot is; `asked_reference_` follows it as
    // if every command took effect at once.
    RobotModelParams noiseless = model;
    noiseless.wheel_speed_noise = 0.0;
    reference_.emplace(robot, noiseless);
    RobotModelParams at_once = noiseless;
    at_once.command_latency = 0.0;
    at_once.motor_time_constant = 0.0;
    asked_reference_.emplace(robot, at_once);
    for (DifferentialDriveSimulator* s : {&*reference_, &*asked_reference_}) {
      if (at_rest)
        s->reset_at_rest(start.pose);
      else
        s->reset(start, speed);
    }
  }

  double latency() const { return latency_; }
  /// How late the robot answers a command: the latency and the motor lag; the state that a planning step
  /// plans from is predicted this far ahead [s].
  double delay() const { return delay_; }

  /// What to send at `tick` under a decision (none: stop). The yaw rate ramps at α from the last one sent to
  /// a moving robot, or after a stop from the yaw rate that the robot is asked for (the node ramps from the
  /// last yaw rate it sent, and from 0 after a stop and at the start, which drove a robot that was still
  /// turning back toward 0 first, off the tentacle planned from its measured yaw rate). A stop is never
  /// ramped: the robot brakes along its curvature by itself.
  Asked next(long tick, const std::optional<VelocityCommand>& decision) const {
    const Asked& last = at(tick - 1);
    const double previous = last.sent.speed != 0.0 ? last.sent.yaw_rate : last.yaw_rate;
    const double step = alpha_ * period_;
    const double target = decision ? decision->yaw_rate : 0.0;
    const double slewed = std::clamp(target, previous - step, previous + step);
    if (!decision) return {{0.0, 0.0}};
    return {{decision->speed, ramp_ ? slewed : target}};
  }
  void record(Asked asked) {
    for (DifferentialDriveSimulator* s : {&*reference_, &*asked_reference_}) {
      s->command(asked.sent);
      s->advance(period_);
    }
    asked.speed = asked_reference_->state().reference_speed;
    asked.yaw_rate = asked_reference_->state().reference_yaw_rate;
    asked_.push_back(asked);
  }

  /// The state from which a command sent at `tick` is driven: the measured pose carried on, over the delay,
  /// along what was asked before, and the yaw rate last asked for.
  Ahead predict(const Pose& measured, long tick) const {
    Ahead ahead{{measured, at(tick - 1).yaw_rate}, 0.0, at(tick - 1).speed};
    const double end = static_cast<double>(tick) * period_;
    double time = end - delay_;
    while (time < end - 1e-12) {
      // Within tick m the speed and the yaw rate move linearly from what tick m - 1 asked to what tick m
      // asked.
      const long m = static_cast<long>(std::floor(time / period_ + 1e-9));
      const double m_start = static_cast<double>(m) * period_, piece_end = std::min(end, m_start + period_);
      const Asked &from = at(m - 1), &to = at(m);
      auto between = [&](double a, double b, double t) { return a + (b - a) * (t - m_start) / period_; };
      const double v = 0.5 * (between(from.speed, to.speed, time) + between(from.speed, to.speed, piece_end));
      ahead.state.pose = drive_ramp(ahead.state.pose, v, between(from.yaw_rate, to.yaw_rate, time),
                                    between(from.yaw_rate, to.yaw_rate, piece_end), piece_end - time);
      ahead.length += std::abs(v) * (piece_end - time);  // a reverse (issue 13 points 5, 7) counts too
      time = piece_end;
    }
    return ahead;
  }

  /// Whether the footprint of `checker` is proven free along what the robot model, without its noise,
  /// drives from the measured state under the commands already sent and then `ticks` commands of the
  /// decision, until the last of them has been in effect for a period; and, with `then_stop`, on through a
  /// stop sent after them until the robot is at rest.
  bool drives_free(const RobotState& measured, long tick, const VelocityCommand& decision, int ticks,
                   bool then_stop, const CollisionChecker& checker, double limit, double reach,
                   const Tentacle* profile = nullptr) const {
    RobotModelParams model = model_;
    model.wheel_speed_noise = 0.0;
    model.command_latency = 0.0;  // the commands go in when they take effect
    const double now = static_cast<double>(tick) * period_;
    auto effect = [&](long m) { return static_cast<double>(m) * period_ + latency_ - now; };
    long first = tick - 1;  // the command in effect now, then those in flight
    while (first >= 0 && effect(first) > 1e-12) --first;
    // The wheels as measured, the reference as the commands made it.
    RobotState known = measured;
    known.time = 0.0;
    known.reference_speed = reference_->state().reference_speed;
    known.reference_yaw_rate = reference_->state().reference_yaw_rate;
    known.left_wheel = measured.speed - measured.yaw_rate * robot_->track_width / 2.0;
    known.right_wheel = measured.speed + measured.yaw_rate * robot_->track_width / 2.0;
    DifferentialDriveSimulator robot(*robot_, model);
    robot.reset(known, at(first).sent);
    ClosedLoopResult scratch;
    FootprintMonitor monitor(checker, limit, reach, scratch);
    monitor.begin(robot.state());
    auto go = [&](double until, const VelocityCommand& command) {
      monitor.advance(robot, until - robot.state().time, Claim::none);
      robot.command(command);
    };
    for (long m = first + 1; m < tick; ++m) go(effect(m), at(m).sent);
    Forecast ahead = *this;
    for (long m = tick; m < tick + ticks; ++m) {
      // Issue 13 point 4 (a): along a speed transient, each tick's command is its profile's.
      const Asked asked = ahead.next(
          m, profile ? tentacle_command(*profile, static_cast<double>(m - tick + 1) * period_) : decision);
      ahead.record(asked);
      go(effect(m), asked.sent);
    }
    const std::size_t none = static_cast<std::size_t>(Claim::none);
    if (!then_stop) {
      monitor.advance(robot, effect(tick + ticks) - robot.state().time, Claim::none);
      return !scratch.collision[none] && scratch.closest[none] > 0.0;
    }
    go(effect(tick + ticks), VelocityCommand{});
    // The monitor splits these pieces where it must.
    const double piece = period_, longest = 60.0;  // [s]
    while (!at_rest(robot.state()) && robot.state().time < longest && !scratch.collision[none])
      monitor.advance(robot, piece, Claim::none);
    return !scratch.collision[none] && scratch.closest[none] > 0.0 && at_rest(robot.state());
  }

 private:
  Asked at(long tick) const { return tick < 0 ? start_ : asked_.at(static_cast<std::size_t>(tick)); }

  const Robot* robot_;
  RobotModelParams model_;
  Asked start_;  // before the first tick: the start's own motion
  double period_, alpha_;
  bool ramp_;
  double latency_ = 0.0, delay_ = 0.0;
  std::vector<Asked> asked_;
  // The robot's reference, noiseless, up to the last tick recorded: as the robot gets it (late by the
  // latency), and as asked (at once).
  std::optional<DifferentialDriveSimulator> reference_, asked_reference_;
};

// Whether a live mark's cell centre lies within `distance` of the pose's position and not behind it.
bool mark_ahead(const LiveObstacleLayer& layer, const Pose& pose, double distance) {
  const OccupancyGrid& live = layer.live_grid();
  const GridPoint g = live.to_grid(pose.x, pose.y);
  const double r = distance / live.resolution();
  const int x0 = std::max(0, static_cast<int>(std::floor(g.x - r))),
            x1 = std::min(live.width() - 1, static_cast<int>(std::ceil(g.x + r)));
  const int y0 = std::max(0, static_cast<int>(std::floor(g.y - r))),
            y1 = std::min(live.height() - 1, static_cast<int>(std::ceil(g.y + r)));
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (live.at(x, y) == 0) continue;
      double cx, cy;
      live.cell_centre(x, y, cx, cy);
      const double dx = cx - pose.x, dy = cy - pose.y;
      if (dx * dx + dy * dy <= distance * distance && c * dx + s * dy >= 0.0) return true;
    }
  return false;
}

// Whether a live mark within `distance` of the pose moved there: marked now, while two scans ago (`older`,
// empty before) neither it nor any cell within kNear cells of it was marked, and no static obstacle lies
// within kNear cells. The laser's noise makes the marks on a still surface flicker by a cell or two; a
// pedestrian's front moves 0.1-0.28 m (5-14 cells of 2 cm) in two scans at 10 Hz.
bool moved_mark_near(const LiveObstacleLayer& layer, const std::vector<std::int8_t>& older, const Pose& pose,
                     double distance) {
  if (older.empty()) return false;
  constexpr int kNear = 2;
  const OccupancyGrid& live = layer.live_grid();
  const CollisionMap& fixed = *layer.static_map();
  const GridPoint g = live.to_grid(pose.x, pose.y);
  const double r = distance / live.resolution();
  const int w = live.width(), h = live.height();
  const int x0 = std::max(0, static_cast<int>(std::floor(g.x - r))),
            x1 = std::min(w - 1, static_cast<int>(std::ceil(g.x + r)));
  const int y0 = std::max(0, static_cast<int>(std::floor(g.y - r))),
            y1 = std::min(h - 1, static_cast<int>(std::ceil(g.y + r)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (live.at(x, y) == 0) continue;
      double cx, cy;
      live.cell_centre(x, y, cx, cy);
      if ((cx - pose.x) * (cx - pose.x) + (cy - pose.y) * (cy - pose.y) > distance * distance) continue;
      bool near_before = false;
      for (int dy = -kNear; dy <= kNear && !near_before; ++dy)
        for (int dx = -kNear; dx <= kNear && !near_before; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (!live.contains_cell(nx, ny)) continue;
          near_before = older[static_cast<std::size_t>(ny) * w + nx] != 0 || fixed.obstacle(nx, ny);
        }
      if (!near_before) return true;
    }
  return false;
}

}  // namespace

ClosedLoopResult drive_closed_loop(const Planner& planner, const CollisionChecker& truth,
                                   const MotionState& start, Vec2 destination, const RobotModelParams& model,
                                   const ClosedLoopParams& params, std::vector<LoopTick>* trace) {
  validate(params);
  validate(model);
  validate(start, "start");
  detail::require_coordinate("destination.x", destination.x);
  detail::require_coordinate("destination.y", destination.y);
  const PlannerConfig& config = planner.config();
  // The robot that the planner plans for is the one driven (its α and track width); `truth` is the footprint
  // checked along the way.
  const Robot& robot = planner.checker().robot();
  const double speed = planner.speed_set().speed();
  const double period = 1.0 / params.control_rate;

  ClosedLoopResult result;
  // How fast a footprint point can move: the speed, and the largest yaw rate (the start's, or the tightest
  // tentacle's at the smallest zoom), each with six standard deviations of the wheels' noise.
  const double noise = model.kind == RobotModelKind::realistic ? 6.0 * model.wheel_speed_noise : 0.0;
  // With a change of speed set (issue 13 point 4 (b)), the fastest set and the sharpest turn of all of them;
  // Method::dwa's rollouts turn at up to its max_vel_theta instead.
  double fastest = speed, max_turn = std::abs(start.yaw_rate);
  for (const Planner* set : {&planner, planner.slower(), planner.faster()})
    if (set) {
      fastest = std::max(fastest, set->speed_set().speed());
      max_turn = std::max(
          max_turn, config.method == Method::dwa
                        ? config.dwa.max_vel_theta
                        : set->speed_set().speed() * std::abs(set->speed_set().curvature(0)) / config.sigma);
    }
  // Issue 13 point 5: the turn on the spot.
  if (config.pivot_recovery || config.final_approach_distance > 0.0 || params.goal_yaw)
    max_turn = std::max(max_turn, config.pivot_yaw_rate);
  const double max_yaw_rate = max_turn + 2.0 * noise / robot.track_width;
  // Issue 13 points 5 and 7: the recovery's reverse.
  const double reverse = config.pivot_recovery && config.reverse_distance > 0.0 ? config.reverse_speed : 0.0;
  const double reach =
      std::max(fastest, reverse) + noise + truth.robot().footprint.circumscribed_radius() * max_yaw_rate;
  // Issue 14 points 2-3: among people, the truth holds the crowd, and the planner plans on what it sees.
  const CrowdLoopParams* crowd = params.crowd ? &*params.crowd : nullptr;
  detail::CrowdTruth crowd_truth;
  std::shared_ptr<const World> seen_world;
  std::optional<LiveObstacleLayer> layer;
  std::optional<Planner> seeing;  // `planner` (or its slower set) on the merged map, replaced each step
  std::optional<MovingObstacleTracker> tracker;        // with CrowdLoopParams::predict
  std::shared_ptr<const PredictedContact> prediction;  // the latest step's
  std::optional<CrowdSimulation> people;               // pedestrians that react, stepped a tick at a time
  if (crowd) {
    crowd_truth.crowd = &crowd->crowd;
    crowd_truth.moving_speed = crowd->moving_speed;
    for (const Pedestrian& person : crowd->crowd.people)
      crowd_truth.speed = std::max(crowd_truth.speed, person.speed);
    if (crowd->crowd.reaction == PedestrianReaction::social_force) {
      people.emplace(crowd->crowd, truth.map(), 0.0);
      crowd_truth.simulation = &*people;
      crowd_truth.speed = people->speed_bound();
    }
    seen_world = std::make_shared<const World>(planner.checker().map().world());
    LiveLayerParams layer_params = crowd->layer;
    if (crowd->turn_seen_within > 0.0) layer_params.track_observed = true;
    layer.emplace(seen_world, layer_params);
    seeing.emplace(planner.with_map(layer->merged()));
    if (crowd->predict) tracker.emplace(layer->static_map(), crowd->tracker);
  }
  FootprintMonitor monitor(truth, params.clearance_limit, reach, result, crowd_truth);

  DifferentialDriveSimulator simulator(robot, model);
  // The realistic model sets off from standing, as a chair does; the thesis model keeps the thesis's moving
  // start (spec §8), on which its consistency check (the chosen modified tentacle driven exactly) rests.
  const bool from_rest = starts_at_rest(model);
  if (from_rest)
    simulator.reset_at_rest(start.pose);
  else
    simulator.reset(start, speed);
  monitor.begin(simulator.state());
  Forecast forecast(robot, model, start, speed, from_rest, period, params.ramp_yaw_rate);

  // The decisions (arrival, progress, the commitment to the last chosen tentacle, the veto) are the
  // session's. Instead of the node's off-tentacle tolerance, the rest of the commitment is swept again from
  // the predicted state and vetted under the robot model; it must last until the next decision takes effect,
  // ticks_per_replan periods later.
  SessionParams session_params;
  session_params.progress_timeout = params.progress_timeout;
  session_params.commitment_tolerance = INFINITY;
  session_params.min_commitment_length = fastest * period * params.ticks_per_replan;
  session_params.goal_yaw = params.goal_yaw;
  // Issue 13 point 4 (a): a command sent at a tick is the profile where the robot should be a tick later.
  session_params.command_lead = period;
  PlanningSession session(seeing ? *seeing : planner, destination, start, session_params);
  std::optional<VelocityCommand> command;  // what the session decided, while it drives
  Claim command_claim = Claim::chosen;
  bool finished = false;
  auto drives_free = [&](const RobotState& state, long tick, const VelocityCommand& decision,
                         const CollisionChecker& checker, const Tentacle* profile = nullptr) {
    return forecast.drives_free(state, tick, decision, params.ticks_per_replan, params.keep_stop_free,
                                checker, params.clearance_limit, reach,
                                profile && profile->speed_transient() ? profile : nullptr);
  };

  // One session update a tick (PlannerNode::on_control(), and replan() every ticks_per_replan ticks), a
  // planning one from the state predicted for when its command takes effect, each decision checked along
  // what the robot model drives under it. The session's status.
  auto replan = [&](const RobotState& state, long tick, bool planning) {
    SessionInput input;
    input.time = state.time;
    input.measured = {state.pose, state.yaw_rate};
    input.measured_speed = state.speed;
    input.plan = planning;
    if (crowd && crowd->turn_seen_within > 0.0)
      input.seen_turn = [&, since = state.time - crowd->turn_seen_within](const Pose& pose, double turn) {
        return observed_turn(*layer, session.manoeuvre_checker().robot().footprint, pose, turn, since);
      };
    if (planning) {
      const Forecast::Ahead ahead = forecast.predict(state.pose, tick);
      input.plan_from = ahead.state;
      input.ahead_length = ahead.length;
      input.plan_from_speed = ahead.speed;
    }
    const auto started = std::chrono::steady_clock::now();
    const SessionUpdate update = session.update(
        input,
        [&](const VelocityCommand& decision, const Tentacle& tentacle) {
          if (!drives_free(state, tick, decision, session.planner().checker(), &tentacle)) return false;
          // Point 3: what the robot drives until the next decision takes effect, and the stop after it.
          if (prediction) {
            const double horizon = params.ticks_per_replan * period + forecast.delay();
            const double until = std::min(tentacle.length(), tentacle.speed() * horizon);
            const Planner& p = session.planner();
            if (!prediction->check_tentacle(tentacle, until, p.checker().robot().footprint, p.config())
                     .passed()) {
              ++result.predicted_vetoes;
              return false;
            }
          }
          return true;
        },
        // Issue 13 points 5 and 7: with the checker that the session checked the manoeuvre with.
        [&](const VelocityCommand& turn) {
          return drives_free(state, tick, turn, session.manoeuvre_checker());
        });
    if (planning) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      result.planning_time_total += seconds;
      result.planning_time_max = std::max(result.planning_time_max, seconds);
      ++result.planning_cycles;
    }
    // Issue 13 point 5: a turn on the spot is (0, ω), or a stop before it; points 5 and 7: a reverse (-v, 0).
    const bool turns =
        (update.status == SessionStatus::recovering || update.status == SessionStatus::turning) &&
        (update.command.yaw_rate != 0.0 || update.command.speed != 0.0);
    const bool drives =
        update.status == SessionStatus::driving || update.status == SessionStatus::committed || turns;
    command = drives ? std::optional<VelocityCommand>(update.command) : std::nullopt;
    if (drives)
      command_claim = turns                                     ? Claim::turning
                      : update.status == SessionStatus::driving ? Claim::chosen
                                                                : Claim::committed;
    switch (update.status) {
      case SessionStatus::driving:
      case SessionStatus::committed:
        break;
      case SessionStatus::recovering:
      case SessionStatus::turning:
        if (planning) ++result.turning_steps;
        break;
      case SessionStatus::blocked:
        if (update.step) ++result.stops;
        break;
      case SessionStatus::unusable_measurement:
        if (result.unusable_measurements++ == 0) result.unusable_reason = update.message;
        break;
      case SessionStatus::arrived:
        finished = true;
        result.outcome = LoopOutcome::arrived;
        break;
      case SessionStatus::no_progress:
        finished = true;
        result.outcome = LoopOutcome::no_progress;
        break;
      case SessionStatus::destination_invalid:
        finished = true;
        result.outcome = LoopOutcome::destination_invalid;
        break;
      case SessionStatus::iteration_limit:  // only offline, as progress_timeout is finite
        throw std::logic_error("drive_closed_loop: the session stopped at its iteration limit");
    }
    result.steps = session.steps();
    result.committed_steps = session.committed_steps();
    result.vetoed = session.vetoed();
    return update.status;
  };

  // Issue 14 points 2-3: a scan from the true pose now, into the layer; the next step plans on the merged
  // map, at the slower set while a live mark lies ahead within slow_distance.
  std::vector<std::int8_t> old_marks, older_marks;  // the live grid one and two scans ago
  double yield_until = -INFINITY;                   // [s]
  auto see = [&](const RobotState& now) {
    const auto scan_index = static_cast<std::uint64_t>(result.scans);
    const RangeScan scan =
        people ? simulate_scan_among(*seen_world, people->shapes(now.time), now.pose, now.time, crowd->lidar,
                                     scan_index)
               : simulate_scan(*seen_world, crowd->crowd, now.pose, now.time, crowd->lidar, scan_index);
    layer->integrate(scan);
    ++result.scans;
    const Planner* base = &planner;
    if (crowd->slow_distance > 0.0 && planner.slower() &&
        mark_ahead(*layer, now.pose, crowd->slow_distance)) {
      base = planner.slower();
      ++result.slow_steps;
    }
    *seeing = base->with_map(layer->merged());
    if (tracker) {
      tracker->update(scan);
      std::vector<Track> moving = tracker->moving(crowd->prediction.min_speed);
      if (!moving.empty()) ++result.predicted_steps;
      prediction = std::make_shared<const PredictedContact>(std::move(moving), now.time,
                                                            now.time + forecast.delay(), crowd->prediction);
      *seeing = seeing->with_prerequisite(prediction);
    }
    // Point 3, yielding: a mark that moved (see moved_mark_near) near the chair makes it stand still a while.
    if (crowd->yield_distance > 0.0) {
      if (moved_mark_near(*layer, older_marks, now.pose, crowd->yield_distance))
        yield_until = now.time + crowd->yield_time;
      older_marks = std::move(old_marks);
      old_marks = layer->live_grid().data();
    }
  };

  // The claim of each command sent, from when it takes effect at the robot.
  std::deque<std::pair<double, Claim>> pending;
  Claim in_effect = Claim::none;
  auto apply_due = [&](double time) {
    while (!pending.empty() && pending.front().first <= time + 1e-12) {
      in_effect = pending.front().second;
      pending.pop_front();
    }
  };

  for (long tick = 0;; ++tick) {
    const RobotState now = simulator.state();
    if (now.time >= params.time_limit - 1e-9) {
      if (!finished) result.outcome = LoopOutcome::time_limit;
      break;
    }
    if (finished && in_effect == Claim::stopping && at_rest(now)) break;
    const bool planning = !finished && tick % params.ticks_per_replan == 0;
    if (crowd && planning) see(now);
    // The pedestrians that react walk on to the tick's end seeing the chair where it is now.
    if (people)
      people->step(static_cast<double>(tick + 1) * period - people->time(),
                   truth.robot().footprint.at(now.pose));
    // Among people a blocked chair waits for the way to clear (until no_progress ends the run).
    if (!finished && replan(now, tick, planning) == SessionStatus::blocked && planning && !crowd &&
        in_effect == Claim::stopping && at_rest(now)) {
      result.outcome = LoopOutcome::blocked;
      break;
    }
    // Point 3: yielding, the decision is not sent; the next planning step plans from where the chair stops.
    if (crowd && !finished && now.time < yield_until && command) {
      command.reset();
      if (planning) ++result.yield_steps;
    }
    const Forecast::Asked asked = forecast.next(tick, command);
    forecast.record(asked);
    const Claim claim = command ? command_claim : Claim::stopping;
    if (trace) trace->push_back({now, asked.sent, claim, in_effect, planning, monitor.clearance()});
    simulator.command(asked.sent);
    pending.emplace_back(simulator.state().time + forecast.latency(), claim);
    // On to the next tick, split where a command's claim takes effect.
    const double tick_end = static_cast<double>(tick + 1) * period;
    while (true) {
      apply_due(simulator.state().time);
      const double time = simulator.state().time;
      if (time >= tick_end - 1e-12) break;
      const double until = pending.empty() ? tick_end : std::min(tick_end, pending.front().first);
      monitor.advance(simulator, until - time, in_effect);
    }
  }
  result.time = simulator.state().time;
  return result;
}

}  // namespace tentacles
