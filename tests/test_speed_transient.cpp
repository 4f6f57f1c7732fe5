// Issue 13 point 4 (a): modified tentacles with a linear acceleration or braking transient, and point 8's
// "a braking tentacle stops within its distance".
//
// What is evidence and what is a consistency check:
//  - closed forms (s(t) of a straight ramp, a braking arc's length and end) and a brute-force integration of
//    the profile's definition check the tentacle's own equations: they are consistency checks of the code
//    against the definition, not of the definition against driving;
//  - the realistic robot model (1 ms steps, its own speed and wheel limits, latency, motor lag, wheel noise)
//    driven by the session's commands is evidence that the planned path is what the robot drives and that a
//    braking tentacle stops within its distance: its equations are not the planner's.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "random_worlds.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/error.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/session.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles {
namespace {

TentacleSpec transient_spec(double v0, double vk, double curvature, double length, double alpha, double a,
                            double d) {
  TentacleSpec spec;
  spec.speed = vk;
  spec.curvature = curvature;
  spec.length = length;
  spec.rotational_acceleration = alpha;
  spec.speed_transient = true;
  spec.start_speed = v0;
  spec.linear_acceleration = a;
  spec.linear_deceleration = d;
  return spec;
}

double toward(double from, double to, double most) {
  return from + std::clamp(to - from, -most, most);
}

// The profile's definition integrated by brute force, in steps of h: the speed moves toward v_k at a (at most
// α / |κ_j|), the yaw rate toward κ_j v at α; the heading by the trapezoid rule, the position at the
// midpoint heading and speed. Returns the pose where the arc length reaches `length`.
Pose brute_force(const MotionState& start, const TentacleSpec& spec, double length, double h) {
  double a = spec.speed > spec.start_speed ? spec.linear_acceleration : spec.linear_deceleration;
  if (spec.curvature != 0.0) a = std::min(a, spec.rotational_acceleration / std::abs(spec.curvature));
  double v = spec.start_speed, w = start.yaw_rate, s = 0.0;
  Pose pose = start.pose;
  while (s < length) {
    const double v1 = toward(v, spec.speed, a * h);
    const double w1 = toward(w, spec.curvature * v1, spec.rotational_acceleration * h);
    double step = h;
    const double ds = 0.5 * (v + v1) * h;
    if (s + ds > length) step = h * (length - s) / ds;  // the last, partial step (linear in time)
    const double v_end = v + (v1 - v) * step / h, w_end = w + (w1 - w) * step / h;
    const double heading_mid = pose.theta + 0.25 * step * (3.0 * w + w_end) / 2.0;
    pose.x += step * 0.5 * (v + v_end) * std::cos(heading_mid);
    pose.y += step * 0.5 * (v + v_end) * std::sin(heading_mid);
    pose.theta += 0.5 * step * (w + w_end);
    s += 0.5 * (v + v_end) * step;
    v = v1;
    w = w1;
    if (step < h) break;
  }
  return pose;
}

TEST(SpeedTransient, AStraightRampCoversTheClosedFormArcLength) {
  // s(t) = v0 t + a t^2 / 2 until v_k, then v_k a second: accelerating and braking toward a slower set.
  for (const auto& [v0, vk, a] :
       {std::tuple{0.0, 1.0, 0.5}, std::tuple{0.2, 1.12, 0.8}, std::tuple{1.6, 0.25, 1.0}}) {
    const TentacleSpec spec = transient_spec(v0, vk, 0.0, 3.0, 0.2, a, a);
    const Tentacle t(Method::modified, {{1.0, 2.0, 0.5}, 0.0}, spec);
    ASSERT_TRUE(t.speed_transient());
    const double signed_a = vk > v0 ? a : -a, ramp = (vk - v0) / signed_a;
    for (double time = 0.0; time <= t.duration(); time += 0.01) {
      const double r = std::min(time, ramp);
      const double s = v0 * r + 0.5 * signed_a * r * r + vk * (time - r);
      EXPECT_NEAR(t.time_at(s), time, 1e-9) << v0 << " -> " << vk;
      EXPECT_NEAR(t.speed_at_time(time), v0 + signed_a * r, 1e-12);
      const Pose p = t.state_at(s).pose;
      EXPECT_NEAR(p.x, 1.0 + s * std::cos(0.5), 1e-12);
      EXPECT_NEAR(p.y, 2.0 + s * std::sin(0.5), 1e-12);
      EXPECT_EQ(t.curvature_at(s), 0.0);
    }
  }
}

TEST(SpeedTransient, PosesMatchABruteForceIntegrationOverRandomCases) {
  // Tolerance 2e-6 m: the brute force's own error at h = 1e-4 s (second order, about 1e-7 m over these
  // lengths, and the meeting instant's one step); the tentacle itself is exact to round-off (8-point
  // Gauss-Legendre, a panel per 0.5 rad).
  std::mt19937_64 rng(13);
  int accelerating = 0, slowing = 0, lagging = 0;
  for (int k = 0; k < 120; ++k) {
    const double vk = test::uniform(rng, 0.25, 1.6);
    const double v0 = k % 5 == 0 ? 0.0 : test::uniform(rng, 0.0, 2.0);
    const double kappa = test::uniform(rng, -2.0, 2.0);
    const double alpha = test::uniform(rng, 0.2, 1.0);
    const double w0 = v0 == 0.0 ? 0.0 : test::uniform(rng, -1.0, 1.0) * std::min(1.0, 2.0 * v0);
    const TentacleSpec spec = transient_spec(v0, vk, kappa, test::uniform(rng, 0.5, 4.0), alpha,
                                             test::uniform(rng, 0.2, 1.0), test::uniform(rng, 0.3, 1.5));
    const MotionState start{{test::uniform(rng, -5, 5), test::uniform(rng, -5, 5), test::uniform(rng, -3, 3)},
                            w0};
    const Tentacle t(Method::modified, start, spec);
    ASSERT_TRUE(t.speed_transient());
    (vk > v0 ? accelerating : slowing)++;
    lagging += std::abs(t.curvature_at(0.0) - kappa) > 0.1;
    const std::vector<TentacleSample> samples = t.sample(0.02);
    for (const double fraction : {0.1, 0.37, 0.8, 1.0}) {
      const double s = fraction * t.length();
      const Pose exact = t.state_at(s).pose;
      const Pose brute = brute_force(start, spec, s, 1e-4);
      EXPECT_NEAR(exact.x, brute.x, 2e-6) << "case " << k << " s " << s;
      EXPECT_NEAR(exact.y, brute.y, 2e-6) << "case " << k << " s " << s;
      EXPECT_NEAR(std::remainder(exact.theta - brute.theta, 2.0 * M_PI), 0.0, 2e-6) << "case " << k;
    }
    // The sweep's way of stepping from sample to sample agrees with state_at(): no error builds up.
    for (std::size_t n = 0; n < samples.size(); n += 17) {
      const Pose p = t.state_at(samples[n].arc_length).pose;
      EXPECT_NEAR(samples[n].state.pose.x, p.x, 1e-9);
      EXPECT_NEAR(samples[n].state.pose.y, p.y, 1e-9);
      EXPECT_NEAR(samples[n].time, t.time_at(samples[n].arc_length), 1e-12);
    }
    // The sweep's lattice is spaced for the largest curvature: none along the tentacle is larger.
    for (const TentacleSample& sample : samples)
      ASSERT_LE(std::abs(t.curvature_at(sample.arc_length)), t.max_curvature() * (1.0 + 1e-12) + 1e-12);
  }
  EXPECT_GE(accelerating, 30);
  EXPECT_GE(slowing, 30);
  EXPECT_GE(lagging, 30);
}

TEST(SpeedTransient, AtEqualSpeedsItIsTheModifiedTentacleAndFromRestThePatternsArc) {
  const MotionState start{{0.0, 0.0, 0.3}, 0.1};
  const TentacleSpec plain{7, 0.5, 0.8, 2.0, 0.2};
  TentacleSpec same = transient_spec(0.5, 0.5, 0.8, 2.0, 0.2, 0.5, 1.0);
  same.index = 7;
  const Tentacle a(Method::modified, start, plain), b(Method::modified, start, same);
  EXPECT_FALSE(b.speed_transient());
  EXPECT_EQ(a.end().pose.x, b.end().pose.x);
  EXPECT_EQ(a.end().pose.y, b.end().pose.y);
  // From rest with no yaw rate, κ_j a <= α: the yaw rate follows κ_j v from the start, so the path is the
  // circle of curvature κ_j.
  const double kappa = 0.8, length = 2.0;
  const Tentacle from_rest(Method::modified, {{0.0, 0.0, 0.0}, 0.0},
                           transient_spec(0.0, 0.5, kappa, length, 0.2, 0.25, 1.0));
  for (double s = 0.0; s <= length; s += 0.25) {
    const Pose p = from_rest.state_at(s).pose;
    EXPECT_NEAR(p.x, std::sin(kappa * s) / kappa, 1e-12);
    EXPECT_NEAR(p.y, (1.0 - std::cos(kappa * s)) / kappa, 1e-12);
    EXPECT_NEAR(from_rest.curvature_at(s), kappa, 1e-12);
  }
}

TEST(BrakingTentacle, StopsWithinItsClosedFormDistanceAlongTheCurrentCurvature) {
  // Consistency check: the stopping distance v0^2 / (2a), a = min(deceleration, α / |κ0|), the speed
  // v0 − a t, and the end on the circle of the current curvature κ0 = ω0 / v0.
  for (const auto& [v0, w0, d, alpha] : {std::tuple{1.0, 0.0, 1.0, 0.2}, std::tuple{0.6, 0.3, 0.8, 0.2},
                                         std::tuple{1.6, -0.5, 1.0, 1.0}, std::tuple{0.25, 0.2, 1.0, 0.2}}) {
    const Tentacle t = braking_tentacle({{0.0, 0.0, 0.0}, w0}, v0, d, alpha);
    const double kappa = w0 / v0;
    const double a = kappa == 0.0 ? d : std::min(d, alpha / std::abs(kappa));
    EXPECT_NEAR(t.length(), v0 * v0 / (2.0 * a), 1e-12);
    EXPECT_NEAR(t.duration(), v0 / a, 1e-9);
    EXPECT_EQ(t.speed_at_time(t.duration() + 1.0), 0.0);
    EXPECT_NEAR(t.speed_at_time(0.5 * t.duration()), 0.5 * v0, 1e-12);
    const double L = t.length();
    const Pose end = t.end().pose;
    if (kappa == 0.0) {
      EXPECT_NEAR(end.x, L, 1e-12);
      EXPECT_NEAR(end.y, 0.0, 1e-12);
    } else {
      EXPECT_NEAR(end.x, std::sin(kappa * L) / kappa, 1e-9);
      EXPECT_NEAR(end.y, (1.0 - std::cos(kappa * L)) / kappa, 1e-9);
    }
    EXPECT_NEAR(t.end().yaw_rate, 0.0, 1e-12);
    EXPECT_NEAR(t.max_curvature(), std::abs(kappa), 1e-12);
  }
}

TEST(BrakingTentacle, TheRealisticModelDrivenByItsCommandsStopsWithinItsDistancePlusTheDelay) {
  // Evidence: the realistic model (its own braking limit 1 m/s^2 and wheel limit 1.02 m/s^2, 0.05 s
  // latency, 0.1 s motor lag, wheel noise) at 30 Hz, commanded the braking tentacle's profile a tick
  // ahead. It stops within v0^2 / (2a) + v0 (latency + motor lag), the planner's stopping_distance() with
  // braking_latency = latency + lag, and not much sooner than the tentacle's length.
  const double period = 1.0 / 30.0;
  std::mt19937_64 rng(8);
  double most_beyond = 0.0, least_slack = INFINITY;  // [m]
  for (int k = 0; k < 24; ++k) {
    RobotModelParams model = documented_realistic_model();
    model.noise_seed = k + 1;
    const double v0 = test::uniform(rng, 0.3, 1.6);
    const double kappa = test::uniform(rng, -0.4, 0.4);
    const double d = test::uniform(rng, 0.4, 0.9);  // below the model's own braking
    const Robot robot = norma();
    const Tentacle t = braking_tentacle({{0.0, 0.0, 0.0}, kappa * v0}, v0, d, robot.rotational_acceleration);
    DifferentialDriveSimulator chair(robot, model);
    chair.reset({{0.0, 0.0, 0.0}, kappa * v0}, v0);
    double driven = 0.0;
    Pose last = chair.state().pose;
    for (int m = 0; m < 600 && !(m * period > t.duration() && std::abs(chair.state().speed) < 1e-3); ++m) {
      chair.command(tentacle_command(t, (m + 1) * period));
      for (int i = 0; i < 10; ++i) {
        chair.advance(period / 10.0);
        driven += std::hypot(chair.state().pose.x - last.x, chair.state().pose.y - last.y);
        last = chair.state().pose;
      }
    }
    ASSERT_LT(std::abs(chair.state().speed), 1e-3) << "case " << k;
    PlannerConfig config;
    config.braking_deceleration = t.length() > 0.0 ? v0 * v0 / (2.0 * t.length()) : d;
    config.braking_latency = model.command_latency + model.motor_time_constant;
    config.stop_margin = 0.01;  // the wheel noise, 6 sigma over the stop
    EXPECT_LE(driven, stopping_distance(config, v0)) << "case " << k << " v0 " << v0 << " d " << d;
    EXPECT_GE(driven, t.length() - 0.01) << "case " << k;
    most_beyond = std::max(most_beyond, driven - t.length());
    least_slack = std::min(least_slack, stopping_distance(config, v0) - driven);
  }
  // The delay is real: without its term the chair would overrun the tentacle's own length.
  EXPECT_GT(most_beyond, 0.05);
  RecordProperty("most_beyond_length_m", std::to_string(most_beyond));
  RecordProperty("least_slack_m", std::to_string(least_slack));
}

// An open room for the planner and the session.
Planner open_planner(bool speed_transient) {
  PlannerConfig config;
  config.speed_set = 1;
  config.pattern.length_scale = 0.2;
  config.arrival_tolerance = 0.5;
  config.speed_transient = speed_transient;
  config.linear_acceleration = 0.4;
  config.linear_deceleration = 0.8;
  return Planner(test::prepare(empty_world(30.0, 30.0, 0.05)), norma(), config);
}

TEST(SpeedTransient, ThePlannerBuildsItOnlyWhenAskedAndTheSpeedDiffers) {
  const Planner off = open_planner(false), on = open_planner(true);
  const MotionState start{{5.0, 5.0, 0.0}, 0.0};
  for (const Tentacle& t : off.generate(start, 1.0, 0.0)) EXPECT_FALSE(t.speed_transient());
  for (const Tentacle& t : on.generate(start, 1.0, on.speed_set().speed())) EXPECT_FALSE(t.speed_transient());
  for (const Tentacle& t : on.generate(start, 1.0)) EXPECT_FALSE(t.speed_transient());
  const std::vector<Tentacle> from_rest = on.generate(start, 1.0, 0.0);
  for (const Tentacle& t : from_rest) {
    EXPECT_TRUE(t.speed_transient());
    EXPECT_EQ(t.start_speed(), 0.0);
    EXPECT_DOUBLE_EQ(t.speed(), on.speed_set().speed());
  }
  // A turn on the spot (a yaw rate at rest) is not a tentacle's start: the thesis's tentacles.
  for (const Tentacle& t : on.generate({start.pose, 0.2}, 1.0, 0.0)) EXPECT_FALSE(t.speed_transient());
  PlannerConfig bad = on.config();
  bad.linear_acceleration = 0.0;
  EXPECT_THROW(
      {
        try {
          Planner(test::prepare(empty_world(30.0, 30.0, 0.05)), norma(), bad);
        } catch (const InvalidArgument& e) {
          EXPECT_STREQ(e.what(), "linear_acceleration = 0: must be in [0.01, 1000] m/s^2");
          throw;
        }
      },
      InvalidArgument);
  bad = on.config();
  bad.method = Method::classic;
  EXPECT_THROW(Planner(test::prepare(empty_world(30.0, 30.0, 0.05)), norma(), bad), InvalidArgument);
  EXPECT_THROW(braking_tentacle({{0, 0, 0}, 0.0}, 0.0, 1.0, 0.2), InvalidArgument);
  EXPECT_THROW(
      Tentacle(Method::modified, {{0, 0, 0}, 0.3}, transient_spec(0.0, 1.0, 0.0, 1.0, 0.2, 0.5, 1.0)),
      InvalidArgument);
}

TEST(SpeedTransient, TheSessionsCommandsFollowTheProfile) {
  const Planner planner = open_planner(true);
  const double period = 1.0 / 30.0;
  SessionParams params;
  params.progress_timeout = 30.0;
  params.command_lead = period;
  const MotionState start{{5.0, 5.0, 0.0}, 0.0};
  PlanningSession session(planner, {20.0, 9.0}, start, params);
  SessionInput input;
  input.measured = start;
  input.measured_speed = 0.0;
  input.plan_from_speed = 0.0;
  const SessionUpdate first = session.update(input);
  ASSERT_EQ(first.status, SessionStatus::driving);
  ASSERT_TRUE(first.tentacle && first.tentacle->speed_transient());
  const Tentacle& t = *first.tentacle;
  const double a = t.linear_acceleration();
  EXPECT_GT(a, 0.0);
  EXPECT_LE(a, 0.4);
  for (int m = 0; m < 20; ++m) {
    SessionInput tick;
    tick.time = m * period;
    tick.measured = start;  // as measured; between planning updates it does not matter
    tick.plan = m == 0;
    tick.plan_from_speed = 0.0;
    const SessionUpdate u = m == 0 ? first : session.update(tick);
    const double at = (m + 1) * period;
    EXPECT_NEAR(u.command.speed, std::min(t.speed(), a * at), 1e-12) << "tick " << m;
    EXPECT_NEAR(u.command.yaw_rate, t.yaw_rate_at_time(at), 1e-12) << "tick " << m;
  }
}

// The largest distance of the driven path from the planned tentacle, over the tentacle's duration.
double driven_off_tentacle(const Tentacle& t, bool profile_commands, const RobotModelParams& model) {
  const double period = 1.0 / 30.0;
  DifferentialDriveSimulator chair(norma(), model);
  chair.reset_at_rest(t.start().pose);
  const std::vector<TentacleSample> samples = t.sample(0.005);
  double worst = 0.0;
  for (int m = 0; (m + 1) * period <= t.duration(); ++m) {
    const VelocityCommand command = profile_commands
                                        ? tentacle_command(t, (m + 1) * period)
                                        : VelocityCommand{t.speed(), t.yaw_rate_at_time(m * period)};
    chair.command(command);
    chair.advance(period);
    const Pose p = chair.state().pose;
    double nearest = INFINITY;
    for (const TentacleSample& s : samples)
      nearest = std::min(nearest, std::hypot(p.x - s.state.pose.x, p.y - s.state.pose.y));
    worst = std::max(worst, nearest);
  }
  return worst;
}

TEST(SpeedTransient, FromRestTheRealisticModelDrivesThePlannedTentacle) {
  // Evidence: from rest, the realistic model (noise off, its latency, lag and limits on) commanded the
  // speed-transient tentacle's profile stays within 2 cm of it; commanded as the thesis's tentacle,
  // (v_k, ω ramped at α), it leaves the thesis's modified tentacle by more, as it starts slower and so
  // turns tighter than planned.
  RobotModelParams model = documented_realistic_model();
  model.wheel_speed_noise = 0.0;
  const Planner on = open_planner(true), off = open_planner(false);
  const MotionState start{{5.0, 5.0, 0.0}, 0.0};
  const std::vector<Tentacle> transient = on.generate(start, 1.0, 0.0),
                              thesis = off.generate(start, 1.0, 0.0);
  double worst_transient = 0.0, worst_thesis = 0.0;
  for (const int j : {0, 10, 25, 40, 60, 80}) {
    worst_transient = std::max(worst_transient, driven_off_tentacle(transient[j], true, model));
    worst_thesis = std::max(worst_thesis, driven_off_tentacle(thesis[j], false, model));
  }
  EXPECT_LT(worst_transient, 0.02);
  EXPECT_GT(worst_thesis, 2.0 * worst_transient);
  RecordProperty("worst_transient_m", std::to_string(worst_transient));
  RecordProperty("worst_thesis_m", std::to_string(worst_thesis));
}

TEST(SpeedTransient, InClosedLoopTheCommandsRampAtTheLinearAccelerationAndTheChairArrivesUnharmed) {
  // Evidence, closed loop on the realistic model (noise on, 3 seeds): from rest, through obstacles, the
  // commands of the chosen and committed tentacles never rise faster than linear_acceleration, the chair
  // arrives and its footprint touches nothing; the thesis's tentacles command v_k at once.
  World world = empty_world(16.0, 10.0, 0.05);
  const auto map = test::prepare(test::with_shapes(
      world, {Circle{{6.0, 3.8}, 0.6}, Rectangle{{9.0, 8.0}, 1.0, 3.0, 0.3}, Circle{{11.5, 3.0}, 0.7}}));
  const CollisionChecker truth(map, norma());
  ClosedLoopParams loop;
  loop.time_limit = 80.0;
  const double period = 1.0 / loop.control_rate;
  for (const bool transient : {false, true}) {
    PlannerConfig config;
    config.speed_set = 1;
    config.pattern.length_scale = 0.2;
    config.arrival_tolerance = 0.5;
    config.heuristic = Heuristic::route;
    config.pivot_recovery = true;
    config.speed_transient = transient;
    config.linear_acceleration = 0.4;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      RobotModelParams model = documented_realistic_model();
      model.noise_seed = seed;
      config.footprint_margin = tracking_margin(norma(), model, loop, SpeedSet(config.pattern, 1).speed(),
                                                norma().footprint.circumscribed_radius());
      const Planner planner(map, norma(), config);
      std::vector<LoopTick> trace;
      const ClosedLoopResult r =
          drive_closed_loop(planner, truth, {{1.5, 5.0, 0.0}, 0.0}, {14.5, 5.0}, model, loop, &trace);
      EXPECT_EQ(r.outcome, LoopOutcome::arrived) << "seed " << seed << " transient " << transient;
      for (const auto& c : r.collision) EXPECT_FALSE(c) << "seed " << seed << " transient " << transient;
      double steepest = 0.0;  // the largest rise of the commanded speed in a tick [m/s^2]
      for (std::size_t n = 0; n < trace.size(); ++n)
        if (claims_safety(trace[n].sent)) {
          // Above both the last command and the speed that the robot's reference has (after a stop it may
          // still be moving).
          const double rise = (trace[n].command.speed - std::max(n > 0 ? trace[n - 1].command.speed : 0.0,
                                                                 trace[n].state.reference_speed)) /
                              period;
          steepest = std::max(steepest, rise);
        }
      if (transient)
        EXPECT_LE(steepest, config.linear_acceleration + 1e-9) << "seed " << seed;
      else
        EXPECT_GT(steepest, 5.0) << "seed " << seed;  // v_k = 0.63 m/s at the first tick
    }
  }
}

}  // namespace
}  // namespace tentacles
