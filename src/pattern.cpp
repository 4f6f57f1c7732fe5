#include "tentacles/pattern.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"

namespace tentacles {

TentacleSpec tentacle_spec(const SpeedSet& set, int index, double rotational_acceleration, double zoom) {
  validate_zoom(zoom);
  TentacleSpec spec;
  spec.index = index;
  spec.speed = set.speed();
  spec.curvature = set.curvature(index) / zoom;
  spec.length = set.length(index) * zoom;
  spec.rotational_acceleration = rotational_acceleration;
  return spec;
}

std::vector<Tentacle> make_pattern(const PatternParams& params, double rotational_acceleration, Method method,
                                   const MotionState& start, int speed_set, double zoom) {
  const SpeedSet set(params, speed_set);
  validate_zoom(zoom);
  std::vector<Tentacle> pattern;
  pattern.reserve(set.tentacle_count());
  for (int j = 0; j < set.tentacle_count(); ++j)
    pattern.emplace_back(method, start, tentacle_spec(set, j, rotational_acceleration, zoom));
  return pattern;
}

double zoom_in_rate(double distance_to_goal, double total_distance, double sigma) {
  detail::require_in("sigma", sigma, kMinZoom, 1.0);
  detail::require_non_negative("distance_to_goal", distance_to_goal);
  detail::require_finite("total_distance", total_distance);
  if (!(total_distance > 0.0)) return 1.0;
  return std::clamp(sigma + (1.0 - sigma) * distance_to_goal / total_distance, sigma, 1.0);
}

}  // namespace tentacles
