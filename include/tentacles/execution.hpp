#pragma once

#include <optional>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles {

/// How the chosen tentacles are driven (thesis ch. 6: no re-planning).
struct ExecutionParams {
  double control_rate = 30.0;  // commands per second [Hz], in [1, 1000]
  int substeps = 8;            // poses recorded per tick for the collision check of the true path, 1..100000
  bool start_at_rest = false;  // the robot stands at the start; else it already drives the first tentacle's
                               // speed and the start's yaw rate
};

void validate(const ExecutionParams& params);

struct TrajectoryPoint {
  double time = 0.0;  // [s]
  Pose pose;
  double speed = 0.0;     // [m/s]
  double yaw_rate = 0.0;  // [rad/s]
};

/// The true path: what the robot drove.
struct Execution {
  std::vector<TrajectoryPoint> ticks;     // at the control rate, t = 0 .. the last command's end
  std::vector<Pose> fine;                 // `substeps` poses per tick, for the collision check
  std::vector<VelocityCommand> commands;  // one per tick
};

/// Sends each chosen tentacle's command (v_k, ω_j) for round(duration · rate) ticks (at least one), one
/// tentacle after another, and records the true path. When the planner rounded its lengths to whole control
/// periods (PlannerConfig::control_period = 1 / rate), every switch falls on a tick and nothing is lost to
/// rounding. Throws InvalidArgument, before driving, when the ticks times the sub-steps would record more
/// than kMaxExecutionPoses (1e7) poses; each pose costs one simulator advance of 1 / (rate · substeps)
/// seconds.
Execution execute_open_loop(const PlanResult& plan, const MotionState& start,
                            DifferentialDriveSimulator& simulator, const ExecutionParams& params);

/// The planned state at time t (finite) along the chain of segments; t is clamped to [0, plan duration].
MotionState planned_state_at(const PlanResult& plan, const MotionState& start, double time);

}  // namespace tentacles
