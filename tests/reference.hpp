#pragma once

// Independent references for the geometry tests: the spec's equations integrated in time with RK4, and
// circles in closed form. Nothing here calls the library's integrator.

#include <algorithm>
#include <cmath>

#include "tentacles/state.hpp"

namespace tentacles::test {

struct ReferenceCase {
  Pose start;
  double speed;            // v [m/s]
  double yaw_rate0;        // ω0 [rad/s]
  double yaw_rate_target;  // ω_j [rad/s]
  double alpha;            // α [rad/s^2]; <= 0 means the yaw rate jumps (classic)
  double duration;         // L / v [s]
};

inline Pose rk4_segment(Pose p, double v, double omega_start, double omega_slope, double duration,
                        int steps) {
  const double dt = duration / steps;
  auto omega = [&](double t) { return omega_start + omega_slope * t; };
  for (int n = 0; n < steps; ++n) {
    const double t = n * dt;
    const double k1x = v * std::cos(p.theta), k1y = v * std::sin(p.theta), k1t = omega(t);
    const double th2 = p.theta + 0.5 * dt * k1t;
    const double k2x = v * std::cos(th2), k2y = v * std::sin(th2), k2t = omega(t + 0.5 * dt);
    const double th3 = p.theta + 0.5 * dt * k2t;
    const double k3x = v * std::cos(th3), k3y = v * std::sin(th3), k3t = omega(t + 0.5 * dt);
    const double th4 = p.theta + dt * k3t;
    const double k4x = v * std::cos(th4), k4y = v * std::sin(th4), k4t = omega(t + dt);
    p.x += dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    p.y += dt / 6.0 * (k1y + 2 * k2y + 2 * k3y + k4y);
    p.theta += dt / 6.0 * (k1t + 2 * k2t + 2 * k3t + k4t);
  }
  return p;
}

/// The end pose of the spec §4 curve, integrated with `steps_per_second` RK4 steps per second of driving. The
/// integration is split where the yaw rate stops ramping, so each piece has a smooth right-hand side.
inline Pose integrate_reference(const ReferenceCase& c, double steps_per_second) {
  const double diff = c.yaw_rate_target - c.yaw_rate0;
  const double ramp = c.alpha > 0.0 ? std::abs(diff) / c.alpha : 0.0;
  const double transient = std::min(ramp, c.duration);
  const double slope = diff > 0 ? c.alpha : -c.alpha;
  Pose p = c.start;
  if (transient > 0.0)
    p = rk4_segment(p, c.speed, c.yaw_rate0, slope, transient,
                    std::max(1, int(transient * steps_per_second)));
  const double rest = c.duration - transient;
  if (rest > 0.0) {
    const double omega = transient < ramp ? c.yaw_rate0 + slope * transient : c.yaw_rate_target;
    p = rk4_segment(p, c.speed, omega, 0.0, rest, std::max(1, int(rest * steps_per_second)));
  }
  return p;
}

/// The pose after `duration` seconds at speed v with the yaw rate ramping linearly from ω0 at `slope`
/// [rad/s^2]: the heading in closed form, the position by composite Boole's rule (sixth order) on `intervals`
/// equal steps in time (a multiple of 4). Another rule in another variable than the library's.
inline Pose integrate_in_time(const Pose& start, double v, double yaw_rate0, double slope, double duration,
                              long intervals) {
  auto heading = [&](double t) { return start.theta + t * (yaw_rate0 + 0.5 * slope * t); };
  const double h = duration / static_cast<double>(intervals);
  double sum_x = 0.0, sum_y = 0.0;
  for (long i = 0; i <= intervals; ++i) {
    // Boole's weights 7, 32, 12, 32, 14, ..., 32, 7 (times 2h / 45).
    const long phase = i % 4;
    double w = phase == 0 ? 14.0 : phase == 2 ? 12.0 : 32.0;
    if (i == 0 || i == intervals) w = 7.0;
    const double theta = heading(static_cast<double>(i) * h);
    sum_x += w * std::cos(theta);
    sum_y += w * std::sin(theta);
  }
  return {start.x + v * 2.0 * h / 45.0 * sum_x, start.y + v * 2.0 * h / 45.0 * sum_y, heading(duration)};
}

/// A circle of curvature κ from `start`, `length` metres, in closed form about its centre.
inline Pose circle_end(const Pose& start, double curvature, double length) {
  if (curvature == 0.0)
    return {start.x + length * std::cos(start.theta), start.y + length * std::sin(start.theta), start.theta};
  const double r = 1.0 / curvature;
  const double cx = start.x - r * std::sin(start.theta), cy = start.y + r * std::cos(start.theta);
  const double theta = start.theta + curvature * length;
  return {cx + r * std::sin(theta), cy - r * std::cos(theta), theta};
}

inline double angle_difference(double a, double b) {
  return std::remainder(a - b, 2.0 * 3.14159265358979323846);
}

}  // namespace tentacles::test
