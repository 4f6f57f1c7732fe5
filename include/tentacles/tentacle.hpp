#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "tentacles/state.hpp"

namespace tentacles {

/// How a tentacle is built from the robot's state (spec §3-§4).
enum class Method {
  modified,  // transient from the current yaw rate at constant rotational acceleration, then the steady arc
  classic,   // the steady arc from the start, as if the yaw rate could jump
};

std::string_view to_string(Method method);
/// Parses "modified" or "classic"; throws InvalidArgument naming the text otherwise.
Method parse_method(std::string_view text);

/// What a tentacle is asked to be, before it knows where it starts.
struct TentacleSpec {
  int index = -1;                        // j in its pattern, or -1 when it belongs to none
  double speed = 0.0;                    // v [m/s], > 0
  double curvature = 0.0;                // steady κ_j, zoom already applied [1/m]
  double length = 0.0;                   // L, zoom already applied [m], > 0
  double rotational_acceleration = 0.2;  // α [rad/s^2], > 0; unused by the classic method
};

/// One tentacle: a curve of piecewise-linear curvature in arc length. The modified kind is a clothoid (the
/// yaw rate ramps at α from ω0 to ω_j) followed by the circle of curvature κ_j; the classic kind is the
/// circle alone. The description is analytic, so any state along it is exact (to quadrature round-off), not
/// interpolated.
class Tentacle {
 public:
  /// Validates the spec and the start state (finite numbers, v > 0, L > 0, α > 0).
  Tentacle(Method method, const MotionState& start, const TentacleSpec& spec);

  Method method() const { return method_; }
  int index() const { return spec_.index; }
  double speed() const { return spec_.speed; }
  double curvature() const { return spec_.curvature; }
  /// Signed steady radius [m]; empty when straight.
  std::optional<double> radius() const;
  double length() const { return spec_.length; }
  double rotational_acceleration() const { return spec_.rotational_acceleration; }
  /// Steady yaw rate ω_j = v κ_j [rad/s].
  double yaw_rate() const { return spec_.speed * spec_.curvature; }
  /// L / v [s].
  double duration() const { return spec_.length / spec_.speed; }
  /// Time and arc length that this tentacle spends in the transient, at most its whole duration and length.
  /// Zero for the classic kind, and whenever ω0 = ω_j.
  double transient_time() const { return transient_length_ / spec_.speed; }
  double transient_length() const { return transient_length_; }
  /// True when the yaw rate has not reached ω_j by the end.
  bool ends_in_transient() const;

  const MotionState& start() const { return start_; }
  /// The state at arc length s ∈ [0, L]; throws InvalidArgument outside it.
  MotionState state_at(double arc_length) const;
  MotionState end() const { return end_; }
  /// The sample at arc length `to`, integrated onward from an earlier sample of this tentacle (cheaper than
  /// state_at for a short step inside the transient). Throws InvalidArgument unless from.arc_length <= to <=
  /// L.
  TentacleSample step(const TentacleSample& from, double to) const;
  /// Samples from s = 0 to L, every `spacing` metres, the last one exactly at L.
  std::vector<TentacleSample> sample(double spacing = 0.02) const;

  /// Curvature at arc length s [1/m].
  double curvature_at(double arc_length) const;

 private:
  Method method_;
  MotionState start_;
  TentacleSpec spec_;
  double start_curvature_;  // κ at s = 0 [1/m]
  double curvature_rate_;   // dκ/ds in the transient [1/m^2]
  double transient_length_;
  Pose transient_end_;  // pose at s = transient_length_
  MotionState end_;
};

/// Advances a pose along a curve whose curvature starts at `curvature` and changes at `curvature_rate` per
/// metre, for `length` metres. Exact for circles and lines; Gauss-Legendre quadrature, accurate to round-off,
/// for clothoids.
Pose advance(const Pose& pose, double curvature, double curvature_rate, double length);

}  // namespace tentacles
