#include "tentacles/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "angles.hpp"
#include "check.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles {

std::string_view to_string(RobotModelKind kind) {
  return kind == RobotModelKind::thesis ? "thesis" : "realistic";
}

RobotModelKind parse_robot_model(std::string_view text) {
  if (text == "thesis") return RobotModelKind::thesis;
  if (text == "realistic") return RobotModelKind::realistic;
  throw InvalidArgument("robot model = \"" + std::string(text) + "\": must be thesis or realistic");
}

void validate(const RobotModelParams& p) {
  detail::require_in("max_acceleration", p.max_acceleration, 0.0, kMaxLinearAcceleration, "m/s^2");
  detail::require_in("max_deceleration", p.max_deceleration, 0.0, kMaxLinearAcceleration, "m/s^2");
  detail::require_in("command_latency", p.command_latency, 0.0, kMaxDelay, "s");
  detail::require_in("motor_time_constant", p.motor_time_constant, 0.0, kMaxDelay, "s");
  detail::require_in("wheel_acceleration_limit", p.wheel_acceleration_limit, 0.0, kMaxWheelAcceleration,
                     "m/s^2");
  detail::require_in("wheel_speed_noise", p.wheel_speed_noise, 0.0, kMaxWheelSpeedNoise, "m/s");
}

RobotModelParams documented_realistic_model() {
  RobotModelParams p;
  p.kind = RobotModelKind::realistic;
  // docs/robot-models.md: where each figure comes from, and which are assumptions.
  p.max_acceleration = 0.5;
  p.max_deceleration = 1.0;
  p.wheel_acceleration_limit = 1.02;
  p.command_latency = 0.05;
  p.motor_time_constant = 0.1;
  p.wheel_speed_noise = 0.005;
  return p;
}

bool starts_at_rest(const RobotModelParams& model) {
  return model.kind == RobotModelKind::realistic;
}

double speed_change_limit(const Robot& robot, const RobotModelParams& p, double curvature,
                          double linear_limit) {
  double limit = linear_limit > 0.0 ? linear_limit : INFINITY;
  const double k = std::abs(curvature);
  if (p.kind == RobotModelKind::realistic && p.wheel_acceleration_limit > 0.0)
    limit = std::min(limit, p.wheel_acceleration_limit / (1.0 + k * robot.track_width / 2.0));
  if (k > 0.0) limit = std::min(limit, robot.rotational_acceleration / k);
  return limit;
}

double braking_limit(const Robot& robot, const RobotModelParams& p, double curvature) {
  double limit = p.max_deceleration > 0.0 ? p.max_deceleration : INFINITY;
  if (p.kind == RobotModelKind::realistic && p.wheel_acceleration_limit > 0.0)
    limit =
        std::min(limit, p.wheel_acceleration_limit / (1.0 + std::abs(curvature) * robot.track_width / 2.0));
  return limit;
}

DifferentialDriveSimulator::DifferentialDriveSimulator(const Robot& robot, RobotModelParams params)
    : robot_((validate(robot), robot)), params_((validate(params), params)), rng_(params.noise_seed) {}

void DifferentialDriveSimulator::reset(const MotionState& state, double speed) {
  validate(state, "state");
  detail::require_in("speed", speed, -kMaxSpeed, kMaxSpeed, "m/s");
  state_ = RobotState{};
  state_.pose = state.pose;
  state_.speed = state_.reference_speed = speed;
  state_.yaw_rate = state.yaw_rate;
  state_.reference_yaw_rate = state.yaw_rate;
  state_.left_wheel = speed - state.yaw_rate * robot_.track_width / 2.0;
  state_.right_wheel = speed + state.yaw_rate * robot_.track_width / 2.0;
  active_ = {speed, state.yaw_rate};
  cruising_ = speed != 0.0;
  pending_.clear();
  left_noise_ = right_noise_ = 0.0;
  integration_steps_ = 0;
}

void DifferentialDriveSimulator::reset_at_rest(const Pose& pose) {
  reset(MotionState{pose, 0.0}, 0.0);
}

