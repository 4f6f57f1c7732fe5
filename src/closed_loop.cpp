#include "tentacles/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "check.hpp"
#include "grid_geometry.hpp"
#include "tentacles/pattern.hpp"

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
  }
  return "unknown";
}

bool claims_safety(Claim claim) {
  return claim == Claim::chosen || claim == Claim::committed;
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
  }
  return "unknown";
}

void validate(const ClosedLoopParams& p) {
  if (!(p.control_rate > 0.0 && p.control_rate <= 1000.0))
    detail::fail("control_rate", p.control_rate, "in (0, 1000] Hz");
  if (p.ticks_per_replan < 1 || p.ticks_per_replan > 1000)
    detail::fail("ticks_per_replan", p.ticks_per_replan, "in 1..1000");
  detail::require_positive("progress_timeout", p.progress_timeout);
  detail::require_positive("time_limit", p.time_limit);
  // Bounded work: at most 1e7 control ticks a run.
  if (p.time_limit * p.control_rate > 1e7)
    detail::fail("time_limit", p.time_limit,
                 "at most 1e7 control periods (" + detail::format_number(1e7 / p.control_rate) + " s)");
  detail::require_positive("clearance_limit", p.clearance_limit);
}

namespace {

// The distance between a point and the closed unit square of cell (i, j), in cells.
double point_cell_distance(Vec2 p, int i, int j) {
  const double dx = std::max({0.0, i - p.x, p.x - (i + 1.0)});
  const double dy = std::max({0.0, j - p.y, p.y - (j + 1.0)});
  return std::hypot(dx, dy);
}

// The distance between a convex polygon (counter-clockwise, or a single point) and the unit square of cell
// (i, j), in cells: 0 when they overlap, else attained between a vertex of one and an edge of the other.
double polygon_cell_distance(const std::vector<Vec2>& polygon, int i, int j, double min_x, double max_x,
                             double min_y, double max_y) {
  if (polygon.size() == 1) return point_cell_distance(polygon[0], i, j);
  if (detail::cell_meets_polygon(i, j, polygon, min_x, max_x, min_y, max_y)) return 0.0;
  double best = INFINITY;
  const double fi = i, fj = j;
  const Vec2 square[4] = {{fi, fj}, {fi + 1.0, fj}, {fi + 1.0, fj + 1.0}, {fi, fj + 1.0}};
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    best = std::min(best, point_cell_distance(polygon[k], i, j));
    for (const Vec2& corner : square)
      best = std::min(best, distance_to_segment(corner, polygon[k], polygon[(k + 1) % n]));
  }
  return best;
}

// The distance between two segments that do not cross [m].
double segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  return std::min({distance_to_segment(a, c, d), distance_to_segment(b, c, d), distance_to_segment(c, a, b),
                   distance_to_segment(d, a, b)});
}

}  // namespace

double footprint_clearance(const CollisionChecker& checker, const Pose& pose, double limit) {
  detail::require_positive("limit", limit);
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
  // squares.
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
  auto cell_index = [](double value, int cells) {
    return static_cast<int>(std::clamp(std::floor(value), 0.0, static_cast<double>(cells - 1)));
  };
  const int x0 = cell_index(min_x - best, grid.width()), x1 = cell_index(max_x + best, grid.width());
  const int y0 = cell_index(min_y - best, grid.height()), y1 = cell_index(max_y + best, grid.height());
  const CollisionMap& map = checker.map();
  for (int y = y0; y <= y1; ++y) {
    const double dy = std::max({0.0, min_y - (y + 1.0), y - max_y});
    if (dy >= best || !map.obstacle_in_row(y, x0, x1)) continue;
    for (int x = x0; x <= x1; ++x) {
      if (!map.obstacle(x, y)) continue;
      const double dx = std::max({0.0, min_x - (x + 1.0), x - max_x});
      if (std::hypot(dx, dy) >= best) continue;
      best = std::min(best, polygon_cell_distance(polygon, x, y, min_x, max_x, min_y, max_y));
      if (best <= 0.0) return 0.0;
    }
  }
  return std::min(limit, best * resolution);
}

namespace {

// Watches the driven footprint between successive states of the simulator, and records per claim the
// closest approach and the first collision.
class FootprintMonitor {
 public:
  // `reach` bounds how fast any footprint point can move during the run [m/s].
  FootprintMonitor(const CollisionChecker& truth, double limit, double reach, ClosedLoopResult& result)
      : truth_(truth), limit_(limit), reach_(reach), result_(result) {
    radius_ = truth.robot().footprint.circumscribed_radius();
    result_.closest.fill(limit);
  }

