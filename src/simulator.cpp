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
  detail::require_in("track_width", p.track_width, kMinTrackWidth, kMaxTrackWidth, "m");
  detail::require_in("rotational_acceleration", p.rotational_acceleration, kMinRotationalAcceleration,
                     kMaxRotationalAcceleration, "rad/s^2");
  detail::require_in("command_latency", p.command_latency, 0.0, kMaxDelay, "s");
  detail::require_in("motor_time_constant", p.motor_time_constant, 0.0, kMaxDelay, "s");
  detail::require_in("wheel_acceleration_limit", p.wheel_acceleration_limit, 0.0, kMaxWheelAcceleration,
                     "m/s^2");
  detail::require_in("wheel_speed_noise", p.wheel_speed_noise, 0.0, kMaxWheelSpeedNoise, "m/s");
}

RobotModelParams documented_realistic_model(double track_width) {
  RobotModelParams p;
  p.kind = RobotModelKind::realistic;
  p.track_width = track_width;
  p.command_latency = 0.05;
  p.motor_time_constant = 0.1;
  p.wheel_acceleration_limit = 1.0;
  p.wheel_speed_noise = 0.005;
  return p;
}

DifferentialDriveSimulator::DifferentialDriveSimulator(RobotModelParams params)
    : params_((validate(params), params)), rng_(params.seed) {}

void DifferentialDriveSimulator::reset(const MotionState& state, double speed) {
  validate(state, "state");
  detail::require_in("speed", speed, -kMaxSpeed, kMaxSpeed, "m/s");
  state_ = RobotState{};
  state_.pose = state.pose;
  state_.speed = speed;
  state_.yaw_rate = state.yaw_rate;
  state_.reference_yaw_rate = state.yaw_rate;
  state_.left_wheel = speed - state.yaw_rate * params_.track_width / 2.0;
  state_.right_wheel = speed + state.yaw_rate * params_.track_width / 2.0;
  active_ = {speed, state.yaw_rate};
  pending_.clear();
  left_noise_ = right_noise_ = 0.0;
  integration_steps_ = 0;
}

void DifferentialDriveSimulator::reset(const RobotState& state, const VelocityCommand& active) {
  detail::require_non_negative("state.time", state.time);
  validate(MotionState{state.pose, state.yaw_rate}, "state");
  detail::require_in("state.speed", state.speed, -kMaxSpeed, kMaxSpeed, "m/s");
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

void DifferentialDriveSimulator::advance_thesis(double duration) {
  if (duration <= 0.0) return;
  const double v = active_.speed;
  const double alpha = params_.rotational_acceleration;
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
        Pose flipped{pose.x, pose.y, pose.theta + 3.14159265358979323846};
        flipped = tentacles::advance(flipped, -curvature, -curvature_rate, length);
        pose = {flipped.x, flipped.y, detail::wrap_angle(flipped.theta - 3.14159265358979323846)};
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
    state_.pose.theta = detail::wrap_angle(state_.pose.theta + turned);
  }
  state_.time += duration;
  state_.speed = v;
  state_.yaw_rate = state_.reference_yaw_rate = w_ramp_end;
  state_.left_wheel = v - w_ramp_end * params_.track_width / 2.0;
  state_.right_wheel = v + w_ramp_end * params_.track_width / 2.0;
}

void DifferentialDriveSimulator::advance_realistic(double duration) {
  if (duration <= 0.0) return;
  constexpr double kStep = 1e-3;  // [s]
  const double half_track = params_.track_width / 2.0;
  const double alpha = params_.rotational_acceleration;
  const auto steps = std::max<long>(1, static_cast<long>(std::ceil(duration / kStep - 1e-9)));
  const double h = duration / static_cast<double>(steps);
  integration_steps_ += steps;
  for (long n = 0; n < steps; ++n) {
    // The slew-limited reference yaw rate, exact over the step.
    const double w_ref0 = state_.reference_yaw_rate;
    const double change = std::clamp(active_.yaw_rate - w_ref0, -alpha * h, alpha * h);
    const double w_ref1 = w_ref0 + change;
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
    const double left1 =
        wheel_step(left0, active_.speed - w_ref0 * half_track, active_.speed - w_ref1 * half_track);
    const double right1 =
        wheel_step(right0, active_.speed + w_ref0 * half_track, active_.speed + w_ref1 * half_track);
    // The ground speeds carry the noise; the pose integrates them (trapezoidal heading, midpoint position).
    const double vl0 = left0 + left_noise_, vr0 = right0 + right_noise_;
    const double vl1 = left1 + left_noise_, vr1 = right1 + right_noise_;
    const double v0 = 0.5 * (vl0 + vr0), v1 = 0.5 * (vl1 + vr1);
    const double w0 = (vr0 - vl0) / params_.track_width, w1 = (vr1 - vl1) / params_.track_width;
    const double theta_mid = state_.pose.theta + 0.25 * h * (3.0 * w0 + w1) / 2.0;
    const double v_mid = 0.5 * (v0 + v1);
    state_.pose.x += h * v_mid * std::cos(theta_mid);
    state_.pose.y += h * v_mid * std::sin(theta_mid);
    state_.pose.theta = detail::wrap_angle(state_.pose.theta + 0.5 * h * (w0 + w1));
    state_.left_wheel = left1;
    state_.right_wheel = right1;
    state_.reference_yaw_rate = w_ref1;
    state_.speed = v1;
    state_.yaw_rate = w1;
    state_.time += h;
  }
}

}  // namespace tentacles
