#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <string_view>

#include "tentacles/state.hpp"

namespace tentacles {

/// A velocity command, as a controller sends it each tick.
struct VelocityCommand {
  double speed = 0.0;     // v [m/s], in [-50, 50]
  double yaw_rate = 0.0;  // ω [rad/s], in [-10, 10]
};

enum class RobotModelKind {
  thesis,  // the yaw rate moves toward the command at no more than α; the speed follows at once (spec §8)
  realistic,  // the thesis model, then latency, motor lag, wheel acceleration limits and wheel speed noise
};
std::string_view to_string(RobotModelKind kind);
RobotModelKind parse_robot_model(std::string_view text);

/// The differential-drive robot's dynamics. Every realistic effect is off (0) by default.
struct RobotModelParams {
  RobotModelKind kind = RobotModelKind::thesis;
  double track_width = 0.54;              // ℓ [m], in [0.01, 10]
  double rotational_acceleration = 0.2;   // α, the yaw-rate slew limit [rad/s^2], in [0.01, 100]
  double command_latency = 0.0;           // a command takes effect this much later [s], in [0, 10]
  double motor_time_constant = 0.0;       // first-order lag of each wheel's speed [s], in [0, 10]
  double wheel_acceleration_limit = 0.0;  // largest |dV/dt| of a wheel, 0 = none [m/s^2], in [0, 1000]
  double wheel_speed_noise =
      0.0;                 // standard deviation of Gaussian noise on each wheel's speed [m/s], [0, 10]
  std::uint64_t seed = 1;  // of the noise, any
};

/// Throws InvalidArgument naming the field.
void validate(const RobotModelParams& params);

/// The realistic model at the figures that `tentacles demo`, `tentacles safety` and the README use: 0.05 s
/// latency, 0.1 s motor lag, 1 m/s² wheel acceleration limit, 0.005 m/s wheel speed noise.
RobotModelParams documented_realistic_model(double track_width);

/// What the simulator knows about the robot at an instant.
struct RobotState {
  double time = 0.0;  // [s]
  Pose pose;
  double speed = 0.0;               // v = (V_r + V_l) / 2 [m/s]
  double yaw_rate = 0.0;            // ω = (V_r − V_l) / ℓ [rad/s]
  double reference_yaw_rate = 0.0;  // the slew-limited yaw rate the wheels are asked for [rad/s]
  double left_wheel = 0.0;          // V_l [m/s]
  double right_wheel = 0.0;         // V_r [m/s]
};

/// A differential-drive robot with wheel ground speeds V_l, V_r (spec §8, [3.1]-[3.9]).
///
/// The thesis model is integrated in closed form: within an interval the yaw rate ramps linearly, then holds,
/// at a constant speed, so the pose follows the same clothoid-then-arc formulas as a modified tentacle. The
/// realistic model is integrated with 1 ms RK4 steps; its noise is drawn once per command.
///
/// Cost of one advance: the thesis model, at most two clothoid-or-arc advances per command taking effect
/// within it (each of phase at most (10 + √α) 10 s, 200 rad: at most 400 quadrature panels); the realistic
/// model, ceil(duration / 1 ms) RK4 steps, at most 10,000, plus one per command taking effect within it.
class DifferentialDriveSimulator {
 public:
  explicit DifferentialDriveSimulator(RobotModelParams params);

  /// Puts the robot at a state (as validate(MotionState) takes it), moving at `speed` (in [-50, 50] m/s) with
  /// yaw rate state.yaw_rate, as if it had been for a while.
  void reset(const MotionState& state, double speed);
  /// Puts the robot at a whole state (its time, reference yaw rate and wheel speeds included), under the
  /// command `active`, with nothing in flight: to foresee from what is known of a robot what it will do. The
  /// state's pose and yaw rate as validate(MotionState) takes them, its time finite and >= 0, speed in [-50,
  /// 50] m/s, reference yaw rate in [-10, 10] rad/s, wheels in [-100, 100] m/s; `active` as command() takes
  /// it.
  void reset(const RobotState& state, const VelocityCommand& active);
  /// The command that takes effect now (or after the latency), until the next one.
  void command(const VelocityCommand& command);
  /// Advances time by `duration` seconds, in [0, 10], under the current command.
  void advance(double duration);

  const RobotState& state() const { return state_; }
  const RobotModelParams& params() const { return params_; }
  /// The work done since the last reset: closed-form pieces (a clothoid or an arc each) for the thesis model,
  /// RK4 steps for the realistic one.
  long integration_steps() const { return integration_steps_; }

 private:
  void advance_thesis(double duration);
  void advance_realistic(double duration);
  void apply_due_commands();

  RobotModelParams params_;
  RobotState state_;
  VelocityCommand active_;
  std::deque<std::pair<double, VelocityCommand>> pending_;  // (time it takes effect, command)
  std::mt19937_64 rng_;
  double left_noise_ = 0.0, right_noise_ = 0.0;
  long integration_steps_ = 0;
};

}  // namespace tentacles
