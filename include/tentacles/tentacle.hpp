#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "tentacles/limits.hpp"
#include "tentacles/state.hpp"

namespace tentacles {

/// How a tentacle is built from the robot's state (spec §3-§4).
enum class Method {
  modified,  // transient from the current yaw rate at constant rotational acceleration, then the steady arc
  classic,   // the steady arc from the start, as if the yaw rate could jump
  dwa,       // beyond the thesis (issue 13): the dynamic window approach (dwa.hpp); its rollouts are the
             // steady arc of a sampled (v, ω), as classic tentacles are
};

std::string_view to_string(Method method);
/// Parses "modified", "classic" or "dwa"; throws InvalidArgument naming the text otherwise.
Method parse_method(std::string_view text);

/// Checks a state that a tentacle or a plan starts from: |x|, |y| <= kMaxCoordinate (1e7 m), a finite heading
/// (any, wrapped), |yaw rate| <= kMaxYawRate (10 rad/s). Throws InvalidArgument naming `name`.field.
void validate(const MotionState& state, std::string_view name = "start");

/// What a tentacle is asked to be, before it knows where it starts. tentacle_spec() fills it from a speed set
/// and the robot's α (Robot::rotational_acceleration, its one owner): the tentacle keeps its own copy so that
/// it is whole on its own.
struct TentacleSpec {
  int index = -1;                        // j in its pattern, or -1 when it belongs to none
  double speed = 0.0;                    // v [m/s], in [0.01, 50]
  double curvature = 0.0;                // steady κ_j, zoom already applied [1/m]; |v κ_j| <= 10 rad/s
  double length = 0.0;                   // L, zoom already applied [m], in (0, 1000]
  double rotational_acceleration = 0.2;  // α [rad/s^2], in [0.01, 100]; unused by the classic method
  // Issue 13 point 4 (a), beyond the thesis (its first item of future work): a speed transient, for the
  // modified method only. Off (the default): the tentacle is driven at `speed` from its start, as the
  // thesis's. On: it starts at start_speed and reaches `speed` (which may then be 0: a braking tentacle)
  // at constant acceleration or deceleration, while its yaw rate chases the curvature's, κ_j v(t), at
  // no more than α (see Tentacle).
  bool speed_transient = false;
  double start_speed = 0.0;          // v0 [m/s], in [0, 50]
  double linear_acceleration = 0.5;  // of a rising speed [m/s^2], in [0.01, 1000]
  double linear_deceleration = 1.0;  // of a falling speed [m/s^2], in [0.01, 1000]
};

/// How Tentacle::sample spaces its samples.
enum class SampleSpacing {
  exact,  // every `spacing` metres, and one at the end: for rows and pictures at a stated spacing
  even,   // equal pieces of at most `spacing`: for polylines whose chords should be alike
};

/// One tentacle: a curve of piecewise-linear curvature in arc length. The modified kind is a clothoid (the
/// yaw rate ramps at α from ω0 to ω_j) followed by the circle of curvature κ_j; the classic kind is the
/// circle alone. The description is analytic, so any state along it is exact (to quadrature round-off), not
/// interpolated. With a speed transient (issue 13 point 4 (a), below) the curvature ω(t) / v(t) is not
/// piecewise linear in arc length; the pose is still exact to quadrature round-off, integrated in time.
///
/// Cost: the model's range bounds the transient to |ω_j − ω0| / α <= 2 kMaxYawRate /
/// kMinRotationalAcceleration = 2000 s and its phase to (kMaxYawRate + √α) times that, 20,200 rad, so one
/// advance over it, the most that building a tentacle or any state_at() costs, takes at most 40,400
/// quadrature panels of 8 nodes, below kMaxQuadraturePanels (65,536); the thesis's pattern needs at most a
/// few dozen. step() between neighbouring samples costs a few panels; sample() returns at most
/// kMaxTentacleSamples (1e6) points.
class Tentacle {
 public:
  /// Validates the start state (see validate(MotionState)) and the spec (the ranges beside its fields).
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
  /// L / v [s]; with a speed transient, the time the profile takes over L.
  double duration() const { return speed_transient() ? time_at(spec_.length) : spec_.length / spec_.speed; }
  /// Time and arc length that this tentacle spends in the transient, at most its whole duration and length.
  /// Zero for the classic kind, and whenever ω0 = ω_j.
  double transient_time() const {
    return speed_transient() ? time_at(transient_length_) : transient_length_ / spec_.speed;
  }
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
  /// Samples from s = 0 up to `up_to` (in [0, L]), the last one exactly there. `exact`: every `spacing`
  /// metres, ceil(up_to / spacing) + 1 of them; `even`: ceil(up_to / spacing) pieces of equal length (at
  /// least one, so at least two samples), none longer than `spacing`. Throws InvalidArgument when there are
  /// more than kMaxTentacleSamples (1e6), naming the least spacing.
  std::vector<TentacleSample> sample(double spacing, double up_to,
                                     SampleSpacing spacing_rule = SampleSpacing::exact) const;
  /// The whole tentacle, every `spacing` metres: sample(spacing, length()).
  std::vector<TentacleSample> sample(double spacing = 0.02) const { return sample(spacing, length()); }

