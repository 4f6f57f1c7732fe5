#pragma once

// The thesis mode's executor, beside execute_open_loop() (execution.hpp): drives a chain of tentacles that
// Planner::plan produced once, correcting toward it from the measured pose. The ROS node's thesis mode
// uses it directly; ros/test/test_core.cpp drives it with the library's simulator.

#include <vector>

#include "tentacles/planner.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles {

/// How hard the follower corrects the measured pose toward the planned path. The corrections are light: the
/// command is each segment's own (v_k, omega_j), and a robot that drives the plan exactly is never corrected.
struct FollowerGains {
  double lateral = 1.0;         // k_y: yaw rate per metre of lateral error, per m/s of speed [1/m^2]
  double heading = 1.0;         // k_theta: yaw rate per radian of heading error, per m/s of speed [1/m]
  double max_path_error = 0.5;  // farther than this from the planned path, the follower gives up [m]
};

/// Follows the planned chain indexed by progress (arc length along the plan), not by time: the measured
/// position is projected onto the planned path, never backward, and the command is the feedforward (v_k,
/// omega_j) of the segment there, plus omega_corr = -v (k_y e_y + k_theta sin e_theta) from the lateral and
/// heading errors with respect to the planned state at that progress. Indexing by progress keeps the follower
/// in step when the robot is held up (a stop for stale odometry) or lags (latency, motor lag), where a
/// time-indexed replay would run ahead of the robot. A segment's command starts on the control tick nearest
/// to the robot reaching its start, as a 30 Hz controller must (spec §8); along a modified tentacle the
/// robot's yaw rate then ramps exactly as planned.
class PlanFollower {
 public:
  /// `plan` must have at least one segment; `start` is the state it was planned from.
  PlanFollower(const PlanResult& plan, const MotionState& start, FollowerGains gains = {},
               double sample_spacing = 0.01);

  struct Output {
    VelocityCommand command;
    int segment = 0;             // the segment being driven, index into plan.segments
    double progress = 0.0;       // arc length along the chain [m]
    double lateral_error = 0.0;  // e_y: positive when the robot is left of the path [m]
    double heading_error = 0.0;  // e_theta = theta - theta_planned, wrapped [rad]
    double path_error = 0.0;     // distance from the planned position at that progress [m]
    bool finished = false;       // the robot has passed the end of the chain
    bool off_path = false;       // farther than max_path_error from it
  };

  /// One control tick: the measured pose and the control period [s].
  Output update(const Pose& measured, double control_period);

  double length() const { return segment_end_.empty() ? 0.0 : segment_end_.back(); }
  double progress() const { return progress_; }

 private:
  struct Sample {
    double s;
    double x, y;
  };
  int segment_at(double s) const;
  MotionState planned_at(double s) const;

  std::vector<Segment> segments_;
  std::vector<double> segment_start_, segment_end_;
  std::vector<Sample> samples_;
  FollowerGains gains_;
  double progress_ = 0.0;
  std::size_t cursor_ = 0;  // the sample nearest the last progress
};

}  // namespace tentacles
