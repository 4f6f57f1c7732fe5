#include "tentacles/params.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "check.hpp"

namespace tentacles {

using detail::fail;
using detail::format_number;
using detail::require_above;
using detail::require_count;
using detail::require_in;

void validate(const PatternParams& p) {
  require_above("start_speed", p.start_speed, 0.0, kMaxSpeed, "m/s");
  require_above("end_speed", p.end_speed, 0.0, kMaxSpeed, "m/s");
  if (p.end_speed < p.start_speed) fail("end_speed", p.end_speed, ">= start_speed");
  require_count("speed_set_count", p.speed_set_count, 1, kMaxSpeedSets);
  if (p.tentacles_per_set < 1 || p.tentacles_per_set > kMaxTentaclesPerSet || p.tentacles_per_set % 2 == 0)
    fail("tentacles_per_set", p.tentacles_per_set, "odd and in 1.." + std::to_string(kMaxTentaclesPerSet));
  require_above("speed_exponent", p.speed_exponent, 0.0, kMaxExponent);
  require_in("radius_growth", p.radius_growth, 1.0, kMaxRadiusGrowth);
  require_above("sweep_angle", p.sweep_angle, 0.0, 2.0 * std::numbers::pi, "rad");
  require_above("seed_radius_exponent", p.seed_radius_exponent, 0.0, kMaxExponent);
  require_above("base_length", p.base_length, 0.0, kMaxTentacleLength, "m");
  require_in("base_length_gain", p.base_length_gain, 0.0, kMaxTentacleLength, "m");
  require_in("length_spread", p.length_spread, 0.0, kMaxTentacleLength, "m");
  require_above("speed_scale", p.speed_scale, 0.0, kMaxScale);
  require_above("length_scale", p.length_scale, 0.0, kMaxScale);
  // What the scales make of them: every set's speed, and the longest tentacle (the last set's straight one).
  const double slowest = p.speed_scale * p.start_speed, fastest = p.speed_scale * p.end_speed;
  if (!(slowest >= kMinSpeed && fastest <= kMaxSpeed))
    fail("speed_scale", p.speed_scale,
         "such that the speed sets' speeds, " + format_number(slowest) + " to " + format_number(fastest) +
             " m/s here, lie in " + detail::interval(kMinSpeed, kMaxSpeed, "m/s"));
  const double longest = p.length_scale * (p.base_length + p.base_length_gain + p.length_spread);
  if (!(longest <= kMaxTentacleLength))
    fail("length_scale", p.length_scale,
         "such that the longest tentacle, " + format_number(longest) + " m here, is at most " +
             format_number(kMaxTentacleLength) + " m");
}

void validate_speed_set(const PatternParams& params, int speed_set) {
  if (speed_set < 0 || speed_set >= params.speed_set_count)
    fail("speed_set", speed_set, "in 0.." + std::to_string(params.speed_set_count - 1));
}

void validate_tentacle_index(const PatternParams& params, int index) {
  if (index < 0 || index >= params.tentacles_per_set)
    fail("tentacle index", index, "in 0.." + std::to_string(params.tentacles_per_set - 1));
}

void validate_zoom(double zoom) {
  detail::require_in("zoom", zoom, kMinZoom, 1.0);
}

}  // namespace tentacles
