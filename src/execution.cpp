#include "tentacles/execution.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"

namespace tentacles {

void validate(const ExecutionParams& p) {
  detail::require_in("control_rate", p.control_rate, kMinControlRate, kMaxControlRate, "Hz");
  detail::require_count("substeps", p.substeps, 1, kMaxSubsteps);
}

namespace {

// The ticks a segment is driven for: its duration in whole control periods, at least one.
long segment_ticks(const Segment& segment, double dt) {
  detail::require_in("segment length", segment.length, 0.0, segment.tentacle.length(), "m");
  // At most kMaxTentacleLength / kMinSpeed / dt = 1e8 ticks, in range of long.
  return std::max(1L, std::lround(segment.length / segment.tentacle.speed() / dt));
}

}  // namespace

Execution execute_open_loop(const PlanResult& plan, const MotionState& start,
                            DifferentialDriveSimulator& simulator, const ExecutionParams& params) {
  validate(params);
  Execution execution;
  const double dt = 1.0 / params.control_rate;
  double total_ticks = 0.0;
  for (const Segment& segment : plan.segments) total_ticks += static_cast<double>(segment_ticks(segment, dt));
  detail::require_at_most("recorded poses", (total_ticks + 1.0) * params.substeps, kMaxExecutionPoses,
                          detail::format_number(total_ticks) + " control ticks of " +
                              std::to_string(params.substeps) +
                              " sub-steps: a lower control rate or fewer sub-steps");
  execution.ticks.reserve(static_cast<std::size_t>(total_ticks) + 1);
  execution.commands.reserve(static_cast<std::size_t>(total_ticks));
  execution.fine.reserve(static_cast<std::size_t>(total_ticks) * params.substeps + 1);
  const double initial_speed = plan.segments.empty() ? 0.0 : plan.segments.front().tentacle.speed();
  if (params.start_at_rest)
    simulator.reset_at_rest(start.pose);
  else
    simulator.reset(start, initial_speed);
  auto record = [&] {
    const RobotState& s = simulator.state();
    execution.ticks.push_back({s.time, s.pose, s.speed, s.yaw_rate});
  };
  record();
  execution.fine.push_back(simulator.state().pose);
  long tick = 0;
  for (const Segment& segment : plan.segments) {
    const long ticks = segment_ticks(segment, dt);
    const VelocityCommand command{segment.tentacle.speed(), segment.tentacle.yaw_rate()};
    for (long n = 0; n < ticks; ++n, ++tick) {
      simulator.command(command);
      execution.commands.push_back(command);
      for (int k = 0; k < params.substeps; ++k) {
        // Tick times from the tick count, so that they do not drift by round-off.
        const double target = (static_cast<double>(tick) + static_cast<double>(k + 1) / params.substeps) * dt;
        simulator.advance(std::max(0.0, target - simulator.state().time));
        execution.fine.push_back(simulator.state().pose);
      }
      record();
    }
  }
  return execution;
}

MotionState planned_state_at(const PlanResult& plan, const MotionState& start, double time) {
  detail::require_finite("time", time);
  if (plan.segments.empty()) return start;
  double t0 = 0.0;
  for (std::size_t i = 0; i < plan.segments.size(); ++i) {
    const Segment& segment = plan.segments[i];
    const double duration = segment.length / segment.tentacle.speed();
    if (time <= t0 + duration || i + 1 == plan.segments.size()) {
      const double s = std::clamp((time - t0) * segment.tentacle.speed(), 0.0, segment.length);
      return segment.tentacle.state_at(s);
    }
    t0 += duration;
  }
  return start;
}

}  // namespace tentacles
