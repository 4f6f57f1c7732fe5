#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <string_view>

#include "tentacles/robot.hpp"
#include "tentacles/state.hpp"

namespace tentacles {

/// A velocity command, as a controller sends it each tick.
struct VelocityCommand {
  double speed = 0.0;     // v [m/s], in [-50, 50]
  double yaw_rate = 0.0;  // ω [rad/s], in [-10, 10]
};

enum class RobotModelKind {
  thesis,  // the yaw rate moves toward the command at no more than α; between commands that move, the speed
           // follows at once (spec §8); a stop brakes and a start from rest accelerates, along a curvature
  realistic,  // the speed always changes within its limits; then latency, motor lag, wheel acceleration
              // limits and wheel speed noise
};
std::string_view to_string(RobotModelKind kind);
RobotModelKind parse_robot_model(std::string_view text);

/// The differential-drive robot's dynamics: the model's own figures. The robot's kinematic limits (its track
/// width ℓ and rotational acceleration α) are the Robot's (robot.hpp), which the simulator is built with.
/// Every realistic effect is off (0) by default.
///
/// How the speed changes. A stop (a command of speed 0) brakes both wheels along the current curvature κ =
/// ω / v: the yaw rate follows v κ down to rest, at a deceleration of the lesser of max_deceleration and the
/// wheel acceleration limit for the outer wheel, w / (1 + |κ| ℓ / 2) (braking_limit(); α does not bind a
/// stop: the yaw rate falls with the speed). A speed that rises (a start from rest, or the realistic model
/// toward any faster command) accelerates along the commanded curvature ω_c / v_c within the same three
/// limits, with max_acceleration in place of max_deceleration; the realistic model lowers a speed toward a
/// slower moving command the same way. The thesis model changes a moving speed to another at once (spec §8).
/// A limit of 0 is none: the thesis model at its defaults stops at once, without turning, and starts a turn
/// at α / |κ|. The linear limits are the model's, not the Robot's: one experiment drives the same robot by
/// the thesis model (none) and the realistic one (documented_realistic_model()).
struct RobotModelParams {
  RobotModelKind kind = RobotModelKind::thesis;
  double max_acceleration = 0.0;          // of the speed v, 0 = none [m/s^2], in [0, 1000]
  double max_deceleration = 0.0;          // braking of the speed v, 0 = none [m/s^2], in [0, 1000]
  double command_latency = 0.0;           // a command takes effect this much later [s], in [0, 10]
  double motor_time_constant = 0.0;       // first-order lag of each wheel's speed [s], in [0, 10]
  double wheel_acceleration_limit = 0.0;  // largest |dV/dt| of a wheel, 0 = none [m/s^2], in [0, 1000]
  double wheel_speed_noise =
      0.0;                       // standard deviation of Gaussian noise on each wheel's speed [m/s], [0, 10]
  std::uint64_t noise_seed = 1;  // of the wheel speed noise, any
};

/// Throws InvalidArgument naming the field.
void validate(const RobotModelParams& params);

/// The realistic model at the figures of a powered wheelchair that `tentacles demo`, `tentacles safety` and
/// the README use (docs/robot-models.md names the sources and says which figures are assumptions): 0.5 m/s²
/// acceleration, 1 m/s² braking, a wheel acceleration limit of 1.02 m/s² (so that on a gentle curve the
/// outer wheel limits the braking), 0.05 s latency, 0.1 s motor lag, 0.005 m/s wheel speed noise.
RobotModelParams documented_realistic_model();

/// The deceleration (or acceleration, from `linear_limit`) of a speed change along curvature `curvature`
/// that keeps both wheels of `robot` within the model's limits: the least of `linear_limit` (0 = none), the
/// wheel limit for the outer wheel (the realistic model's; 0 = none) and α / |κ| [m/s^2]; infinite when
/// nothing limits it (a straight drive with neither limit set).
double speed_change_limit(const Robot& robot, const RobotModelParams& params, double curvature,
                          double linear_limit);

/// The deceleration of a stop along curvature `curvature` [m/s^2]: the least of the braking limit (0 = none)
/// and the realistic model's wheel limit for the outer wheel of `robot` (0 = none); infinite when neither is
/// set (the thesis model at its defaults stops at once). α does not bind it: the yaw rate falls with the
/// speed, κ times it.
double braking_limit(const Robot& robot, const RobotModelParams& params, double curvature);

/// Whether a run of this model starts from rest: the realistic model's do, as a chair sets off from standing
/// and reaches its speed through its limits; the thesis model's keep the thesis's moving start (chapter 6:
/// the robot already drives at v_k, spec §8), on which its consistency check (README's thesis-model tables:
/// the modified chain driven exactly) rests.
bool starts_at_rest(const RobotModelParams& model);

/// What the simulator knows about the robot at an instant.
struct RobotState {
  double time = 0.0;  // [s]
  Pose pose;
  double speed = 0.0;               // v = (V_r + V_l) / 2 [m/s]
  double yaw_rate = 0.0;            // ω = (V_r − V_l) / ℓ [rad/s]
  double reference_speed = 0.0;     // the rate-limited speed the wheels are asked for [m/s]
  double reference_yaw_rate = 0.0;  // the slew-limited yaw rate the wheels are asked for [rad/s]
  double left_wheel = 0.0;          // V_l [m/s]
  double right_wheel = 0.0;         // V_r [m/s]
};

/// A differential-drive robot with wheel ground speeds V_l, V_r (spec §8, [3.1]-[3.9]).
///
/// The thesis model is integrated in closed form while its speed holds: within an interval the yaw rate ramps
/// linearly, then holds, at a constant speed, so the pose follows the same clothoid-then-arc formulas as a
/// modified tentacle. While its speed changes (a stop, a start from rest) it is integrated in 1 ms steps, as
/// the realistic model always is; the realistic model's noise is drawn once per command.
///
/// Cost of one advance: the thesis model, at most two clothoid-or-arc advances per command taking effect
/// within it (each of phase at most (10 + √α) 10 s, 200 rad: at most 400 quadrature panels), or while its
/// speed changes ceil(duration / 1 ms) steps; the realistic model, ceil(duration / 1 ms) steps, at most
/// 10,000, plus one per command taking effect within it.
class DifferentialDriveSimulator {
 public:
  /// Validates the robot (its track width and α drive the model) and the model's parameters.
  DifferentialDriveSimulator(const Robot& robot, RobotModelParams params);