  void begin(const RobotState& state) { clearance_ = look(state, Claim::none); }
  double clearance() const { return clearance_; }

  /// Advances the simulator by `duration` under `claim`, checking the footprint all the way.
  void advance(DifferentialDriveSimulator& simulator, double duration, Claim claim) {
    if (duration <= 0.0) return;
    const RobotState before = simulator.state();
    const double clearance_before = clearance_;
    // A copy to look closer with, only when this stretch might need it.
    std::optional<DifferentialDriveSimulator> copy;
    if (clearance_before <= 2.0 * reach_ * duration) copy.emplace(simulator);
    simulator.advance(duration);
    const RobotState& after = simulator.state();
    clearance_ = look(after, claim);
    if (!proven_free(before, clearance_before, after, clearance_, duration)) {
      if (!copy)
        throw std::logic_error("closed loop: a footprint point moved faster than the run's bound of " +
                               detail::format_number(reach_) + " m/s");
      refine(*copy, before, clearance_before, duration, claim, duration * kFinest);
    }
    result_.duration[static_cast<std::size_t>(claim)] += duration;
    result_.driven_length += std::hypot(after.pose.x - before.pose.x, after.pose.y - before.pose.y);
  }

 private:
  static constexpr double kFinest = 1.0 / 1024.0;  // of a stretch: the shortest piece looked at

  // The most that any footprint point can move between two states `duration` apart: twice the larger of the
  // two speeds (within a control period the speed and yaw rate move monotonically, or by the motor lag's
  // little overshoot; twice is ample).
  double travel_bound(const RobotState& a, const RobotState& b, double duration) const {
    return 2.0 * duration *
           (std::max(std::abs(a.speed), std::abs(b.speed)) +
            radius_ * std::max(std::abs(a.yaw_rate), std::abs(b.yaw_rate)));
  }

  // The clearance is 1-Lipschitz in how far the footprint's points move, so it stays positive between two
  // poses whose clearances add up to more than the points can travel.
  bool proven_free(const RobotState& a, double clearance_a, const RobotState& b, double clearance_b,
                   double duration) const {
    return clearance_a + clearance_b > travel_bound(a, b, duration);
  }

  void refine(DifferentialDriveSimulator& simulator, const RobotState& start, double clearance_start,
              double duration, Claim claim, double finest) {
    const std::size_t c = static_cast<std::size_t>(claim);
    if (result_.collision[c]) return;  // already counted: nothing more to learn here
    if (duration < finest) {
      result_.collision[c] = LoopCollision{Elimination::none, start.time, start.pose};
      result_.closest[c] = 0.0;
      return;
    }
    const double half = 0.5 * duration;
    DifferentialDriveSimulator first = simulator;
    simulator.advance(half);
    const RobotState middle = simulator.state();
    const double clearance_middle = look(middle, claim);
    if (!proven_free(start, clearance_start, middle, clearance_middle, half))
      refine(first, start, clearance_start, half, claim, finest);
    DifferentialDriveSimulator second = simulator;
    simulator.advance(half);
    const RobotState end = simulator.state();
    const double clearance_end = look(end, claim);
    if (!proven_free(middle, clearance_middle, end, clearance_end, half))
      refine(second, middle, clearance_middle, half, claim, finest);
  }

  // The clearance at a state, recorded under the claim; a pose in contact is checked for a collision.
  double look(const RobotState& state, Claim claim) {
    const std::size_t c = static_cast<std::size_t>(claim);
    const double clearance = footprint_clearance(truth_, state.pose, limit_);
    result_.closest[c] = std::min(result_.closest[c], clearance);
    if (clearance <= 0.0 && !result_.collision[c]) {
      const Elimination reason = truth_.check_pose(state.pose);
      if (reason != Elimination::none) result_.collision[c] = LoopCollision{reason, state.time, state.pose};
    }
    return clearance;
  }

  const CollisionChecker& truth_;
  double limit_, reach_, radius_;
  ClosedLoopResult& result_;
  double clearance_ = 0.0;  // at the simulator's current state
};

bool at_rest(const RobotState& s) {
  constexpr double kWheelAtRest = 1e-3;  // [m/s]
  return std::abs(s.left_wheel) < kWheelAtRest && std::abs(s.right_wheel) < kWheelAtRest &&
         s.reference_yaw_rate == 0.0;
}

}  // namespace

