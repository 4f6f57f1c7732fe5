#pragma once

namespace tentacles {

/// A planar pose of the robot's reference point, the midpoint of the drive axle (spec §1).
struct Pose {
  double x = 0.0;      // [m]
  double y = 0.0;      // [m]
  double theta = 0.0;  // heading, counter-clockwise from the world x axis [rad]
};

/// What a tentacle starts from and what the planner chains: the pose and the yaw rate there.
struct MotionState {
  Pose pose;
  double yaw_rate = 0.0;  // ω, positive turns left [rad/s]
};

/// A point along a tentacle, with where it lies on it.
struct TentacleSample {
  double arc_length = 0.0;  // s from the tentacle's start [m]
  double time = 0.0;        // s / v [s]
  MotionState state;
};

}  // namespace tentacles
