#include "tentacles/speed_set.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "check.hpp"

namespace tentacles {

SpeedSet::SpeedSet(const PatternParams& p, int index) : index_(index), count_(p.tentacles_per_set) {
  validate(p);
  validate_speed_set(p, index);
  q_ = p.speed_set_count > 1 ? static_cast<double>(index) / (p.speed_set_count - 1) : 0.0;
  const double q_speed = std::pow(q_, p.speed_exponent);
  speed_ = p.speed_scale * (p.start_speed + q_speed * (p.end_speed - p.start_speed));
  base_length_ = p.length_scale * (p.base_length + p.base_length_gain * q_speed);
  const double bend = p.sweep_angle * (1.0 - std::pow(q_, p.seed_radius_exponent));
  // At q = 1 the bend vanishes: every tentacle is straight. Keep the inverse, which stays finite.
  inverse_seed_radius_ = bend > 0.0 ? bend / base_length_ : 0.0;
  seed_radius_ = bend > 0.0 ? base_length_ / bend : std::numeric_limits<double>::infinity();
  radius_growth_ = p.radius_growth;
  length_spread_ = p.length_scale * p.length_spread;
  // Its tightest tentacle turns within the model's yaw rate.
  const double tightest = count_ > 1 ? speed_ * inverse_seed_radius_ : 0.0;
  if (!(tightest <= kMaxYawRate))
    detail::fail("speed set " + std::to_string(index) + " tightest yaw rate", tightest,
                 "at most " + detail::format_number(kMaxYawRate) +
                     " rad/s: a smaller sweep_angle or speed_scale, or a larger base_length or length_scale");
}

void SpeedSet::check_index(int j) const {
  PatternParams shape;
  shape.tentacles_per_set = count_;
  validate_tentacle_index(shape, j);
}

double SpeedSet::curvature(int j) const {
  check_index(j);
  const int middle = straight_index();
  if (j == middle) return 0.0;
  const int steps = j < middle ? j : count_ - 1 - j;
  const double magnitude = inverse_seed_radius_ / std::pow(radius_growth_, steps);
  return j < middle ? magnitude : -magnitude;
}

double SpeedSet::radius(int j) const {
  const double kappa = curvature(j);
  return kappa == 0.0 ? std::numeric_limits<double>::infinity() : 1.0 / kappa;
}

double SpeedSet::length(int j) const {
  check_index(j);
  const int middle = straight_index();
  if (middle == 0) return base_length_ + length_spread_;
  const int i = j <= middle ? j : count_ - 1 - j;
  return base_length_ + length_spread_ * std::sqrt(static_cast<double>(i) / middle);
}

}  // namespace tentacles
