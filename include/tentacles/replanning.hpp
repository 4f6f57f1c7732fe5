#pragma once

// Three ways to drive a planner toward a goal, with one result, so that they can be compared on the same
// maps (issue 11, point 4: the thesis's claim that modified tentacles "reduce the re-planning computation
// caused by driving deviation").
//
//  - open: plan the chain once (Planner::plan) and send each tentacle's command for its duration,
//  time-indexed
//    (execute_open_loop), never looking at the robot: the thesis's chapter 6 experiment, plan_and_drive().
//  - receding: a planning step from the measured state at the replan rate (drive_closed_loop(), the ROS
//    node's receding-horizon mode).
//  - replan_on_deviation: plan a whole chain from the measured state, drive it, and plan a new one from the
//    measured state whenever the robot strays more than D from the plan in force, or the chain ends short of
//    the goal.
//
// How replan_on_deviation drives the chain, and why. The chain is followed by PlanFollower (follower.hpp,
// progress-indexed, the ROS node's thesis mode), not replayed against the clock (execute_open_loop):
//  - a chair has a path follower; a time-indexed replay runs ahead of a robot that lags (latency, motor lag,
//    a start from rest) and counts that lag as deviation although the robot is on the checked path;
//  - the follower's command is the segment's own (v_k, ω_j) plus a small correction, so a robot that drives
//    the chain exactly (the thesis model on a modified chain: the consistency check) is never corrected, and
//    what remains is the deviation that the robot's dynamics cause: a classic chain's curvature steps, which
//    no robot with a finite α can follow, and the realistic model's latency, lag and noise.
// How "strays from the plan" is measured: the follower's path error, the distance from the measured axle
// midpoint to the planned position at the robot's progress along the chain (the measured position projected
// onto the chain, never backward). That is where the robot is against the footprint sweep that the planner
// checked; the time-aligned deviation (the thesis's "biggest deviation", measure_deviation) adds the
// along-track lag, which moves the robot along the checked path, not off it.
// Planning takes no robot time here: the robot is frozen while a chain is planned.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tentacles/closed_loop.hpp"
#include "tentacles/execution.hpp"
#include "tentacles/follower.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles {

enum class LoopMode : std::uint8_t { open, receding, replan_on_deviation };
std::string_view to_string(LoopMode mode);  // "open", "receding", "replan_on_deviation"

struct LoopParams {
  LoopMode mode = LoopMode::open;
  // The control rate of every mode; receding: all of it (its ticks_per_replan sets the replan rate);
  // replan_on_deviation: control_rate, progress_timeout, time_limit and clearance_limit.
  ClosedLoopParams closed_loop;
  int substeps = 8;                // open: poses recorded per tick (ExecutionParams::substeps), 1..100000
  double replan_deviation = 0.25;  // D: re-plan when the path error exceeds it [m], in (0, 10]
  FollowerGains follower;          // its max_path_error is not used: D decides
  int max_replans = 10000;         // replan_on_deviation ends after this many re-plans, in 1..100000
};

/// Throws InvalidArgument naming the field and the value.
void validate(const LoopParams& params);

/// How a run ended, for the driven robot (not for a plan).
enum class DriveOutcome : std::uint8_t {
  arrived,       // the robot's position came within the arrival tolerance
  blocked,       // no tentacle was free from where the robot was (and it stopped, closed loop)
  no_progress,   // the goal came no nearer: the plan said so (open), or for progress_timeout (closed loop)
  time_limit,    // closed loop: still going at the time limit
  plan_ended,    // open: the chain ended (iteration limit) short of the goal
  replan_limit,  // replan_on_deviation: max_replans reached
  invalid_destination,  // the destination cannot be reached at all (the planner's check): nothing driven
};
std::string_view to_string(DriveOutcome outcome);

enum class ReplanReason : std::uint8_t {
  deviation,  // the path error exceeded D
  chain_end,  // the chain ended short of the goal
  step,       // receding: a planning step at the replan rate
};
std::string_view to_string(ReplanReason reason);

struct Replan {
  double time = 0.0;    // [s]
  RobotState measured;  // the state planned from
  ReplanReason reason = ReplanReason::step;
  double deviation = 0.0;  // the path error from the plan in force at that instant [m]; 0 for `step`
};

/// A chain as planned, and from where.
struct LoopPlan {
  double time = 0.0;  // [s]
  MotionState start;
  PlanResult plan;
};

struct LoopRun {
  LoopMode mode = LoopMode::open;
  DriveOutcome outcome = DriveOutcome::time_limit;
  std::string message;          // why, in words, when it did not arrive
  std::vector<Replan> replans;  // every plan after the first one
  std::vector<LoopPlan> plans;  // open: one; replan_on_deviation: the first and one per re-plan; receding:
                                // none (drive_closed_loop plans a step at a time)
  std::vector<TrajectoryPoint> trace;  // the robot at each control tick, and at the end
  double time = 0.0;                   // robot time at the end [s]
  double driven_length = 0.0;          // of the axle midpoint [m]
  // The biggest path error from the plan in force (see above), over the whole run [m]; empty for receding,
  // which has no chain to measure against. The open mode measures the same way, beside the time-aligned
  // deviation that plan_and_drive reports.
  std::optional<double> max_deviation;
  std::optional<LoopCollision> collision;  // the first of the true footprint along the driven path, gapless
  double closest = 0.0;  // the footprint's least clearance along the driven path, up to clearance_limit [m]
  // Issue 14 point 2, receding among people (ClosedLoopParams::crowd): `collision` is then the first contact
  // while the chair moved; a contact at rest is this one. ClosedLoopResult's.
  bool crowd = false;
  std::optional<LoopCollision> rest_contact;
  int scans = 0;

  int replans_for(ReplanReason reason) const;
  /// Re-plans (of every reason, or of one) per 100 m driven; 0 when nothing was driven.
  double replans_per_100m() const;
  double replans_per_100m(ReplanReason reason) const;
};

/// Drives the robot from `start` toward `destination` in the given mode; `truth` is the footprint checked
/// along the driven path (the planner's checker, or one without the planner's padding), without gaps as
/// drive_closed_loop() checks it. `start` as validate(MotionState) takes it, the destination within 1e8 m.
///
/// Work: open, one Planner::plan and its execution (execute_open_loop's bound) driven twice, once recorded
/// and once through the footprint check; receding, drive_closed_loop()'s; replan_on_deviation, at most
/// time_limit x control_rate <= 1e7 ticks, each a follower update and a monitored simulator advance (as
/// drive_closed_loop's), and at most max_replans + 1 Planner::plan calls, each with a follower over its
/// chain.
LoopRun run_loop(const Planner& planner, const CollisionChecker& truth, const MotionState& start,
                 Vec2 destination, const RobotModelParams& model, const LoopParams& params);

}  // namespace tentacles