void DifferentialDriveSimulator::reset(const RobotState& state, const VelocityCommand& active) {
  detail::require_non_negative("state.time", state.time);
  validate(MotionState{state.pose, state.yaw_rate}, "state");
  detail::require_in("state.speed", state.speed, -kMaxSpeed, kMaxSpeed, "m/s");
  detail::require_in("state.reference_speed", state.reference_speed, -kMaxSpeed, kMaxSpeed, "m/s");
  detail::require_in("state.reference_yaw_rate", state.reference_yaw_rate, -kMaxYawRate, kMaxYawRate,
                     "rad/s");
  // A wheel of the widest robot at the highest speed and yaw rate.
  const double max_wheel = kMaxSpeed + kMaxYawRate * kMaxTrackWidth / 2.0;
  detail::require_in("state.left_wheel", state.left_wheel, -max_wheel, max_wheel, "m/s");
  detail::require_in("state.right_wheel", state.right_wheel, -max_wheel, max_wheel, "m/s");
  detail::require_in("active.speed", active.speed, -kMaxSpeed, kMaxSpeed, "m/s");
  detail::require_in("active.yaw_rate", active.yaw_rate, -kMaxYawRate, kMaxYawRate, "rad/s");
  state_ = state;
  active_ = active;
  cruising_ = active.speed != 0.0 && state.reference_speed == active.speed;
  pending_.clear();
  left_noise_ = right_noise_ = 0.0;
  integration_steps_ = 0;
}

void DifferentialDriveSimulator::command(const VelocityCommand& command) {
  detail::require_in("command.speed", command.speed, -kMaxSpeed, kMaxSpeed, "m/s");
  detail::require_in("command.yaw_rate", command.yaw_rate, -kMaxYawRate, kMaxYawRate, "rad/s");
  if (params_.kind == RobotModelKind::realistic && params_.wheel_speed_noise > 0.0) {
    std::normal_distribution<double> noise(0.0, params_.wheel_speed_noise);
    left_noise_ = noise(rng_);
    right_noise_ = noise(rng_);
  }
  const double latency = params_.kind == RobotModelKind::realistic ? params_.command_latency : 0.0;
  pending_.emplace_back(state_.time + latency, command);
  apply_due_commands();
}

void DifferentialDriveSimulator::apply_due_commands() {
  while (!pending_.empty() && pending_.front().first <= state_.time + 1e-12) {
    active_ = pending_.front().second;
    if (active_.speed == 0.0) {
      cruising_ = false;
      // Nothing limits the braking (the thesis model at its defaults): the robot stops at once, along its
      // curvature, so without turning.
      if (state_.reference_speed != 0.0 && std::isinf(braking_limit(robot_, params_, 0.0))) {
        state_.speed = state_.reference_speed = 0.0;
        state_.yaw_rate = state_.reference_yaw_rate = 0.0;
        state_.left_wheel = state_.right_wheel = 0.0;
      }
    }
    pending_.pop_front();
  }
}

void DifferentialDriveSimulator::advance(double duration) {
  detail::require_in("duration", duration, 0.0, kMaxAdvance, "s");
  double remaining = duration;
  // Split where a delayed command takes effect.
  while (remaining > 0.0) {
    apply_due_commands();
    double piece = remaining;
    if (!pending_.empty()) piece = std::min(piece, pending_.front().first - state_.time);
    piece = std::max(piece, 0.0);
    if (params_.kind == RobotModelKind::thesis)
      advance_thesis(piece);
    else
      advance_realistic(piece);
    remaining -= piece;
    if (piece == 0.0 && pending_.empty()) break;
  }
  apply_due_commands();
}

bool DifferentialDriveSimulator::holds_speed() const {
  return params_.kind == RobotModelKind::thesis && (cruising_ || state_.reference_speed == active_.speed);
}

