#pragma once

#include <vector>

#include "tentacles/params.hpp"
#include "tentacles/speed_set.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles {

/// The steady spec of tentacle j in a speed set under zoom β in [0.01, 1] (spec §3, §5): radius β r_j, length
/// β l_k^j, for a robot of rotational acceleration α (Robot::rotational_acceleration) [rad/s^2].
TentacleSpec tentacle_spec(const SpeedSet& set, int index, double rotational_acceleration, double zoom = 1.0);

/// All tentacles of one speed set from one state, indexed 0..n-1 (spec §3-§5), for a robot of rotational
/// acceleration α (Robot::rotational_acceleration) [rad/s^2].
std::vector<Tentacle> make_pattern(const PatternParams& params, double rotational_acceleration, Method method,
                                   const MotionState& start, int speed_set, double zoom = 1.0);

/// The zoom-in rate β = σ + (1 − σ) d_g / d_total, clamped to [σ, 1] (spec §5), for σ in [0.01, 1], a finite
/// d_g >= 0 and a finite d_total; d_total ≤ 0 gives 1.
double zoom_in_rate(double distance_to_goal, double total_distance, double sigma = 0.4);

}  // namespace tentacles
