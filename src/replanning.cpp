#include "tentacles/replanning.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"
#include "footprint_monitor.hpp"

namespace tentacles {

std::string_view to_string(LoopMode mode) {
  switch (mode) {
    case LoopMode::open:
      return "open";
    case LoopMode::receding:
      return "receding";
    case LoopMode::replan_on_deviation:
      return "replan_on_deviation";
  }
  return "unknown";
}

std::string_view to_string(DriveOutcome outcome) {
  switch (outcome) {
    case DriveOutcome::arrived:
      return "arrived";
    case DriveOutcome::blocked:
      return "blocked";
    case DriveOutcome::no_progress:
      return "no_progress";
    case DriveOutcome::time_limit:
      return "time_limit";
    case DriveOutcome::plan_ended:
      return "plan_ended";
    case DriveOutcome::replan_limit:
      return "replan_limit";
    case DriveOutcome::invalid_destination:
      return "invalid_destination";
  }
  return "unknown";
}

std::string_view to_string(ReplanReason reason) {
  switch (reason) {
    case ReplanReason::deviation:
      return "deviation";
    case ReplanReason::chain_end:
      return "chain_end";
    case ReplanReason::step:
      return "step";
  }
  return "unknown";
}

void validate(const LoopParams& p) {
  validate(p.closed_loop);
  detail::require_count("substeps", p.substeps, 1, kMaxSubsteps);
  detail::require_above("replan_deviation", p.replan_deviation, 0.0, kMaxReplanDeviation, "m");
  detail::require_count("max_replans", p.max_replans, 1, kMaxReplans);
  detail::require_in("follower.lateral", p.follower.lateral, 0.0, kMaxFollowerGain, "1/m^2");
  detail::require_in("follower.heading", p.follower.heading, 0.0, kMaxFollowerGain, "1/m");
}

int LoopRun::replans_for(ReplanReason reason) const {
  return static_cast<int>(
      std::count_if(replans.begin(), replans.end(), [&](const Replan& r) { return r.reason == reason; }));
}

double LoopRun::replans_per_100m() const {
  return driven_length > 0.0 ? 100.0 * static_cast<double>(replans.size()) / driven_length : 0.0;
}

double LoopRun::replans_per_100m(ReplanReason reason) const {
  return driven_length > 0.0 ? 100.0 * replans_for(reason) / driven_length : 0.0;
}

namespace {

using detail::FootprintMonitor;

// How fast any footprint point can move under any command that the loops send [m/s]: the speed and the
// largest yaw rate, each with six standard deviations of the wheels' noise.
// The noise's yaw rate is the driven robot's (the planner's): its track width.
double footprint_reach(const Planner& planner, const CollisionChecker& truth, const RobotModelParams& model,
                       double speed) {
  const double noise = model.kind == RobotModelKind::realistic ? 6.0 * model.wheel_speed_noise : 0.0;
  return speed + noise +
         truth.robot().footprint.circumscribed_radius() *
             (kMaxYawRate + 2.0 * noise / planner.checker().robot().track_width);
}

double distance(const Pose& pose, Vec2 point) {
  return std::hypot(point.x - pose.x, point.y - pose.y);
}

TrajectoryPoint trace_point(const RobotState& s) {
  return {s.time, s.pose, s.speed, s.yaw_rate};
}

// The first collision over the claims, and the least clearance.
void take_footprint(const ClosedLoopResult& monitored, LoopRun& run) {
  run.closest = *std::min_element(monitored.closest.begin(), monitored.closest.end());
  for (const auto& collision : monitored.collision)
    if (collision && (!run.collision || collision->time < run.collision->time)) run.collision = collision;
  run.driven_length = monitored.driven_length;
}

DriveOutcome outcome_of(PlanStatus status) {
  switch (status) {
    case PlanStatus::arrived:
      return DriveOutcome::arrived;
    case PlanStatus::destination_invalid:
      return DriveOutcome::invalid_destination;
    case PlanStatus::all_blocked:
      return DriveOutcome::blocked;
    case PlanStatus::no_progress:
      return DriveOutcome::no_progress;
    case PlanStatus::iteration_limit:
      return DriveOutcome::plan_ended;
  }
  return DriveOutcome::plan_ended;
}

// The biggest path error of a trace from one chain, as the follower measures it.
double biggest_path_error(const PlanResult& plan, const MotionState& start,
                          const std::vector<TrajectoryPoint>& trace, double period) {
  if (plan.segments.empty()) return 0.0;
  PlanFollower follower(plan, start);
  double biggest = 0.0;
  for (const TrajectoryPoint& p : trace) {
    const PlanFollower::Output out = follower.update(p.pose, period);
    if (out.finished) break;
    biggest = std::max(biggest, out.path_error);
  }
  return biggest;
}

LoopRun run_open(const Planner& planner, const CollisionChecker& truth, const MotionState& start,
                 Vec2 destination, const RobotModelParams& model, const LoopParams& params) {
  LoopRun run;
  run.mode = LoopMode::open;
  const ExecutionParams execution{params.closed_loop.control_rate, params.substeps};
  run.plans.push_back({0.0, start, planner.plan(start, destination)});
  const PlanResult& plan = run.plans.front().plan;
  run.message = plan.message;
  // The commands as execute_open_loop sends them, driven again through the gapless footprint check: the
  // same model and seed draw the same noise, command by command.
  DifferentialDriveSimulator recorder(planner.checker().robot(), model);
  ExecutionParams from = execution;
  from.start_at_rest =
      starts_at_rest(model);  // as plan_and_drive: the realistic chair sets off from standing
  const Execution recorded = execute_open_loop(plan, start, recorder, from);
  const double speed = plan.segments.empty() ? 0.0 : plan.segments.front().tentacle.speed();
  ClosedLoopResult monitored;
  FootprintMonitor monitor(truth, params.closed_loop.clearance_limit,
                           footprint_reach(planner, truth, model, speed), monitored);
  DifferentialDriveSimulator simulator(planner.checker().robot(), model);
  if (starts_at_rest(model))
    simulator.reset_at_rest(start.pose);
  else
    simulator.reset(start, speed);
  monitor.begin(simulator.state());
  const double period = 1.0 / execution.control_rate;
  bool arrived = false;
  const double tolerance = planner.config().arrival_tolerance;
  for (std::size_t tick = 0; tick < recorded.commands.size(); ++tick) {
    run.trace.push_back(trace_point(simulator.state()));
    arrived = arrived || distance(simulator.state().pose, destination) <= tolerance;
    simulator.command(recorded.commands[tick]);
    monitor.advance(simulator, static_cast<double>(tick + 1) * period - simulator.state().time,
                    Claim::chosen);
  }
  run.trace.push_back(trace_point(simulator.state()));
  arrived = arrived || distance(simulator.state().pose, destination) <= tolerance;
  run.time = simulator.state().time;
  take_footprint(monitored, run);
  run.max_deviation = biggest_path_error(plan, start, run.trace, period);
  run.outcome =
      arrived ? DriveOutcome::arrived
              : (plan.status == PlanStatus::arrived ? DriveOutcome::plan_ended : outcome_of(plan.status));
  if (arrived)
    run.message.clear();
  else if (plan.status == PlanStatus::arrived)
    run.message =
        "the chain arrives, the driven robot did not: its true path stays outside the arrival circle";
  return run;
}

LoopRun run_receding(const Planner& planner, const CollisionChecker& truth, const MotionState& start,
                     Vec2 destination, const RobotModelParams& model, const LoopParams& params) {
  LoopRun run;
  run.mode = LoopMode::receding;
  if (const DestinationCheck check = planner.check_destination(destination); !check.valid) {
    run.outcome = DriveOutcome::invalid_destination;
    run.message = check.reason;
    run.trace.push_back({0.0, start.pose, planner.speed_set().speed(), start.yaw_rate});
    return run;
  }
  std::vector<LoopTick> ticks;
  const ClosedLoopResult result =
      drive_closed_loop(planner, truth, start, destination, model, params.closed_loop, &ticks);
  bool first = true;
  for (const LoopTick& tick : ticks) {
    run.trace.push_back(trace_point(tick.state));
    if (!tick.planned) continue;
    if (!first) run.replans.push_back({tick.state.time, tick.state, ReplanReason::step, 0.0});
    first = false;
  }
  switch (result.outcome) {
    case LoopOutcome::arrived:
      run.outcome = DriveOutcome::arrived;
      break;
    case LoopOutcome::blocked:
      run.outcome = DriveOutcome::blocked;
      run.message = "every tentacle blocked, at rest";
      break;
    case LoopOutcome::no_progress:
      run.outcome = DriveOutcome::no_progress;
      run.message = "the goal came no nearer for progress_timeout";
      break;
    case LoopOutcome::time_limit:
      run.outcome = DriveOutcome::time_limit;
      run.message = "still going at the time limit";
      break;
    case LoopOutcome::destination_invalid:
      run.outcome = DriveOutcome::invalid_destination;
      run.message = planner.check_destination(destination).reason;
      break;
  }
  run.time = result.time;
  take_footprint(result, run);
  run.crowd = params.closed_loop.crowd.has_value();
  run.rest_contact = result.rest_contact;
  run.scans = result.scans;
  return run;
}

bool at_rest(const RobotState& s) {
  constexpr double kWheelAtRest = 1e-3;  // [m/s], as drive_closed_loop's stop
  return std::abs(s.left_wheel) < kWheelAtRest && std::abs(s.right_wheel) < kWheelAtRest &&
         s.reference_yaw_rate == 0.0;
}

LoopRun run_replanning(const Planner& planner, const CollisionChecker& truth, const MotionState& start,
                       Vec2 destination, const RobotModelParams& model, const LoopParams& params) {
  LoopRun run;
  run.mode = LoopMode::replan_on_deviation;
  const ClosedLoopParams& loop = params.closed_loop;
  const PlannerConfig& config = planner.config();
  const double speed = planner.speed_set().speed();
  const double period = 1.0 / loop.control_rate;
  ClosedLoopResult monitored;
  FootprintMonitor monitor(truth, loop.clearance_limit, footprint_reach(planner, truth, model, speed),
                           monitored);
  DifferentialDriveSimulator simulator(planner.checker().robot(), model);
  if (starts_at_rest(model))
    simulator.reset_at_rest(start.pose);
  else
    simulator.reset(start, speed);
  monitor.begin(simulator.state());

  std::optional<PlanFollower> follower;
  // Plans a chain from the measured state; false when it has nothing to drive.
  auto plan_from = [&](const RobotState& measured) {
    const MotionState from{measured.pose, measured.yaw_rate};
    try {
      validate(from, "measured");
    } catch (const InvalidArgument& e) {
      run.outcome = DriveOutcome::blocked;
      run.message = e.what();
      return false;
    }
    run.plans.push_back({measured.time, from, planner.plan(from, destination)});
    const PlanResult& plan = run.plans.back().plan;
    if (plan.segments.empty()) {
      run.outcome = outcome_of(plan.status);
      run.message = plan.message;
      follower.reset();
      return false;
    }
    follower.emplace(plan, from, params.follower);
    return true;
  };

  double best_distance = distance(start.pose, destination), best_time = 0.0;
  double biggest = 0.0;
  bool driving = plan_from(simulator.state());
  bool finished = !driving;
  for (long tick = 0;; ++tick) {
    const RobotState now = simulator.state();
    run.trace.push_back(trace_point(now));
    if (now.time >= loop.time_limit - 1e-9) {
      if (!finished) {
        run.outcome = DriveOutcome::time_limit;
        run.message = "still going at the time limit";
      }
      break;
    }
    if (finished && at_rest(now)) break;
    VelocityCommand command;  // a stop unless a chain is driven
    if (!finished) {
      const double to_goal = distance(now.pose, destination);
      if (to_goal <= config.arrival_tolerance) {
        run.outcome = DriveOutcome::arrived;
        run.message.clear();
        finished = true;
      } else if (to_goal < best_distance - config.min_progress) {
        best_distance = to_goal;
        best_time = now.time;
      } else if (now.time - best_time > loop.progress_timeout) {
        run.outcome = DriveOutcome::no_progress;
        run.message = "the goal came no nearer for progress_timeout";
        finished = true;
      }
    }
    if (!finished) {
      PlanFollower::Output out = follower->update(now.pose, period);
      const bool strayed = out.path_error > params.replan_deviation;
      if (strayed || out.finished) {
        if (static_cast<int>(run.replans.size()) >= params.max_replans) {
          run.outcome = DriveOutcome::replan_limit;
          run.message = "max_replans reached";
          finished = true;
        } else {
          biggest = std::max(biggest, out.path_error);
          run.replans.push_back(
              {now.time, now, strayed ? ReplanReason::deviation : ReplanReason::chain_end, out.path_error});
          if (plan_from(now))
            out = follower->update(now.pose, period);
          else
            finished = true;
        }
      }
      if (!finished) {
        biggest = std::max(biggest, out.path_error);
        command = {out.command.speed, std::clamp(out.command.yaw_rate, -kMaxYawRate, kMaxYawRate)};
      }
    }
    simulator.command(command);
    monitor.advance(simulator, static_cast<double>(tick + 1) * period - simulator.state().time,
                    finished ? Claim::stopping : Claim::chosen);
  }
  run.time = simulator.state().time;
  run.max_deviation = biggest;
  take_footprint(monitored, run);
  return run;
}

}  // namespace

LoopRun run_loop(const Planner& planner, const CollisionChecker& truth, const MotionState& start,
                 Vec2 destination, const RobotModelParams& model, const LoopParams& params) {
  validate(params);
  validate(model);
  validate(start, "start");
  detail::require_coordinate("destination.x", destination.x);
  detail::require_coordinate("destination.y", destination.y);
  switch (params.mode) {
    case LoopMode::open:
      return run_open(planner, truth, start, destination, model, params);
    case LoopMode::receding:
      return run_receding(planner, truth, start, destination, model, params);
    case LoopMode::replan_on_deviation:
      return run_replanning(planner, truth, start, destination, model, params);
  }
  throw InvalidArgument("mode: unknown loop mode");
}

}  // namespace tentacles
