#include "tentacles/params.hpp"

#include <string>

#include "check.hpp"

namespace tentacles {

using detail::fail;
using detail::require_non_negative;
using detail::require_positive;

void validate(const PatternParams& p) {
  require_positive("start_speed", p.start_speed);
  require_positive("end_speed", p.end_speed);
  if (p.end_speed < p.start_speed) fail("end_speed", p.end_speed, ">= start_speed");
  if (p.speed_set_count < 1) fail("speed_set_count", p.speed_set_count, ">= 1");
  if (p.tentacles_per_set < 1 || p.tentacles_per_set % 2 == 0)
    fail("tentacles_per_set", p.tentacles_per_set, "odd and >= 1");
  require_positive("speed_exponent", p.speed_exponent);
  if (!(p.radius_growth >= 1.0) || !std::isfinite(p.radius_growth))
    fail("radius_growth", p.radius_growth, ">= 1");
  require_positive("sweep_angle", p.sweep_angle);
  require_positive("seed_radius_exponent", p.seed_radius_exponent);
  require_positive("base_length", p.base_length);
  require_non_negative("base_length_gain", p.base_length_gain);
  require_non_negative("length_spread", p.length_spread);
  require_positive("rotational_acceleration", p.rotational_acceleration);
  require_positive("speed_scale", p.speed_scale);
  require_positive("length_scale", p.length_scale);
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
  if (!(zoom > 0.0 && zoom <= 1.0)) fail("zoom", zoom, "in (0, 1]");
}

}  // namespace tentacles