  /// Puts the robot at a state (as validate(MotionState) takes it), moving at `speed` (in [-50, 50] m/s) with
  /// yaw rate state.yaw_rate, as if it had been for a while. reset_at_rest() puts it at rest at a pose.
  void reset(const MotionState& state, double speed);
  void reset_at_rest(const Pose& pose);
  /// Puts the robot at a whole state (its time, reference yaw rate and wheel speeds included), under the
  /// command `active`, with nothing in flight: to foresee from what is known of a robot what it will do. The
  /// state's pose and yaw rate as validate(MotionState) takes them, its time finite and >= 0, speed and
  /// reference speed in [-50, 50] m/s, reference yaw rate in [-10, 10] rad/s, wheels in [-100, 100] m/s;
  /// `active` as command() takes it.
  void reset(const RobotState& state, const VelocityCommand& active);
  /// The command that takes effect now (or after the latency), until the next one.
  void command(const VelocityCommand& command);
  /// Advances time by `duration` seconds, in [0, 10], under the current command.
  void advance(double duration);

  const RobotState& state() const { return state_; }
  const RobotModelParams& params() const { return params_; }
  const Robot& robot() const { return robot_; }
  /// The work done since the last reset: closed-form pieces (a clothoid or an arc each) for the thesis model,
  /// 1 ms integration steps for the realistic one (the wheels' lag exact over a step, the heading by the
  /// trapezoid rule, the position at the step's midpoint heading).
  long integration_steps() const { return integration_steps_; }

 private:
  void advance_thesis(double duration);
  void advance_realistic(double duration);
  void apply_due_commands();
  // The reference speed and yaw rate over one step of `h` seconds under the active command.
  void step_reference(double h);
  // The thesis model drives in closed form while its speed holds at a moving command's.
  bool holds_speed() const;

  Robot robot_;
  RobotModelParams params_;
  RobotState state_;
  VelocityCommand active_;
  // The thesis model's speed follows a moving command at once only once it has reached one: not while it
  // starts from rest or brakes.
  bool cruising_ = false;
  std::deque<std::pair<double, VelocityCommand>> pending_;  // (time it takes effect, command)
  std::mt19937_64 rng_;
  double left_noise_ = 0.0, right_noise_ = 0.0;
  long integration_steps_ = 0;
};

}  // namespace tentacles
