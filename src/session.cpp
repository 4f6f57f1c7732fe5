#include "tentacles/session.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "check.hpp"
#include "tentacles/pattern.hpp"

namespace tentacles {

std::string_view to_string(SessionStatus status) {
  switch (status) {
    case SessionStatus::driving:
      return "driving";
    case SessionStatus::committed:
      return "committed";
    case SessionStatus::arrived:
      return "arrived";
    case SessionStatus::blocked:
      return "blocked";
    case SessionStatus::no_progress:
      return "no_progress";
    case SessionStatus::iteration_limit:
      return "iteration_limit";
    case SessionStatus::destination_invalid:
      return "destination_invalid";
    case SessionStatus::unusable_measurement:
      return "unusable_measurement";
    case SessionStatus::recovering:
      return "recovering";
    case SessionStatus::turning:
      return "turning";
  }
  return "unknown";
}

bool is_final(SessionStatus status) {
  return status == SessionStatus::arrived || status == SessionStatus::no_progress ||
         status == SessionStatus::iteration_limit || status == SessionStatus::destination_invalid;
}

void validate(const SessionParams& p) {
  if (p.progress_timeout != INFINITY)
    detail::require_above("progress_timeout", p.progress_timeout, 0.0, kMaxLoopTime, "s");
  if (p.commitment_tolerance != INFINITY)
    detail::require_in("commitment_tolerance", p.commitment_tolerance, 0.0, kMaxCommitmentTolerance, "m");
  detail::require_non_negative("min_commitment_length", p.min_commitment_length);
  if (p.goal_yaw) detail::require_finite("goal_yaw", *p.goal_yaw);
  detail::require_in("command_lead", p.command_lead, 0.0, kMaxDelay, "s");
}

VelocityCommand tentacle_command(const Tentacle& tentacle, double time) {
  detail::require_non_negative("time", time);
  if (!tentacle.speed_transient()) return {tentacle.speed(), tentacle.yaw_rate()};
  return {tentacle.speed_at_time(time), tentacle.yaw_rate_at_time(time)};
}

namespace {

// Why a measured state cannot be planned from, if it cannot: outside the core's range of a state.
std::optional<std::string> unusable(const SessionInput& input) {
  try {
    validate(input.measured, "measured");
    detail::require_in("measured.speed", input.measured_speed, -kMaxSpeed, kMaxSpeed, "m/s");
    if (input.plan && input.plan_from) validate(*input.plan_from, "plan_from");
    if (input.plan && input.plan_from_speed)
      detail::require_in("plan_from.speed", *input.plan_from_speed, -kMaxSpeed, kMaxSpeed, "m/s");
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return std::nullopt;
}

double distance_between(Vec2 destination, const Pose& pose) {
  return std::hypot(destination.x - pose.x, destination.y - pose.y);
}

}  // namespace

PlanningSession::PlanningSession(const Planner& planner, Vec2 destination, const MotionState& start,
                                 SessionParams params)
    : planner_(&planner), destination_(destination), params_(params) {
  validate(params_);
  validate(start, "start");
  last_pose_ = start.pose;
  const DestinationCheck check = planner.check_destination(destination);
  if (!check.valid) {
    last_.status = status_ = SessionStatus::destination_invalid;
    last_.message = check.reason;
    return;
  }
  total_distance_ = distance_between(destination, start.pose);
  route_ = planner.route(destination);
  best_distance_ = progress_distance(start.pose);
  if (!std::isfinite(best_distance_)) {
    last_.status = status_ = SessionStatus::destination_invalid;
    last_.message = fmt::format(
        "destination ({}, {}) cannot be reached from the start ({}, {}): no route for the footprint's "
        "inscribed circle (radius {:.3f} m) on this map",
        destination.x, destination.y, start.pose.x, start.pose.y, route_->params().inscribed_radius);
    return;
  }
  last_.message = "no update yet";
}

void PlanningSession::refresh_route() {
  if (status_ != SessionStatus::destination_invalid) route_ = planner_->route(destination_);
}

double PlanningSession::progress_distance(const Pose& pose) const {
  return route_ ? route_->cost_to_go({pose.x, pose.y}) : distance_between(destination_, pose);
}

SessionUpdate PlanningSession::stop(SessionStatus status, std::string message) {
  committed_.reset();
  arriving_ = false;
  SessionUpdate out;
  out.status = status;
  out.message = std::move(message);
  last_ = out;
  // Not final: the stop holds until the next planning update decides from a usable measurement.
  if (status == SessionStatus::unusable_measurement) {
    last_.status = SessionStatus::blocked;
    last_.message = "stopped for an unusable measurement until the next planning update: " + out.message;
  }
  return out;
}

double PlanningSession::off_commitment(const Pose& pose) const {
  // The node's off_tentacle(): along the tentacle every few centimetres, the distance to the nearest point
  // of the polyline plus the heading error there times the footprint's reach, which bounds how far any
  // footprint point is from where it would be on the tentacle.
  const Tentacle& t = committed_->tentacle;
  const double length = committed_->checked_length;
  const double reach = planner_->checker().robot().footprint.circumscribed_radius();
  const double spacing = std::max(0.02, length / 2000.0);
  const std::vector<TentacleSample> samples = t.sample(spacing, length);
  double best = INFINITY;
  for (std::size_t n = 1; n < samples.size(); ++n) {
    const Pose &p = samples[n - 1].state.pose, &q = samples[n].state.pose;
    const double dx = q.x - p.x, dy = q.y - p.y, length2 = dx * dx + dy * dy;
    const double u =
        length2 > 0.0 ? std::clamp(((pose.x - p.x) * dx + (pose.y - p.y) * dy) / length2, 0.0, 1.0) : 0.0;
    const double heading = p.theta + u * std::remainder(q.theta - p.theta, 2.0 * std::numbers::pi);
    const double turn = std::remainder(pose.theta - heading, 2.0 * std::numbers::pi);
    best = std::min(best, std::hypot(pose.x - p.x - u * dx, pose.y - p.y - u * dy) + std::abs(turn) * reach);
  }
  return best;
}

SessionUpdate PlanningSession::update(const SessionInput& input, const Admissible& admissible,
                                      const AdmissibleTurn& admissible_turn) {
  SessionUpdate out = advance(input, admissible, admissible_turn);
  status_ = out.status;
  return out;
}

SessionUpdate PlanningSession::advance(const SessionInput& input, const Admissible& admissible,
                                       const AdmissibleTurn& admissible_turn) {
  detail::require_finite("time", input.time);
  if (started_ && !(input.time >= last_time_))
    detail::fail("time", input.time,
                 "at least the last update's, " + detail::format_number(last_time_) + " s");
  if (input.plan) {
    detail::require_non_negative("ahead_length", input.ahead_length);
    if (input.driven) detail::require_non_negative("driven", *input.driven);
  }
  if (!started_) start_time_ = best_time_ = input.time;
  started_ = true;
  last_time_ = input.time;
  if (is_final(last_.status)) {
    SessionUpdate again = last_;
    return again;
  }
  if (const std::optional<std::string> reason = unusable(input))
    return stop(SessionStatus::unusable_measurement, *reason);

  const PlannerConfig& config = planner_->config();
  const double distance = distance_between(destination_, input.measured.pose);
  auto arrive = [&] {
    // Issue 13 point 5: the goal heading, by a turn on the spot after arrival.
    if (params_.goal_yaw && online()) {
      const double error =
          std::remainder(*params_.goal_yaw - input.measured.pose.theta, 2.0 * std::numbers::pi);
      if (std::abs(error) > config.yaw_tolerance) {
        committed_.reset();
        arriving_ = false;
        turn_ = Turn{TurnKind::heading, *params_.goal_yaw, error > 0.0 ? 1 : -1, {}};
        manoeuvre_with_recovery_ = false;
        if (input.plan) {
          if (std::optional<SessionUpdate> turning = drive_turn(input, admissible_turn)) return *turning;
        } else {
          last_ = SessionUpdate{};
          last_.status = SessionStatus::turning;
          last_.message = "arrived: stopping to turn to the goal heading";
          SessionUpdate out = last_;
          return out;
        }
      }
    }
    if (steps_ == 0)
      return stop(SessionStatus::arrived, fmt::format("the start is already within {} m of the destination",
                                                      config.arrival_tolerance));
    return stop(SessionStatus::arrived,
                fmt::format("arrived within {} m of the destination after {} tentacles, {:.2f} m, {:.2f} s",
                            config.arrival_tolerance, chosen_steps_, travelled_, input.time - start_time_));
  };
  if (turn_ && turn_->kind == TurnKind::heading) {
    if (!input.plan) {
      SessionUpdate again = last_;
      return again;
    }
    if (std::optional<SessionUpdate> turning = drive_turn(input, admissible_turn)) return *turning;
    const double error = std::remainder(turn_->target - input.measured.pose.theta, 2.0 * std::numbers::pi);
    turn_.reset();
    return stop(
        SessionStatus::arrived,
        fmt::format("arrived within {} m of the destination and {:.3f} rad of the goal heading after {} "
                    "tentacles, {:.2f} m, {:.2f} s",
                    config.arrival_tolerance, std::abs(error), chosen_steps_, travelled_,
                    input.time - start_time_));
  }
  if (!input.plan) {
    if (distance <= config.arrival_tolerance) return arrive();
    SessionUpdate again = last_;
    // Issue 13 point 4 (a): along a speed transient, the profile's command now.
    if (again.tentacle && again.tentacle->speed_transient() &&
        (again.status == SessionStatus::driving || again.status == SessionStatus::committed))
      again.command = tentacle_command(*again.tentacle, input.time - decided_time_ + params_.command_lead);
    return again;
  }

  // What was driven since the last planning update, and arrival.
  travelled_ += input.driven
                    ? *input.driven
                    : std::hypot(input.measured.pose.x - last_pose_.x, input.measured.pose.y - last_pose_.y);
  last_pose_ = input.measured.pose;
  if (input.driven ? arriving_ && travelled_ >= committed_->until : distance <= config.arrival_tolerance)
    return arrive();

  // The progress window.
  const bool online = params_.progress_timeout != INFINITY;
  const double to_go = route_ ? progress_distance(input.measured.pose) : distance;
  const char* const along = route_ ? " along the route" : "";
  if (to_go < best_distance_ - config.min_progress) {
    best_distance_ = to_go;
    best_time_ = input.time;
    since_progress_ = 0;
  } else if (online ? input.time - best_time_ > params_.progress_timeout
                    : steps_ > 0 && ++since_progress_ >= config.progress_window) {
    return stop(SessionStatus::no_progress,
                online ? fmt::format("no progress: {:.1f} s without coming {} m nearer than {:.2f} m to the "
                                     "destination{} (the {} heuristic is stuck, e.g. behind a wall)",
                                     input.time - best_time_, config.min_progress, best_distance_, along,
                                     route_ ? "route" : "greedy")
                       : fmt::format("no progress: {} tentacles in a row came no nearer than {:.2f} m to the "
                                     "destination{} (the {} heuristic is stuck, e.g. behind a wall)",
                                     since_progress_, best_distance_, along, route_ ? "route" : "greedy"));
  }
  if (!online && steps_ >= config.max_iterations)
    return stop(SessionStatus::iteration_limit,
                fmt::format("stopped after the iteration cap of {} tentacles, {:.2f} m from the destination",
                            config.max_iterations, best_distance_));
  return decide(input, admissible, admissible_turn);
}

SessionUpdate PlanningSession::decide(const SessionInput& input, const Admissible& admissible,
                                      const AdmissibleTurn& admissible_turn) {
  const PlannerConfig& config = planner_->config();
  // Issue 13 point 5: a turn on the spot in progress goes on until it is done.
  if (turn_) {
    if (std::optional<SessionUpdate> turning = drive_turn(input, admissible_turn)) return *turning;
    turn_.reset();
  }
  const MotionState& from = input.plan_from ? *input.plan_from : input.measured;
  const double travelled_ahead = travelled_ + input.ahead_length;
  const double zoom = zoom_in_rate(distance_between(destination_, from.pose), total_distance_, config.sigma);
  const double speed =
      input.plan_from ? input.plan_from_speed.value_or(input.measured_speed) : input.measured_speed;
  StepResult step = planner_->step(from, destination_, zoom, travelled_ahead, speed);
  const int index = steps_++;
  auto decided = [&](SessionStatus status, const VelocityCommand& command, const Tentacle& tentacle,
                     double checked_length, std::string message) {
    last_ = SessionUpdate{status, command, tentacle, checked_length, std::nullopt, zoom, std::move(message)};
    SessionUpdate out = last_;
    out.step = std::move(step);
    return out;
  };

  std::string why;
  if (step.chosen) {
    const Tentacle& t = step.tentacles[*step.chosen];
    const CandidateVerdict& verdict = step.verdicts[*step.chosen];
    const VelocityCommand command = tentacle_command(t, params_.command_lead);
    // Issue 13 point 5: the final approach. Near the destination, a chosen tentacle that does not arrive
    // while the destination lies well off the heading would circle it: face it first.
    const double to_goal = distance_between(destination_, input.measured.pose);
    const double bearing = std::remainder(
        std::atan2(destination_.y - input.measured.pose.y, destination_.x - input.measured.pose.x) -
            input.measured.pose.theta,
        2.0 * std::numbers::pi);
    if (config.final_approach_distance > 0.0 && online() && !verdict.arrives &&
        to_goal <= config.final_approach_distance && std::abs(bearing) > kFinalApproachBearing &&
        approach_turns_ < kMaxApproachTurns) {
      ++approach_turns_;
      turn_ = Turn{TurnKind::approach, input.measured.pose.theta + bearing, bearing > 0.0 ? 1 : -1, {}};
      manoeuvre_with_recovery_ = false;
      committed_.reset();
      arriving_ = false;
      if (std::optional<SessionUpdate> turning = drive_turn(input, admissible_turn)) {
        turning->step = std::move(step);
        return *turning;
      }
      turn_.reset();
    }
    if (!admissible || admissible(command, t)) {
      committed_ = Commitment{t, verdict.checked_length, travelled_ahead + verdict.checked_length};
      arriving_ = verdict.arrives;
      ++chosen_steps_;
      decided_time_ = input.time;
      recoveries_ = 0;
      return decided(SessionStatus::driving, command, t, verdict.checked_length,
                     fmt::format("tentacle {}, zoom {:.2f}, {:.2f} m to go", t.index(), zoom,
                                 distance_between(destination_, input.measured.pose)));
    }
    ++vetoed_;
    why = fmt::format(
        "tentacle {} of step {} is vetoed: what the robot would drive under it is not proven free", t.index(),
        index);
  } else {
    why = step.tally.blocked_message(index);
    if (why.ends_with(": stopping")) why.resize(why.size() - std::string_view(": stopping").size());
  }

  // Drive on along the last chosen tentacle while what is left of it, from where the robot will be, is free
  // and lasts until the next decision; else stop.
  if (committed_) {
    const Tentacle& chosen = committed_->tentacle;
    const double left = committed_->until - travelled_ahead;
    TentacleSpec rest{chosen.index(), chosen.speed(), chosen.curvature(), left,
                      chosen.rotational_acceleration()};
    // Issue 13 point 4 (a): the rest of a speed transient from the speed the robot will have.
    if (chosen.speed_transient() && planner_->plans_speed_transient(from, speed)) {
      rest.speed_transient = true;
      rest.start_speed = std::max(0.0, speed);
      rest.linear_acceleration = config.linear_acceleration;
      rest.linear_deceleration = config.linear_deceleration;
    }
    double off = 0.0;
    // Issue 13 point 4 (d): with the braking check, what is left must still hold a stop after it.
    const double needed = params_.min_commitment_length +
                          (checks_braking(config) ? stopping_distance(config, rest.speed) : 0.0);
    if (!(left > 0.0)) {
      // Driven to its checked end already: nothing to drive on along (offline, always so).
    } else if (!(left >= needed)) {
      why += fmt::format("; {:.3f} m left of the last feasible tentacle, at least {} m needed", left, needed);
    } else if (params_.commitment_tolerance != INFINITY &&
               (off = off_commitment(input.measured.pose)) > params_.commitment_tolerance) {
      why += fmt::format("; the robot is {:.3f} m off the last feasible tentacle (at most {} m)", off,
                         params_.commitment_tolerance);
    } else {
      const Tentacle rest_tentacle(config.method, from, rest);
      const VelocityCommand command = tentacle_command(rest_tentacle, params_.command_lead);
      if (planner_->checker().sweep(rest_tentacle, left).reason != Elimination::none) {
        why += "; the rest of the last feasible tentacle is blocked from where the robot will be";
      } else if (admissible && !admissible(command, rest_tentacle)) {
        why += "; driving on along the last feasible tentacle is vetoed";
      } else {
        ++committed_steps_;
        decided_time_ = input.time;
        return decided(
            SessionStatus::committed, command, rest_tentacle, left,
            fmt::format("{}; driving on along the last feasible tentacle, {:.2f} m of it left", why, left));
      }
    }
  }
  committed_.reset();
  arriving_ = false;
  // Issue 13 point 5: recovery, a turn on the spot toward the freest heading.
  if (config.pivot_recovery && online()) {
    if (std::abs(input.measured_speed) > kTurnAtRestSpeed) {
      why += "; stopping before a turn on the spot";
    } else {
      // Issue 13 points 5 and 7: where the planner's footprint overlaps something already, every way out
      // would fail at its start: the recovery's own margin, if there is one.
      const Pose& pose = input.measured.pose;
      manoeuvre_with_recovery_ = false;
      if (planner_->recovery_checker() &&
          planner_->checker().sweep_rotation(pose, 0.0).reason != Elimination::none) {
        manoeuvre_with_recovery_ = true;
        why += fmt::format("; the footprint padded by {} m overlaps here: the recovery checks with {} m",
                           config.footprint_margin, config.recovery_margin);
      }
      const CollisionChecker& checker = manoeuvre_checker();
      // A reverse first when the last recoveries came to nothing (turns that alternate).
      const bool reverse_first = config.reverse_distance > 0.0 && recoveries_ >= kRecoveriesBeforeReverse;
      std::optional<Turn> way = reverse_first ? recovery_reverse(pose, checker) : std::nullopt;
      if (!way) way = recovery_turn(pose, checker, input);
      if (!way && config.reverse_distance > 0.0 && !reverse_first) way = recovery_reverse(pose, checker);
      if (way) {
        turn_ = way;
        ++recoveries_;
        if (std::optional<SessionUpdate> turning = drive_turn(input, admissible_turn)) {
          turning->message = why + "; " + turning->message;
          last_.message = turning->message;
          turning->step = std::move(step);
          return *turning;
        }
        if (turn_) why += "; the turn on the spot is done already";
        turn_.reset();
      } else {
        why += "; recovery failed: no turn on the spot of up to 165 degrees either way is free";
        if (config.reverse_distance > 0.0) why += ", nor a reverse";
      }
    }
  }
  last_ = SessionUpdate{};
  last_.status = SessionStatus::blocked;
  last_.zoom = zoom;
  last_.message = why + ": stopping";
  SessionUpdate out = last_;
  out.step = std::move(step);
  return out;
}

// Issue 13 point 5: the turn on the spot.

std::optional<PlanningSession::Turn> PlanningSession::recovery_turn(const Pose& pose,
                                                                    const CollisionChecker& checker,
                                                                    const SessionInput& input) const {
  const PlannerConfig& config = planner_->config();
  const SpeedSet& set = planner_->speed_set();
  constexpr double kStep = std::numbers::pi / 12.0;  // 15 degrees
  constexpr int kMostSteps = 11;                     // 165 degrees: the direction of a turn stays clear
  const double resolution = checker.map().grid().resolution();
  const double ahead = std::max(0.5, checker.robot().footprint.circumscribed_radius());  // [m]
  const double straight_length = set.length(set.straight_index());                       // [m]
  std::optional<Turn> best;
  double best_score = -INFINITY, best_bearing = INFINITY;
  for (const int direction : {1, -1}) {
    const RotationSweepResult swept = checker.sweep_rotation(pose, direction * kMostSteps * kStep);
    // The turn must be free up to its target and the tolerance past it.
    double free = swept.reason == Elimination::none ? INFINITY : std::abs(swept.turned);
    // Issue 14: a rear-aware turn goes no further than what was seen free.
    if (input.seen_turn) free = std::min(free, input.seen_turn(pose, direction * kMostSteps * kStep));
    for (int k = 1; k <= kMostSteps && k * kStep + config.yaw_tolerance < free; ++k) {
      const double heading = pose.theta + direction * k * kStep;
      double score;  // higher is better
      if (route_) {
        score = -route_->cost_to_go({pose.x + ahead * std::cos(heading), pose.y + ahead * std::sin(heading)});
        if (!std::isfinite(score)) continue;
      } else {
        // The freest: the longest free straight way ahead, to the cell.
        const Tentacle straight(Method::classic, MotionState{{pose.x, pose.y, heading}, 0.0},
                                TentacleSpec{set.straight_index(), set.speed(), 0.0, straight_length,
                                             checker.robot().rotational_acceleration});
        score = std::floor(checker.sweep(straight, straight_length).arc_length / resolution);
      }
      const double bearing = std::abs(std::remainder(
          std::atan2(destination_.y - pose.y, destination_.x - pose.x) - heading, 2.0 * std::numbers::pi));
      if (score > best_score || (score == best_score && bearing < best_bearing)) {
        best_score = score;
        best_bearing = bearing;
        best = Turn{TurnKind::recovery, heading, direction, {}};
      }
    }
  }
  return best;
}

SweepResult PlanningSession::sweep_back(const Pose& pose, double length, const CollisionChecker& checker,
                                        const CollisionChecker& reverse) const {
  // The footprint turned by π, driven forward from the pose turned by π: the robot driven straight back.
  const Tentacle back(Method::classic, MotionState{{pose.x, pose.y, pose.theta + std::numbers::pi}, 0.0},
                      TentacleSpec{planner_->speed_set().straight_index(), planner_->config().reverse_speed,
                                   0.0, length, checker.robot().rotational_acceleration});
  return reverse.sweep(back, length);
}

std::optional<PlanningSession::Turn> PlanningSession::recovery_reverse(
    const Pose& pose, const CollisionChecker& checker) const {
  const PlannerConfig& config = planner_->config();
  const CollisionChecker* reverse = planner_->reverse_checker(checker);
  if (!reverse) return std::nullopt;
  const double length = config.reverse_distance + kReverseStopAllowance;
  const SweepResult swept = sweep_back(pose, length, checker, *reverse);
  const double free = swept.reason == Elimination::none ? length : swept.free_length;
  const double target = std::min(config.reverse_distance, free - kReverseStopAllowance);
  if (!(target >= kMinReverse)) return std::nullopt;
  return Turn{TurnKind::reverse, target, -1, pose};
}

std::optional<SessionUpdate> PlanningSession::drive_reverse(const SessionInput& input,
                                                            const AdmissibleTurn& admissible_turn) {
  const PlannerConfig& config = planner_->config();
  const Turn turn = *turn_;
  const Pose& pose = input.measured.pose;
  // Driven back so far, along the heading it started at [m].
  const double back = -((pose.x - turn.from.x) * std::cos(turn.from.theta) +
                        (pose.y - turn.from.y) * std::sin(turn.from.theta));
  const double left = turn.target - back;
  // Done once a stop would end at the target: what the measured speed coasts until a stop takes effect.
  if (left <= kMinReverse / 2.0 + std::abs(input.measured_speed) * 0.2) return std::nullopt;
  auto decided = [&](const VelocityCommand& command, std::string message) {
    committed_.reset();
    arriving_ = false;
    last_ = SessionUpdate{};
    last_.status = SessionStatus::recovering;
    last_.command = command;
    last_.message = std::move(message);
    SessionUpdate out = last_;
    return out;
  };
  if (input.measured_speed > kTurnAtRestSpeed)
    return decided({}, fmt::format("recovery: stopping before a reverse of {:.2f} m", left));
  const CollisionChecker& checker = manoeuvre_checker();
  const SweepResult swept =
      sweep_back(pose, left + kReverseStopAllowance, checker, *planner_->reverse_checker(checker));
  if (swept.reason != Elimination::none) {
    turn_.reset();
    return stop(
        SessionStatus::blocked,
        fmt::format("recovery failed: the reverse of {:.2f} m is blocked ({}) {:.2f} m into it: stopping",
                    left, to_string(swept.reason), swept.arc_length));
  }
  const VelocityCommand command{-config.reverse_speed, 0.0};
  if (admissible_turn && !admissible_turn(command)) {
    turn_.reset();
    return stop(
        SessionStatus::blocked,
        fmt::format("recovery failed: the reverse at {:.2f} m/s is vetoed: what the robot would drive "
                    "under it is not proven free: stopping",
                    command.speed));
  }
  return decided(
      command, fmt::format("recovery: reversing at {:.2f} m/s, {:.2f} m to go", config.reverse_speed, left));
}

std::optional<SessionUpdate> PlanningSession::drive_turn(const SessionInput& input,
                                                         const AdmissibleTurn& admissible_turn) {
  const PlannerConfig& config = planner_->config();
  const Turn turn = *turn_;
  if (turn.kind == TurnKind::reverse) return drive_reverse(input, admissible_turn);
  const Pose& pose = input.measured.pose;
  const double error = std::remainder(turn.target - pose.theta, 2.0 * std::numbers::pi);
  // Done where a stop now would end: the yaw rate in the turn's direction brakes at α over ω² / 2α.
  const double alpha = planner_->checker().robot().rotational_acceleration;
  const double yaw_rate = input.measured.yaw_rate;
  const double coasting =
      yaw_rate * turn.direction > 0.0 ? turn.direction * yaw_rate * yaw_rate / (2.0 * alpha) : 0.0;
  const double at_stop = error - coasting;
  if (std::abs(at_stop) <= config.yaw_tolerance || at_stop * turn.direction < 0.0) return std::nullopt;
  const SessionStatus status =
      turn.kind == TurnKind::recovery ? SessionStatus::recovering : SessionStatus::turning;
  const char* const what = turn.kind == TurnKind::recovery   ? "recovery"
                           : turn.kind == TurnKind::approach ? "final approach"
                                                             : "goal heading";
  auto decided = [&](const VelocityCommand& command, std::string message) {
    committed_.reset();
    arriving_ = false;
    last_ = SessionUpdate{};
    last_.status = status;
    last_.command = command;
    last_.message = std::move(message);
    SessionUpdate out = last_;
    return out;
  };
  auto refused = [&](const std::string& why) -> std::optional<SessionUpdate> {
    turn_.reset();
    if (turn.kind == TurnKind::approach) return std::nullopt;  // drive the chosen tentacle instead
    if (turn.kind == TurnKind::heading)
      return stop(
          SessionStatus::arrived,
          fmt::format("arrived within {} m of the destination after {} tentacles, {:.2f} m, {:.2f} s; "
                      "the goal heading is not reached, {:.3f} rad off: {}",
                      config.arrival_tolerance, chosen_steps_, travelled_, input.time - start_time_,
                      std::abs(error), why));
    return stop(SessionStatus::blocked, fmt::format("recovery failed: {}: stopping", why));
  };
  if (std::abs(input.measured_speed) > kTurnAtRestSpeed)
    return decided({}, fmt::format("{}: stopping before a turn on the spot of {:.2f} rad", what, error));
  // The rest of the turn, and what braking the measured yaw rate needs past it.
  const double braking = yaw_rate * yaw_rate / (2.0 * alpha);
  const double sweep = turn.direction * std::min(std::abs(error) + braking, 4.0 * std::numbers::pi);
  const RotationSweepResult swept = manoeuvre_checker().sweep_rotation(pose, sweep);
  if (swept.reason != Elimination::none)
    return refused(fmt::format("the turn on the spot of {:.2f} rad is blocked ({}) {:.2f} rad into it", sweep,
                               to_string(swept.reason), std::abs(swept.turned)));
  if (input.seen_turn) {
    const double seen = input.seen_turn(pose, sweep);
    if (seen < std::abs(sweep))
      return refused(
          fmt::format("the turn on the spot of {:.2f} rad sweeps what was not seen free {:.2f} rad "
                      "into it",
                      sweep, seen));
  }
  const VelocityCommand command{
      0.0, turn.direction * std::min(config.pivot_yaw_rate, std::sqrt(2.0 * alpha * std::abs(error)))};
  if (admissible_turn && !admissible_turn(command))
    return refused(
        fmt::format("the turn on the spot at {:.2f} rad/s is vetoed: what the robot would drive "
                    "under it is not proven free",
                    command.yaw_rate));
  return decided(command, fmt::format("{}: turning on the spot at {:.2f} rad/s, {:.2f} rad to go", what,
                                      command.yaw_rate, error));
}

}  // namespace tentacles