void DifferentialDriveSimulator::step_reference(double h) {
  const double v = state_.reference_speed, w = state_.reference_yaw_rate;
  const double command_speed = active_.speed, alpha = robot_.rotational_acceleration;
  double speed = command_speed, target_yaw_rate = active_.yaw_rate;
  auto toward = [](double from, double to, double most) { return from + std::clamp(to - from, -most, most); };
  if (params_.kind == RobotModelKind::thesis && cruising_) {
    // Between moving commands the thesis model's speed follows at once (spec §8).
  } else if (command_speed == 0.0) {
    if (v != 0.0) {
      // A stop: both wheels brake along the current curvature, within their limits. The yaw rate falls with
      // the speed, κ times it: braking both wheels in that ratio is not the steering transient that α
      // limits, and holding the yaw rate to α would either spin the chair or stretch its braking distance to
      // v ω / 2α (5.6 m from 1.12 m/s at 1 rad/s and α = 0.1).
      const double curvature = w / v;
      speed = toward(v, 0.0, braking_limit(robot_, params_, curvature) * h);
      state_.reference_speed = speed;
      state_.reference_yaw_rate = curvature * speed;
      return;
    }  // at rest, the yaw rate slews toward the command's: a turn in place
  } else {
    // Toward a moving command along its curvature.
    const double curvature = active_.yaw_rate / command_speed;
    const bool faster = std::abs(command_speed) > std::abs(v) && v * command_speed >= 0.0;
    const double limit = faster ? params_.max_acceleration : params_.max_deceleration;
    speed = toward(v, command_speed, speed_change_limit(robot_, params_, curvature, limit) * h);
    target_yaw_rate = curvature * speed;
    if (params_.kind == RobotModelKind::thesis && speed == command_speed) cruising_ = true;
  }
  state_.reference_speed = speed;
  state_.reference_yaw_rate = toward(w, target_yaw_rate, alpha * h);
}

void DifferentialDriveSimulator::advance_thesis(double duration) {
  if (duration <= 0.0) return;
  if (!holds_speed()) {
    // A start or a stop: in steps until the speed holds, then in closed form.
    constexpr double kStep = 1e-3;  // [s]
    while (duration > 0.0 && !holds_speed()) {
      const double h = std::min(kStep, duration);
      const double v0 = state_.reference_speed, w0 = state_.reference_yaw_rate;
      step_reference(h);
      const double v1 = state_.reference_speed, w1 = state_.reference_yaw_rate;
      ++integration_steps_;
      const double theta_mid = state_.pose.theta + h * (3.0 * w0 + w1) / 8.0;
      const double v_mid = 0.5 * (v0 + v1);
      state_.pose.x += h * v_mid * std::cos(theta_mid);
      state_.pose.y += h * v_mid * std::sin(theta_mid);
      state_.pose.theta = wrap_angle(state_.pose.theta + 0.5 * h * (w0 + w1));
      state_.time += h;
      state_.speed = v1;
      state_.yaw_rate = w1;
      state_.left_wheel = v1 - w1 * robot_.track_width / 2.0;
      state_.right_wheel = v1 + w1 * robot_.track_width / 2.0;
      duration -= h;
    }
    if (duration <= 0.0) return;
  }
  cruising_ = cruising_ || active_.speed != 0.0;
  const double v = active_.speed;
  const double alpha = robot_.rotational_acceleration;
  const double w0 = state_.yaw_rate, target = active_.yaw_rate;
  const double ramp_time = std::min(duration, std::abs(target - w0) / alpha);
  const double slope = target > w0 ? alpha : -alpha;
  const double w_ramp_end = ramp_time < std::abs(target - w0) / alpha ? w0 + slope * ramp_time : target;
  // Below this speed the robot moves less than 1e-99 m in the at most kMaxAdvance seconds of an advance, far
  // below the round-off of any position, while the curvature and its rate, ω / v and α / v², would overflow.
  constexpr double kStill = 1e-100;  // [m/s]
  if (std::abs(v) >= kStill) {
    // In arc length: κ = ω / v, dκ/ds = (dω/dt) / v^2; a reverse speed runs the same curve backwards.
    const double length_ramp = std::abs(v) * ramp_time;
    Pose pose = state_.pose;
    const double direction = v > 0.0 ? 1.0 : -1.0;
    auto move = [&](double curvature, double curvature_rate, double length) {
      ++integration_steps_;
      if (direction > 0.0) {
        pose = tentacles::advance(pose, curvature, curvature_rate, length);
      } else {
        // Driving backwards: the same motion as driving forwards with the heading turned around.
        Pose flipped{pose.x, pose.y, pose.theta + kPi};
        flipped = tentacles::advance(flipped, -curvature, -curvature_rate, length);
        pose = {flipped.x, flipped.y, wrap_angle(flipped.theta - kPi)};
      }
    };
    if (length_ramp > 0.0) move(w0 / v, slope / (v * v), length_ramp);
    const double rest = duration - ramp_time;
    if (rest > 0.0) move(w_ramp_end / v, 0.0, std::abs(v) * rest);
    state_.pose = pose;
  } else {
    ++integration_steps_;
    const double turned =
        w0 * ramp_time + 0.5 * slope * ramp_time * ramp_time + w_ramp_end * (duration - ramp_time);
    state_.pose.theta = wrap_angle(state_.pose.theta + turned);
  }
  state_.time += duration;
  state_.speed = state_.reference_speed = v;
  state_.yaw_rate = state_.reference_yaw_rate = w_ramp_end;
  state_.left_wheel = v - w_ramp_end * robot_.track_width / 2.0;
  state_.right_wheel = v + w_ramp_end * robot_.track_width / 2.0;
}

