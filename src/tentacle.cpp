#include "tentacles/tentacle.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "angles.hpp"
#include "check.hpp"
#include "tentacles/geometry.hpp"

namespace tentacles {

using detail::require_finite;
using detail::require_positive;

void validate(const MotionState& state, std::string_view name) {
  // Checked on every tentacle: the field's name is only put together for the message.
  auto field = [&](std::string_view part) { return std::string(name) + std::string(part); };
  if (!(std::abs(state.pose.x) <= kMaxCoordinate)) detail::require_coordinate(field(".x"), state.pose.x);
  if (!(std::abs(state.pose.y) <= kMaxCoordinate)) detail::require_coordinate(field(".y"), state.pose.y);
  if (!std::isfinite(state.pose.theta)) require_finite(field(".theta"), state.pose.theta);
  if (!(std::abs(state.yaw_rate) <= kMaxYawRate))
    detail::require_in(field(".yaw_rate"), state.yaw_rate, -kMaxYawRate, kMaxYawRate, "rad/s");
}

std::string_view to_string(Method method) {
  switch (method) {
    case Method::modified:
      return "modified";
    case Method::classic:
      return "classic";
    case Method::dwa:
      return "dwa";
  }
  return "unknown";
}

Method parse_method(std::string_view text) {
  if (text == "modified") return Method::modified;
  if (text == "classic") return Method::classic;
  if (text == "dwa") return Method::dwa;
  throw InvalidArgument("method = \"" + std::string(text) + "\": must be modified, classic or dwa");
}

namespace {

// 8-point Gauss-Legendre nodes and weights on [-1, 1]: exact for polynomials up to degree 15.
constexpr std::array<double, 8> kNodes = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                          -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                          0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kWeights = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                            0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                            0.2223810344533745, 0.1012285362903763};

// The integrand e^{iφ(s)} has derivatives of order m bounded by about (max|φ'| + sqrt|φ''|)^m. Keeping that
// product below this per panel makes the 8-point rule's error far below 1e-12 of the panel's length.
constexpr double kPhasePerPanel = 0.5;
// Below this phase a single 4-point panel is as good (its error is about p^8 / 8! of the length, under
// 1e-15).
constexpr double kSmallPhase = 0.05;
constexpr std::array<double, 4> kNodes4 = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                           0.8611363115940526};
constexpr std::array<double, 4> kWeights4 = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                             0.3478548451374538};

}  // namespace

namespace {

// ∫ e^{iφ(s)} ds over [0, length] with φ(s) = θ + s (κ + ½ κ' s), by an N-point rule on `panels` equal
// panels.
template <std::size_t N>
Vec2 clothoid_chord(const std::array<double, N>& nodes, const std::array<double, N>& weights,
                    const Pose& pose, double curvature, double curvature_rate, double length, int panels) {
  const double panel_length = length / panels;
  double sum_x = 0.0, sum_y = 0.0;
  for (int panel = 0; panel < panels; ++panel) {
    const double middle = (panel + 0.5) * panel_length;
    for (std::size_t i = 0; i < N; ++i) {
      const double s = middle + 0.5 * panel_length * nodes[i];
      const double heading = pose.theta + s * (curvature + 0.5 * curvature_rate * s);
      sum_x += weights[i] * std::cos(heading);
      sum_y += weights[i] * std::sin(heading);
    }
  }
  return {0.5 * panel_length * sum_x, 0.5 * panel_length * sum_y};
}

// The phase that sets a clothoid's panels: the integrand's derivatives of order m are about this to the m.
double clothoid_phase(double curvature, double curvature_rate, double length) {
  const double end_curvature = curvature + curvature_rate * length;
  const double max_curvature = std::max(std::abs(curvature), std::abs(end_curvature));
  return (max_curvature + std::sqrt(std::abs(curvature_rate))) * length;
}

constexpr double kMaxPhase = kMaxQuadraturePanels * kPhasePerPanel;

int panels_for_phase(double phase) {
  if (!(phase <= kMaxPhase)) return kMaxQuadraturePanels + 1;
  if (phase <= kSmallPhase) return 1;
  return std::max(1, static_cast<int>(std::ceil(phase / kPhasePerPanel)));
}

}  // namespace

int clothoid_panels(double curvature, double curvature_rate, double length) {
  if (curvature_rate == 0.0) return 0;
  return panels_for_phase(clothoid_phase(curvature, curvature_rate, length));
}

