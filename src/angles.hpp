#pragma once

#include <cmath>
#include <numbers>

namespace tentacles::detail {

/// Wraps an angle to (−π, π].
inline double wrap_angle(double angle) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  // What std::remainder returns for these, without its cost.
  if (angle > -std::numbers::pi && angle <= std::numbers::pi) return angle;
  double wrapped = std::remainder(angle, two_pi);
  if (wrapped <= -std::numbers::pi) wrapped += two_pi;
  return wrapped;
}

/// sin(u)/u, stable at u = 0.
inline double sinc(double u) {
  if (std::abs(u) < 1e-4) return 1.0 - u * u / 6.0;
  return std::sin(u) / u;
}

}  // namespace tentacles::detail