void DifferentialDriveSimulator::advance_realistic(double duration) {
  if (duration <= 0.0) return;
  constexpr double kStep = 1e-3;  // [s]
  const double half_track = robot_.track_width / 2.0;
  const auto steps = std::max<long>(1, static_cast<long>(std::ceil(duration / kStep - 1e-9)));
  const double h = duration / static_cast<double>(steps);
  integration_steps_ += steps;
  for (long n = 0; n < steps; ++n) {
    // The rate-limited reference speed and slew-limited yaw rate, exact over the step.
    const double v_ref0 = state_.reference_speed, w_ref0 = state_.reference_yaw_rate;
    step_reference(h);
    const double v_ref1 = state_.reference_speed, w_ref1 = state_.reference_yaw_rate;
    // Wheel targets, then the motor lag and the acceleration limit.
    auto wheel_step = [&](double current, double target0, double target1) {
      const double target = 0.5 * (target0 + target1);
      double next = params_.motor_time_constant > 0.0
                        ? target + (current - target) * std::exp(-h / params_.motor_time_constant)
                        : target1;
      if (params_.wheel_acceleration_limit > 0.0)
        next = std::clamp(next, current - params_.wheel_acceleration_limit * h,
                          current + params_.wheel_acceleration_limit * h);
      return next;
    };
    const double left0 = state_.left_wheel, right0 = state_.right_wheel;
    const double left1 = wheel_step(left0, v_ref0 - w_ref0 * half_track, v_ref1 - w_ref1 * half_track);
    const double right1 = wheel_step(right0, v_ref0 + w_ref0 * half_track, v_ref1 + w_ref1 * half_track);
    // The ground speeds carry the noise; the pose integrates them (trapezoidal heading, midpoint position).
    const double vl0 = left0 + left_noise_, vr0 = right0 + right_noise_;
    const double vl1 = left1 + left_noise_, vr1 = right1 + right_noise_;
    const double v0 = 0.5 * (vl0 + vr0), v1 = 0.5 * (vl1 + vr1);
    const double w0 = (vr0 - vl0) / robot_.track_width, w1 = (vr1 - vl1) / robot_.track_width;
    const double theta_mid = state_.pose.theta + 0.25 * h * (3.0 * w0 + w1) / 2.0;
    const double v_mid = 0.5 * (v0 + v1);
    state_.pose.x += h * v_mid * std::cos(theta_mid);
    state_.pose.y += h * v_mid * std::sin(theta_mid);
    state_.pose.theta = wrap_angle(state_.pose.theta + 0.5 * h * (w0 + w1));
    state_.left_wheel = left1;
    state_.right_wheel = right1;
    state_.speed = v1;
    state_.yaw_rate = w1;
    state_.time += h;
  }
}

}  // namespace tentacles