Pose advance(const Pose& pose, double curvature, double curvature_rate, double length) {
  Pose out = pose;
  if (curvature_rate == 0.0) {
    // A circle (or line): the chord has length L sinc(κL/2) and points along the mean heading.
    const double half_turn = 0.5 * curvature * length;
    const double chord = length * detail::sinc(half_turn);
    out.x += chord * std::cos(pose.theta + half_turn);
    out.y += chord * std::sin(pose.theta + half_turn);
  } else {
    const double phase = clothoid_phase(curvature, curvature_rate, length);
    if (!(phase <= kMaxPhase))
      detail::fail("clothoid phase", phase,
                   "at most " + detail::format_number(kMaxPhase) + " rad (" +
                       std::to_string(kMaxQuadraturePanels) + " quadrature panels)");
    const Vec2 chord = phase <= kSmallPhase
                           ? clothoid_chord(kNodes4, kWeights4, pose, curvature, curvature_rate, length, 1)
                           : clothoid_chord(kNodes, kWeights, pose, curvature, curvature_rate, length,
                                            panels_for_phase(phase));
    out.x += chord.x;
    out.y += chord.y;
  }
  out.theta = wrap_angle(pose.theta + length * (curvature + 0.5 * curvature_rate * length));
  return out;
}

Tentacle::Tentacle(Method method, const MotionState& start, const TentacleSpec& spec)
    : method_(method), start_(start), spec_(spec) {
  validate(start, "start");
  // Issue 13 point 4 (a): a braking tentacle ends at rest, its speed 0; its curvature is bounded at v0.
  const bool braking = spec.speed_transient && spec.speed == 0.0;
  if (!braking) detail::require_in("speed", spec.speed, kMinSpeed, kMaxSpeed, "m/s");
  if (spec.speed_transient) {
    if (method != Method::modified)
      throw InvalidArgument("speed_transient = true: must be false for the " +
                            std::string(to_string(method)) +
                            " method (a speed transient is a modified tentacle's)");
    detail::require_in("start_speed", spec.start_speed, braking ? kMinSpeed : 0.0, kMaxSpeed, "m/s");
    detail::require_in("linear_acceleration", spec.linear_acceleration, kMinLinearAcceleration,
                       kMaxLinearAcceleration, "m/s^2");
    detail::require_in("linear_deceleration", spec.linear_deceleration, kMinLinearAcceleration,
                       kMaxLinearAcceleration, "m/s^2");
    if (spec.start_speed == 0.0 && start.yaw_rate != 0.0)
      detail::fail("start.yaw_rate", start.yaw_rate,
                   "0 at a start_speed of 0 (a yaw rate at rest is a turn on the spot, not a tentacle)");
  }
  // Its steady yaw rate in range; at the least speed that is a radius of 1 mm.
  const double max_curvature = kMaxYawRate / (braking ? spec.start_speed : spec.speed);
  if (!(std::abs(spec.curvature) <= max_curvature))
    detail::fail("curvature", spec.curvature,
                 "in " + detail::interval(-max_curvature, max_curvature, "1/m") +
                     ", a steady yaw rate of at most " + detail::format_number(kMaxYawRate) + " rad/s at " +
                     detail::format_number(spec.speed) + " m/s");
  detail::require_above("length", spec.length, 0.0, kMaxTentacleLength, "m");
  detail::require_in("rotational_acceleration", spec.rotational_acceleration, kMinRotationalAcceleration,
                     kMaxRotationalAcceleration, "rad/s^2");
  start_.pose.theta = wrap_angle(start.pose.theta);

  const bool speed_transient = spec.speed_transient && spec.start_speed != spec.speed;
  const double v = spec.speed;
  const double start_curvature = speed_transient ? 0.0 : start.yaw_rate / v;
  // A yaw rate that equals ω_j up to round-off (ω_j / v * v) needs no transient.
  const double tolerance = 1e-12 * std::max(1.0, std::abs(spec.curvature));
  if (speed_transient || method != Method::modified ||
      std::abs(start_curvature - spec.curvature) <= tolerance) {
    start_curvature_ = spec.curvature;
    curvature_rate_ = 0.0;
    transient_length_ = 0.0;
  } else {
    start_curvature_ = start_curvature;
    // dκ/ds = (dω/dt) / v^2 with |dω/dt| = α, toward κ_j.
    const double rate = spec.rotational_acceleration / (v * v);
    curvature_rate_ = spec.curvature > start_curvature ? rate : -rate;
    transient_length_ = std::min(spec.length, std::abs(spec.curvature - start_curvature) / rate);
  }
  if (speed_transient) {
    // Issue 13 point 4 (a); equal speeds are the modified tentacle above.
    if (!(start.yaw_rate == 0.0 || std::abs(start.yaw_rate) / spec.start_speed <= kMaxStartCurvature))
      detail::fail("start.yaw_rate", start.yaw_rate,
                   "at most " + detail::format_number(kMaxStartCurvature) + " 1/m times start_speed " +
                       detail::format_number(spec.start_speed) + " m/s (a radius of at least 1 mm)");
    build_speed_transient();
  }
  transient_end_ = advance(start_.pose, start_curvature_, curvature_rate_, transient_length_);
  end_ = state_at(spec_.length);
}

