#pragma once

#include <string>

namespace tentacles {

/// The tentacle pattern's constants (spec §2-§3). The defaults are von Hundelshausen's (2008), as the thesis
/// uses them: a car-sized pattern up to 10 m/s. A robot profile scales speeds and lengths through the two
/// scale factors, so the defaults reproduce the spec's numbers exactly.
struct PatternParams {
  double start_speed = 0.25;                                // v_s, speed of set 0 [m/s]
  double end_speed = 10.0;                                  // v_e, speed of the last set [m/s]
  int speed_set_count = 16;                                 // number of speed sets
  int tentacles_per_set = 81;                               // odd: one straight tentacle in the middle
  double speed_exponent = 1.2;                              // exponent of q in v_k and l_k [-]
  double radius_growth = 1.15;                              // ρ: ratio of consecutive radii [-]
  double sweep_angle = 1.2 * 3.14159265358979323846 / 2.0;  // Δφ = 1.2 π/2 [rad]
  double seed_radius_exponent = 0.9;                        // exponent of q in R_k [-]
  double base_length = 8.0;                                 // l of set 0 [m]
  double base_length_gain = 33.5;                           // l_k = base_length + gain * q^1.2 [m]
  double length_spread = 20.0;           // straight tentacle is this much longer than the tightest [m]
  double rotational_acceleration = 0.2;  // α, yaw acceleration of the transient [rad/s^2]
  double speed_scale = 1.0;              // robot profile: multiplies v_s and v_e [-]
  double length_scale = 1.0;             // robot profile: multiplies every length and radius [-]
};

/// Throws InvalidArgument naming the first bad field and its value.
void validate(const PatternParams& params);

/// Checks a speed set index against the parameters; throws InvalidArgument naming the value.
void validate_speed_set(const PatternParams& params, int speed_set);

/// Checks a tentacle index against the parameters; throws InvalidArgument naming the value.
void validate_tentacle_index(const PatternParams& params, int index);

/// Checks a zoom-in rate β ∈ (0, 1]; throws InvalidArgument naming the value.
void validate_zoom(double zoom);

}  // namespace tentacles
