#pragma once

#include "tentacles/params.hpp"

namespace tentacles {

/// One speed set k of the pattern (spec §2-§3), with its derived constants. Curvatures are signed (κ > 0
/// turns left); straight tentacles have curvature 0 rather than an infinite radius, so nothing downstream
/// sees infinity.
class SpeedSet {
 public:
  /// Validates the parameters and k, and that the set's tightest tentacle turns at most at kMaxYawRate (10
  /// rad/s) at zoom 1.
  SpeedSet(const PatternParams& params, int index);

  int index() const { return index_; }
  double q() const { return q_; }                      // k / (sets - 1) [-]
  double speed() const { return speed_; }              // v_k [m/s]
  double base_length() const { return base_length_; }  // l_k [m]
  /// Seed radius R_k [m]; +infinity for the last set, where every tentacle is straight.
  double seed_radius() const { return seed_radius_; }
  int tentacle_count() const { return count_; }
  int straight_index() const { return (count_ - 1) / 2; }

  /// Steady curvature 1/r_j of tentacle j at zoom 1 [1/m]; 0 when straight.
  double curvature(int j) const;
  /// Signed radius r_j [m]; +infinity when straight.
  double radius(int j) const;
  /// Length l_k^j at zoom 1 [m].
  double length(int j) const;
  /// Steady yaw rate ω_j = v_k / r_j at zoom 1 [rad/s].
  double yaw_rate(int j) const { return speed_ * curvature(j); }

 private:
  void check_index(int j) const;

  int index_;
  int count_;
  double q_;
  double speed_;
  double base_length_;
  double seed_radius_;
  double inverse_seed_radius_;
  double radius_growth_;
  double length_spread_;
};

}  // namespace tentacles