// Issue 13 point 4 (a): the speed transient's profile (see the header).
void Tentacle::build_speed_transient() {
  const double v0 = spec_.start_speed, vk = spec_.speed, kappa = spec_.curvature;
  const double alpha = spec_.rotational_acceleration, w0 = start_.yaw_rate;
  double a = vk > v0 ? spec_.linear_acceleration : -spec_.linear_deceleration;
  // The yaw rate κ_j v(t) changes at κ_j a: at most α, so that it can be followed.
  if (kappa != 0.0) a = std::clamp(a, -alpha / std::abs(kappa), alpha / std::abs(kappa));
  acceleration_ = a;
  const double ramp = (vk - v0) / a;  // > 0 [s]
  const double target_slope = kappa * a;
  const double gap = kappa * v0 - w0;  // κ_j v − ω at the start [rad/s]
  const int sign = gap > 0.0 ? 1 : -1;
  double meet = 0.0;  // when the yaw rate reaches κ_j v(t) [s]
  if (std::abs(gap) > 1e-12 * std::max({1.0, std::abs(w0), std::abs(kappa * v0)})) {
    // The gap closes at α − sign κ_j a >= 0 during the ramp, at α after it.
    const double closing = alpha - sign * target_slope;
    if (closing > 0.0 && std::abs(gap) / closing <= ramp)
      meet = std::abs(gap) / closing;
    else
      meet = ramp + (std::abs(gap) - closing * ramp) / alpha;
  }
  if (vk == 0.0 && meet > ramp * (1.0 + 1e-12))
    detail::fail("curvature", kappa,
                 "reached before a braking tentacle stops: from a yaw rate of " + detail::format_number(w0) +
                     " rad/s at α = " + detail::format_number(alpha) + " rad/s^2 it takes " +
                     detail::format_number(meet) + " s, the stop " + detail::format_number(ramp) +
                     " s (brake along the current curvature, braking_tentacle())");
  meet = std::min(meet, vk == 0.0 ? ramp : INFINITY);
  auto speed_at = [&](double t) { return v0 + a * std::min(t, ramp); };
  auto arc_length_at = [&](double t) {
    const double r = std::min(t, ramp);
    return v0 * r + 0.5 * a * r * r + vk * (t - r);
  };
  std::array<double, 3> starts{0.0, std::min(meet, ramp), std::max(meet, ramp)};
  pieces_ = 0;
  for (const double t : starts) {
    if (pieces_ > 0 && !(t > profile_[pieces_ - 1].time)) continue;
    Piece piece;
    piece.time = t;
    piece.arc_length = arc_length_at(t);
    piece.speed = speed_at(t);
    piece.acceleration = t < ramp ? a : 0.0;
    piece.yaw_rate = t < meet ? w0 + sign * alpha * t : kappa * piece.speed;
    piece.yaw_acceleration = t < meet ? sign * alpha : t < ramp ? target_slope : 0.0;
    piece.pose = pieces_ == 0 ? start_.pose
                              : drive(profile_[pieces_ - 1], profile_[pieces_ - 1].pose,
                                      profile_[pieces_ - 1].time, t);
    profile_[pieces_++] = piece;
  }
  if (vk == 0.0) {
    const double stop = arc_length_at(ramp);
    if (!(spec_.length <= stop * (1.0 + 1e-9)))
      detail::fail("length", spec_.length,
                   "at most the braking tentacle's stopping distance v0^2 / (2 a) = " +
                       detail::format_number(stop) + " m");
    spec_.length = std::min(spec_.length, stop);
  }
  start_curvature_ = curvature_at(0.0);
  curvature_rate_ = 0.0;
  transient_length_ = std::min(spec_.length, profile_[pieces_ - 1].arc_length);
}

const Tentacle::Piece& Tentacle::piece_at_time(double time) const {
  int p = pieces_ - 1;
  while (p > 0 && profile_[p].time > time) --p;
  return profile_[p];
}

