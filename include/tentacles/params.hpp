#pragma once

#include <string>

#include "tentacles/angles.hpp"

namespace tentacles {

/// The tentacle pattern's constants (spec §2-§3). The defaults are von Hundelshausen's (2008), as the thesis
/// uses them: a car-sized pattern up to 10 m/s. A robot profile scales speeds and lengths through the two
/// scale factors, so the defaults reproduce the spec's numbers exactly. α, the rotational acceleration of the
/// transient, is the robot's (Robot::rotational_acceleration), not the pattern's.
struct PatternParams {
  double start_speed = 0.25;             // v_s, speed of set 0 [m/s], in (0, 50]
  double end_speed = 10.0;               // v_e, speed of the last set [m/s], in [start_speed, 50]
  int speed_set_count = 16;              // number of speed sets, in 1..100
  int tentacles_per_set = 81;            // odd, in 1..201: one straight tentacle in the middle
  double speed_exponent = 1.2;           // exponent of q in v_k and l_k [-], in (0, 10]
  double radius_growth = 1.15;           // ρ: ratio of consecutive radii [-], in [1, 10]
  double sweep_angle = 1.2 * kPi / 2.0;  // Δφ = 1.2 π/2 [rad], in (0, 2π]
  double seed_radius_exponent = 0.9;     // exponent of q in R_k [-], in (0, 10]
  double base_length = 8.0;              // l of set 0 [m], in (0, 1000]
  double base_length_gain = 33.5;        // l_k = base_length + gain * q^1.2 [m], in [0, 1000]
  double length_spread = 20.0;  // straight tentacle is this much longer than the tightest [m], in [0, 1000]
  double speed_scale = 1.0;     // robot profile: multiplies v_s and v_e [-], in (0, 100]; the sets' speeds
                                // then lie in [0.01, 50] m/s
  double length_scale = 1.0;    // robot profile: multiplies every length and radius [-], in (0, 100]; the
                                // longest tentacle, (base_length + gain + spread) x scale, at most 1000 m
};

/// Throws InvalidArgument naming the first bad field and its value.
void validate(const PatternParams& params);

/// Checks a speed set index against the parameters; throws InvalidArgument naming the value.
void validate_speed_set(const PatternParams& params, int speed_set);

/// Checks a tentacle index against the parameters; throws InvalidArgument naming the value.
void validate_tentacle_index(const PatternParams& params, int index);

/// Checks a zoom-in rate β ∈ [0.01, 1]; throws InvalidArgument naming the value.
void validate_zoom(double zoom);

}  // namespace tentacles