ClosedLoopResult drive_closed_loop(const Planner& planner, const CollisionChecker& truth,
                                   const MotionState& start, Vec2 destination, const RobotModelParams& model,
                                   const ClosedLoopParams& params, std::vector<LoopTick>* trace) {
  validate(params);
  validate(model);
  const PlannerConfig& config = planner.config();
  const double speed = planner.speed_set().speed();
  const double alpha = config.pattern.rotational_acceleration;
  const double period = 1.0 / params.control_rate;
  const double latency = model.kind == RobotModelKind::realistic ? model.command_latency : 0.0;

  ClosedLoopResult result;
  // How fast a footprint point can move: the speed, and the largest yaw rate (the start's, or the tightest
  // tentacle's at the smallest zoom), each with six standard deviations of the wheels' noise.
  const double noise = model.kind == RobotModelKind::realistic ? 6.0 * model.wheel_speed_noise : 0.0;
  const double max_yaw_rate =
      std::max(std::abs(start.yaw_rate), speed * std::abs(planner.speed_set().curvature(0)) / config.sigma) +
      2.0 * noise / model.track_width;
  const double reach = speed + noise + truth.robot().footprint.circumscribed_radius() * max_yaw_rate;
  FootprintMonitor monitor(truth, params.clearance_limit, reach, result);

  DifferentialDriveSimulator simulator(model);
  simulator.reset(start, speed);
  monitor.begin(simulator.state());

  // The node's state (PlannerNode::Goal, command_, committed_, last_yaw_rate_).
  struct Commitment {
    VelocityCommand command;
    double until = 0.0;  // `travelled` at the end of the tentacle's checked length [m]
  };
  const double total_distance = std::hypot(destination.x - start.pose.x, destination.y - start.pose.y);
  double travelled = 0.0, best_distance = total_distance, best_time = 0.0;
  Pose last_pose = start.pose;
  std::optional<VelocityCommand> command;
  Claim command_claim = Claim::chosen;
  std::optional<Commitment> committed;
  double last_yaw_rate = 0.0;  // the yaw rate last sent [rad/s]
  bool finished = false;

  auto finish = [&](LoopOutcome outcome) {
    finished = true;
    result.outcome = outcome;
    command.reset();
    committed.reset();
  };
  auto distance_to_goal = [&](const Pose& pose) {
    return std::hypot(destination.x - pose.x, destination.y - pose.y);
  };
  // PlannerNode::replan(); true when every tentacle is blocked and there is nothing to drive on along.
  auto replan = [&](const RobotState& state) {
    travelled += std::hypot(state.pose.x - last_pose.x, state.pose.y - last_pose.y);
    last_pose = state.pose;
    const double distance = distance_to_goal(state.pose);
    if (distance <= config.arrival_tolerance) {
      finish(LoopOutcome::arrived);
      return false;
    }
    if (distance < best_distance - config.min_progress) {
      best_distance = distance;
      best_time = state.time;
    } else if (state.time - best_time > params.progress_timeout) {
      finish(LoopOutcome::no_progress);
      return false;
    }
    const double zoom = zoom_in_rate(distance, total_distance, config.sigma);
    const StepResult step = planner.step({state.pose, state.yaw_rate}, destination, zoom, travelled);
    ++result.steps;
    if (!step.chosen) {
      if (committed && travelled < committed->until) {
        command = committed->command;
        command_claim = Claim::committed;
        ++result.committed_steps;
        return false;
      }
      command.reset();
      committed.reset();
      ++result.stops;
      return true;
    }
    const Tentacle& chosen = step.tentacles[*step.chosen];
    command = VelocityCommand{chosen.speed(), chosen.yaw_rate()};
    command_claim = Claim::chosen;
    committed = Commitment{*command, travelled + step.verdicts[*step.chosen].checked_length};
    return false;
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
    if (!finished && tick % params.ticks_per_replan == 0) {
      const bool blocked = replan(now);
      if (blocked && in_effect == Claim::stopping && at_rest(now)) {
        result.outcome = LoopOutcome::blocked;
        break;
      }
    }
    // PlannerNode::on_control() and drive().
    if (!finished && distance_to_goal(now.pose) <= config.arrival_tolerance) finish(LoopOutcome::arrived);
    VelocityCommand sent;
    Claim claim = Claim::stopping;
    if (command) {
      sent = *command;
      claim = command_claim;
      if (params.ramp_yaw_rate) {
        const double step = alpha * period;
        sent.yaw_rate = std::clamp(sent.yaw_rate, last_yaw_rate - step, last_yaw_rate + step);
      }
    }
    last_yaw_rate = sent.yaw_rate;  // a stop is never ramped
    if (trace)
      trace->push_back({now, sent, claim, in_effect, !finished && tick % params.ticks_per_replan == 0,
                        monitor.clearance()});
    simulator.command(sent);
    pending.emplace_back(simulator.state().time + latency, claim);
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