Pose Tentacle::drive(const Piece& piece, const Pose& from, double from_time, double to) const {
  const double t0 = from_time - piece.time, t1 = to - piece.time, duration = t1 - t0;
  if (!(duration > 0.0)) return from;
  const double w0 = piece.yaw_rate + piece.yaw_acceleration * t0;
  const double v0 = piece.speed + piece.acceleration * t0;
  if (piece.acceleration == 0.0 && piece.yaw_acceleration == 0.0) {
    // The steady arc, in closed form (at rest after a braking tentacle: nothing moves).
    if (!(v0 > 0.0)) return from;
    return advance(from, w0 / v0, 0.0, v0 * duration);
  }
  const double w1 = w0 + piece.yaw_acceleration * duration;
  const double phase =
      (std::max(std::abs(w0), std::abs(w1)) + std::sqrt(std::abs(piece.yaw_acceleration))) * duration;
  if (!(phase <= kMaxPhase))
    detail::fail("speed transient phase", phase,
                 "at most " + detail::format_number(kMaxPhase) + " rad (" +
                     std::to_string(kMaxQuadraturePanels) + " quadrature panels)");
  const int panels = panels_for_phase(phase);
  const double panel_time = duration / panels;
  double sum_x = 0.0, sum_y = 0.0;
  for (int panel = 0; panel < panels; ++panel) {
    const double middle = (panel + 0.5) * panel_time;
    for (std::size_t i = 0; i < kNodes.size(); ++i) {
      const double t = middle + 0.5 * panel_time * kNodes[i];
      const double heading = from.theta + t * (w0 + 0.5 * piece.yaw_acceleration * t);
      const double speed = v0 + piece.acceleration * t;
      sum_x += kWeights[i] * speed * std::cos(heading);
      sum_y += kWeights[i] * speed * std::sin(heading);
    }
  }
  Pose out = from;
  out.x += 0.5 * panel_time * sum_x;
  out.y += 0.5 * panel_time * sum_y;
  out.theta = wrap_angle(from.theta + duration * (w0 + 0.5 * piece.yaw_acceleration * duration));
  return out;
}

double Tentacle::time_at(double s) const {
  if (!speed_transient()) return s / spec_.speed;
  int p = pieces_ - 1;
  while (p > 0 && profile_[p].arc_length > s) --p;
  const Piece& piece = profile_[p];
  const double ds = std::max(0.0, s - piece.arc_length);
  if (piece.acceleration == 0.0) return piece.time + (piece.speed > 0.0 ? ds / piece.speed : 0.0);
  // ds = v τ + a τ^2 / 2, solved without cancellation.
  const double root = std::sqrt(std::max(0.0, piece.speed * piece.speed + 2.0 * piece.acceleration * ds));
  const double denominator = piece.speed + root;
  return piece.time + (denominator > 0.0 ? 2.0 * ds / denominator : 0.0);
}

double Tentacle::speed_at_time(double time) const {
  if (!speed_transient()) return spec_.speed;
  const Piece& piece = piece_at_time(time);
  return std::max(0.0, piece.speed + piece.acceleration * (time - piece.time));
}

double Tentacle::yaw_rate_at_time(double time) const {
  if (!speed_transient()) {
    // The modified tentacle's ramp at α toward ω_j, in time.
    const double w0 = spec_.speed * start_curvature_, wj = yaw_rate();
    const double ramp = transient_length_ / spec_.speed;
    return time < ramp ? w0 + (wj > w0 ? 1.0 : -1.0) * spec_.rotational_acceleration * time : wj;
  }
  const Piece& piece = piece_at_time(time);
  return piece.yaw_rate + piece.yaw_acceleration * (time - piece.time);
}

double Tentacle::max_curvature() const {
  double most = std::max(
      {std::abs(curvature_at(0.0)), std::abs(spec_.curvature), std::abs(curvature_at(spec_.length))});
  // ω / v with both linear in time is monotone on each piece: its extremes are at the pieces' ends.
  for (int p = 1; p < pieces_; ++p)
    if (profile_[p].arc_length < spec_.length)
      most = std::max(most, std::abs(curvature_at(profile_[p].arc_length)));
  return most;
}

Tentacle braking_tentacle(const MotionState& start, double speed, double deceleration,
                          double rotational_acceleration) {
  detail::require_in("speed", speed, kMinSpeed, kMaxSpeed, "m/s");
  detail::require_in("deceleration", deceleration, kMinLinearAcceleration, kMaxLinearAcceleration, "m/s^2");
  TentacleSpec spec;
  spec.speed = 0.0;
  spec.curvature = start.yaw_rate / speed;
  spec.rotational_acceleration = rotational_acceleration;
  spec.speed_transient = true;
  spec.start_speed = speed;
  spec.linear_deceleration = deceleration;
  double a = deceleration;
  if (spec.curvature != 0.0) a = std::min(a, rotational_acceleration / std::abs(spec.curvature));
  spec.length = speed * speed / (2.0 * a);
  return Tentacle(Method::modified, start, spec);
}