  /// Curvature at arc length s [1/m].
  double curvature_at(double arc_length) const;
  /// The largest |curvature| along the whole tentacle [1/m]: what the sweep's lattice is spaced for.
  double max_curvature() const;

  // Issue 13 point 4 (a): the speed transient (TentacleSpec::speed_transient).
  //
  // The profile, in time t from the start: the speed ramps from v0 at the linear acceleration (or
  // deceleration) a to v_k, then holds; the yaw rate moves at α toward the curvature's, κ_j v(t), and once
  // it has reached it follows it. The yaw-rate target is the curvature's, not the arc's ω_j = κ_j v_k,
  // because the curvature is what is driven: from rest the robot drives the pattern's own arc, and this is
  // what the robot models do under a command (v, ω), accelerating along its curvature ω / v. So that the
  // yaw rate can follow κ_j v(t) at all, a is at most α / |κ_j|, as the models limit it
  // (speed_change_limit()). A braking tentacle (v_k = 0) must reach κ_j before it stops; the curvature is
  // then bounded everywhere and the tentacle stays a curve in arc length, which the sweeps sample.
  //
  // Speed and yaw rate are linear in time on at most three pieces; the pose is integrated over each by
  // Gauss-Legendre quadrature in time (8 nodes a panel, a panel per 0.5 rad of phase), accurate to
  // round-off like the clothoid's, and the steady end in closed form. When v0 = v_k it is the modified
  // tentacle, built as one.
  bool speed_transient() const { return pieces_ > 0; }
  /// The speed where the tentacle starts, v0 [m/s] (v_k without a speed transient).
  double start_speed() const { return speed_transient() ? spec_.start_speed : spec_.speed; }
  /// The linear acceleration (< 0: deceleration) of the speed's ramp, after the α / |κ_j| cap [m/s^2].
  double linear_acceleration() const { return acceleration_; }
  /// The time at which the tentacle reaches arc length s ∈ [0, L] [s].
  double time_at(double arc_length) const;
  /// The profile's speed and yaw rate at time t >= 0 from the start [m/s, rad/s]: what a controller
  /// commands to drive this tentacle; beyond its end, the steady arc's (or rest, after a braking one).
  double speed_at_time(double time) const;
  double yaw_rate_at_time(double time) const;

 private:
  struct Piece {
    double time = 0.0;              // where it starts [s]
    double arc_length = 0.0;        // [m]
    double speed = 0.0;             // [m/s]
    double acceleration = 0.0;      // dv/dt [m/s^2]
    double yaw_rate = 0.0;          // [rad/s]
    double yaw_acceleration = 0.0;  // dω/dt [rad/s^2]
    Pose pose;
  };
  // Which piece holds time t.
  const Piece& piece_at_time(double time) const;
  // The pose at time `to` within `piece`, integrated from `from` at time `from_time` within it.
  Pose drive(const Piece& piece, const Pose& from, double from_time, double to) const;
  void build_speed_transient();

  std::array<Piece, 3> profile_{};
  int pieces_ = 0;             // 0: no speed transient
  double acceleration_ = 0.0;  // [m/s^2]

  Method method_;
  MotionState start_;
  TentacleSpec spec_;
  double start_curvature_;  // κ at s = 0 [1/m]
  double curvature_rate_;   // dκ/ds in the transient [1/m^2]
  double transient_length_;
  Pose transient_end_;  // pose at s = transient_length_
  MotionState end_;
};

/// Issue 13 point 4 (a): the braking tentacle from `start` at `speed` (in [0.01, 50] m/s): braking along
/// the current curvature κ0 = ω0 / v0 at `deceleration` (in [0.01, 1000] m/s^2, capped at α / |κ0| so that
/// the yaw rate can fall with the speed) to rest, over the stopping distance v0^2 / (2 a). |κ0| <= 1000
/// 1/m (a yaw rate at rest is a turn on the spot, not a braking tentacle).
Tentacle braking_tentacle(const MotionState& start, double speed, double deceleration,
                          double rotational_acceleration);

/// Advances a pose along a curve whose curvature starts at `curvature` and changes at `curvature_rate` per
/// metre, for `length` metres. Exact for circles and lines; Gauss-Legendre quadrature, accurate to round-off,
/// for clothoids, on clothoid_panels() panels. Throws InvalidArgument when a clothoid would need more than
/// kMaxQuadraturePanels (its phase above 32,768 rad), which no tentacle or simulator input in range reaches.
Pose advance(const Pose& pose, double curvature, double curvature_rate, double length);

/// The quadrature panels that advance() integrates a clothoid on: 0 for a circle or a line (closed form), 1
/// four-point panel below a phase (max |κ| + √|κ'|) L of 0.05 rad, else one eight-point panel per 0.5 rad of
/// phase; more than kMaxQuadraturePanels (also for a phase that is not a number) is returned as
/// kMaxQuadraturePanels + 1, which advance() refuses.
int clothoid_panels(double curvature, double curvature_rate, double length);

}  // namespace tentacles