std::optional<double> Tentacle::radius() const {
  if (spec_.curvature == 0.0) return std::nullopt;
  return 1.0 / spec_.curvature;
}

bool Tentacle::ends_in_transient() const {
  if (speed_transient()) return profile_[pieces_ - 1].time > time_at(spec_.length);
  return curvature_rate_ != 0.0 && curvature_at(spec_.length) != spec_.curvature;
}

double Tentacle::curvature_at(double s) const {
  if (speed_transient()) {
    const double t = time_at(s), v = speed_at_time(t);
    return v > 0.0 ? yaw_rate_at_time(t) / v : spec_.curvature;
  }
  if (s < transient_length_) return start_curvature_ + curvature_rate_ * s;
  if (transient_length_ >= spec_.length && curvature_rate_ != 0.0)
    return start_curvature_ + curvature_rate_ * transient_length_;
  return spec_.curvature;
}

MotionState Tentacle::state_at(double s) const {
  if (!(s >= 0.0 && s <= spec_.length))
    detail::fail("arc_length", s, "in [0, " + detail::format_number(spec_.length) + "]");
  MotionState state;
  if (speed_transient()) {
    const double t = time_at(s);
    const Piece& piece = piece_at_time(t);
    state.pose = drive(piece, piece.pose, piece.time, t);
    state.yaw_rate = yaw_rate_at_time(t);
    return state;
  }
  if (s <= transient_length_) {
    state.pose = advance(start_.pose, start_curvature_, curvature_rate_, s);
  } else {
    state.pose = advance(transient_end_, spec_.curvature, 0.0, s - transient_length_);
  }
  state.yaw_rate = spec_.speed * curvature_at(s);
  return state;
}

TentacleSample Tentacle::step(const TentacleSample& from, double to) const {
  if (!(to >= from.arc_length && to <= spec_.length))
    detail::fail(
        "arc_length", to,
        "in [" + detail::format_number(from.arc_length) + ", " + detail::format_number(spec_.length) + "]");
  TentacleSample sample;
  sample.arc_length = to;
  if (speed_transient()) {
    // On from the earlier sample within a piece that is integrated; from the piece's start otherwise.
    sample.time = time_at(to);
    const Piece& piece = piece_at_time(sample.time);
    const bool integrated = piece.acceleration != 0.0 || piece.yaw_acceleration != 0.0;
    sample.state.pose = integrated && from.time >= piece.time
                            ? drive(piece, from.state.pose, from.time, sample.time)
                            : drive(piece, piece.pose, piece.time, sample.time);
    sample.state.yaw_rate = yaw_rate_at_time(sample.time);
    return sample;
  }
  sample.time = to / spec_.speed;
  // Inside the transient, integrate on from the earlier sample (short panels, exact to round-off); on the
  // arc, evaluate in closed form from where the transient ends, so no error accumulates along it.
  if (to <= transient_length_) {
    const double curvature_there = start_curvature_ + curvature_rate_ * from.arc_length;
    sample.state.pose = advance(from.state.pose, curvature_there, curvature_rate_, to - from.arc_length);
  } else {
    sample.state.pose = advance(transient_end_, spec_.curvature, 0.0, to - transient_length_);
  }
  sample.state.yaw_rate = spec_.speed * curvature_at(to);
  return sample;
}

std::vector<TentacleSample> Tentacle::sample(double spacing, double up_to, SampleSpacing spacing_rule) const {
  require_positive("spacing", spacing);
  if (!(up_to >= 0.0 && up_to <= spec_.length))
    detail::fail("up_to", up_to, "in [0, " + detail::format_number(spec_.length) + "]");
  const bool even = spacing_rule == SampleSpacing::even;
  const double pieces = std::max(even ? 1.0 : 0.0, detail::sample_steps(up_to, spacing));
  detail::require_points(spacing, pieces + 1.0, up_to, 1, kMaxTentacleSamples, "tentacle");
  const auto steps = static_cast<std::size_t>(pieces);
  std::vector<TentacleSample> samples;
  samples.reserve(steps + 1);
  TentacleSample previous{0.0, 0.0, start_};
  for (std::size_t n = 0; n <= steps; ++n) {
    const double s = n == steps ? up_to
                     : even     ? up_to * static_cast<double>(n) / static_cast<double>(steps)
                                : static_cast<double>(n) * spacing;
    previous = step(previous, s);
    samples.push_back(previous);
  }
  return samples;
}

}  // namespace tentacles
