#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>

#include "random_worlds.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/error.hpp"
#include "tentacles/experiment.hpp"
#include "tentacles/safety.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles/speed_set.hpp"

// The robot models behave like a chair (issue 11, point 3): a stop brakes both wheels along the current
// curvature, a start from rest reaches its speed through the limits, every limit of the realistic model's
// documented figures binds somewhere, Norma has a top speed, and a sweep's maps draw their own noise.

namespace tentacles {
namespace {

// Drives a robot cruising at `speed` along curvature `curvature` into a stop sent at t = 0, until it is at
// rest; returns how far its heading turned and how far its axle midpoint drove.
struct Stop {
  double rotation = 0.0;  // [rad]
  double distance = 0.0;  // along the path [m]
  double time = 0.0;      // until the wheels are still [s]
};

Stop brake(const Robot& robot, const RobotModelParams& model, double speed, double curvature) {
  DifferentialDriveSimulator sim(robot, model);
  sim.reset({{0.0, 0.0, 0.0}, speed * curvature}, speed);
  sim.command({0.0, 0.0});
  Stop stop;
  double heading = 0.0;  // unwrapped
  Pose last = sim.state().pose;
  constexpr double kStep = 1e-3;  // [s]
  while (stop.time < 60.0) {
    sim.advance(kStep);
    const RobotState& s = sim.state();
    double turn = s.pose.theta - last.theta;
    turn = std::remainder(turn, 2.0 * 3.14159265358979323846);
    heading += turn;
    stop.distance += std::hypot(s.pose.x - last.x, s.pose.y - last.y);
    last = s.pose;
    stop.time = s.time;
    if (s.left_wheel == 0.0 && s.right_wheel == 0.0) break;
    if (std::abs(s.left_wheel) < 1e-9 && std::abs(s.right_wheel) < 1e-9 && s.reference_speed == 0.0) break;
  }
  stop.rotation = heading;
  return stop;
}

// The stop test (issue 11, point 7). A robot cruising at v along curvature κ is sent a stop. Both wheels
// brake along κ, so the heading turns by exactly κ times the distance driven meanwhile, and that distance has
// a closed form:
//  - the latency L: the robot drives on at v for L, a distance v L;
//  - the braking: the reference speed falls at the constant b = min(max_deceleration, w / (1 + |κ| ℓ / 2))
//    (braking_limit(); α does not bind a stop) from v to 0, a distance v² / (2 b), while the reference yaw
//    rate follows κ times it;
//  - the motor lag τ: each wheel is the first-order lag of its reference, y' = (x - y) / τ, so ∫ y dt =
//    ∫ x dt + τ (y(0) - y(∞)) = ∫ x dt + τ y(0): the lag adds τ v. Both wheels lag alike and start in the
//    ratio of κ, so the curvature stays κ all along (the wheel limit never clips: the reference already
//    keeps the outer wheel within it, and a first-order lag never steepens a ramp).
// So |Δθ| = |κ| (v L + v² / (2 b) + v τ). The thesis model has no latency or lag and no linear or wheel limit
// at its defaults (b infinite): it stops at once and |Δθ| = 0. Before issue 11 the thesis model stopped the
// speed at once and spun in place by ω² / (2 α) with no distance at all: at set 0's tightest turn, 0.87 rad.
// The realistic model's noise is off here: the noise is a random curvature of its own, bounded by
// tracking_margin(), not by this closed form.
TEST(ChairStop, BrakingFromTheTightestTurnRotatesKappaTimesTheBrakingDistance) {
  const PlannerConfig config = chair_planner_config();
  int checked = 0;
  for (int k : {0, 1, 2}) {
    const SpeedSet set(config.pattern, k);
    const double v = set.speed(), kappa = set.curvature(0);  // the tightest tentacle
    for (double alpha : {0.1, 0.2, 0.3}) {
      Robot robot = norma();
      robot.rotational_acceleration = alpha;
      const RobotModelParams thesis;
      RobotModelParams realistic = documented_realistic_model();
      realistic.wheel_speed_noise = 0.0;
      for (const RobotModelParams& model : {thesis, realistic}) {
        const bool real = model.kind == RobotModelKind::realistic;
        const double b = braking_limit(robot, model, kappa);
        const double latency = real ? model.command_latency : 0.0;
        const double lag = real ? model.motor_time_constant : 0.0;
        const double distance = v * latency + v * v / (2.0 * b) + v * lag;
        const double bound = std::abs(kappa) * distance;
        const Stop stop = brake(robot, model, v, kappa);
        const std::string where = "set " + std::to_string(k) + ", alpha " + std::to_string(alpha) + ", " +
                                  std::string(to_string(model.kind));
        EXPECT_LE(std::abs(stop.rotation), bound * (1.0 + 1e-4) + 1e-9) << where;
        // The bound is the closed form itself, not slack (the lag's tail below 1e-9 m/s is cut off).
        EXPECT_GE(std::abs(stop.rotation), bound * (1.0 - 1e-3)) << where;
        EXPECT_NEAR(stop.distance, distance, 1e-3 * distance) << where;
        // Along the curvature: the rotation is κ times the distance, never a turn in place.
        EXPECT_NEAR(stop.rotation, kappa * stop.distance, 1e-3 * std::abs(stop.rotation)) << where;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 18);
}

// A start from rest reaches the commanded speed through the limits, not at t = 0, and then drives the
// commanded arc.
TEST(ChairStart, FromRestTheSpeedRisesWithinTheLimits) {
  RobotModelParams model = documented_realistic_model();
  model.wheel_speed_noise = 0.0;
  DifferentialDriveSimulator sim(norma(), model);
  sim.reset_at_rest({0.0, 0.0, 0.0});
  const double v = 1.0;
  sim.command({v, 0.0});
  sim.advance(model.command_latency);
  EXPECT_EQ(sim.state().speed, 0.0);  // not before the latency
  sim.advance(1.0);
  // 1 s at 0.5 m/s², lagged by τ: 0.5 (1 - τ (1 - e^(-1/τ))) m/s.
  const double tau = model.motor_time_constant;
  EXPECT_NEAR(sim.state().speed, 0.5 * (1.0 - tau * (1.0 - std::exp(-1.0 / tau))), 1e-3);
  sim.advance(3.0);
  EXPECT_NEAR(sim.state().speed, v, 1e-6);

  // The thesis model without limits starts a straight drive at once, and a turn at α / |κ|.
  DifferentialDriveSimulator thesis(Robot{}, RobotModelParams{});
  thesis.reset_at_rest({0.0, 0.0, 0.0});
  thesis.command({0.5, 0.25});  // κ = 0.5: 0.2 / 0.5 = 0.4 m/s²
  thesis.advance(0.5);
  EXPECT_NEAR(thesis.state().speed, 0.2, 1e-9);
  EXPECT_NEAR(thesis.state().yaw_rate, 0.1, 1e-9);
  thesis.advance(2.0);
  EXPECT_NEAR(thesis.state().speed, 0.5, 1e-12);
  EXPECT_NEAR(thesis.state().yaw_rate, 0.25, 1e-12);
}

// At the realistic model's documented figures (its noise aside), a start from rest, a turn and a stop make
// every limit bind at some instant, and none is ever exceeded: the acceleration on the straight start, α on
// the turn, the outer wheel's limit on the stop from a gentle curve (radius 7 m: the wheel limit, 1.02 m/s²
// over 1 + κ ℓ / 2, is below the 1 m/s² braking limit and α / κ), the braking limit on a straight stop.
TEST(ChairLimits, EveryDocumentedLimitBindsAndNoneIsExceeded) {
  const Robot robot = norma();
  RobotModelParams model = documented_realistic_model();
  model.wheel_speed_noise = 0.0;
  const double a = model.max_acceleration, b = model.max_deceleration, w = model.wheel_acceleration_limit;
  const double alpha = robot.rotational_acceleration, v = 1.0, kappa = 1.0 / 7.0;
  ASSERT_LT(w / (1.0 + kappa * robot.track_width / 2.0), std::min(b, alpha / kappa));
  DifferentialDriveSimulator sim(robot, model);
  sim.reset_at_rest({0.0, 0.0, 0.0});
  struct Peak {
    double most = 0.0;
    void see(double value) { most = std::max(most, std::abs(value)); }
  } speed_rise, speed_fall, yaw_slew, wheel, reference_rise, reference_fall, reference_slew;
  constexpr double h = 1e-3;  // [s]
  auto drive = [&](VelocityCommand command, double duration) {
    sim.command(command);
    for (double t = 0.0; t < duration - 1e-9; t += h) {
      const RobotState before = sim.state();
      sim.advance(h);
      const RobotState& after = sim.state();
      const double dv = (after.speed - before.speed) / h,
                   dv_ref = (after.reference_speed - before.reference_speed) / h;
      (dv > 0.0 ? speed_rise : speed_fall).see(dv);
      (dv_ref > 0.0 ? reference_rise : reference_fall).see(dv_ref);
      yaw_slew.see((after.yaw_rate - before.yaw_rate) / h);
      reference_slew.see((after.reference_yaw_rate - before.reference_yaw_rate) / h);
      wheel.see((after.left_wheel - before.left_wheel) / h);
      wheel.see((after.right_wheel - before.right_wheel) / h);
    }
  };
  drive({v, 0.0}, 4.0);  // a start from rest: the acceleration limit
  const double accelerated = reference_rise.most;
  drive({v, v * kappa}, 3.0);  // a turn onto a 7 m radius: α
  const double slewed = reference_slew.most;
  drive({0.0, 0.0}, 3.0);  // a stop from the curve: the outer wheel
  const double outer_wheel = wheel.most;
  const double curved_braking = reference_fall.most;
  drive({v, 0.0}, 4.0);
  drive({0.0, 0.0}, 3.0);  // a straight stop: the braking limit
  EXPECT_NEAR(accelerated, a, 1e-6);
  EXPECT_NEAR(slewed, alpha, 1e-6);
  EXPECT_NEAR(curved_braking, w / (1.0 + kappa * robot.track_width / 2.0), 1e-6);
  EXPECT_GT(outer_wheel, w * (1.0 - 1e-3));  // the lagged wheel reaches its limit's rate
  EXPECT_NEAR(reference_fall.most, b, 1e-6);
  // Never exceeded, by the reference or the lagging wheels.
  EXPECT_LE(reference_rise.most, a + 1e-9);
  EXPECT_LE(speed_rise.most, a + 1e-9);
  EXPECT_LE(reference_fall.most, b + 1e-9);
  EXPECT_LE(speed_fall.most, b + 1e-9);
  EXPECT_LE(reference_slew.most, alpha + 1e-9);
  EXPECT_LE(yaw_slew.most, alpha + 1e-9);
  EXPECT_LE(wheel.most, w + 1e-9);
}

// While the speed changes (a start from rest, a stop from a curve) the closed loop checks each decision along
// what the model, without its noise, drives from the measured state (drives_free), so tracking_margin() has
// only the noise to cover there: every footprint corner of the noisy robot stays within it of the noiseless
// one under the same commands over the loop's horizon (latency, lag and a decision's ticks).
TEST(ChairStart, TheNoiseDuringStartsAndStopsStaysWithinTheTrackingMargin) {
  std::mt19937_64 rng(21);
  const ClosedLoopParams loop;
  const Robot robot = norma();
  const double period = 1.0 / loop.control_rate;
  double worst_share = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Robot driven = robot;
    driven.rotational_acceleration = test::uniform(rng, 0.1, 0.3);
    RobotModelParams model = documented_realistic_model();
    model.noise_seed = rng();
    RobotModelParams noiseless = model;
    noiseless.wheel_speed_noise = 0.0;
    const double v = SpeedSet(chair_planner_config().pattern, trial % 3).speed();
    const double curvature = test::uniform(rng, -2.0, 2.0);
    const bool start = trial % 2 == 0;
    const MotionState state{{0.0, 0.0, test::uniform(rng, -3.0, 3.0)}, start ? 0.0 : v * curvature};
    DifferentialDriveSimulator real(driven, model), ideal(driven, noiseless);
    for (DifferentialDriveSimulator* s : {&real, &ideal}) {
      if (start)
        s->reset_at_rest(state.pose);
      else
        s->reset(state, v);
    }
    const VelocityCommand command = start ? VelocityCommand{v, v * curvature} : VelocityCommand{};
    const double horizon = model.command_latency + model.motor_time_constant + loop.ticks_per_replan * period;
    double worst = 0.0;
    for (int m = 0; m * period < horizon - 1e-9; ++m) {
      real.command(command);
      ideal.command(command);
      for (int k = 1; k <= 8; ++k) {
        const double t = (m + k / 8.0) * period;
        real.advance(t - real.state().time);
        ideal.advance(t - ideal.state().time);
        for (const Vec2& corner : robot.footprint.vertices)
          worst = std::max(worst,
                           norm(to_world(real.state().pose, corner) - to_world(ideal.state().pose, corner)));
      }
    }
    const double margin = tracking_margin(driven, model, loop, v, robot.footprint.circumscribed_radius());
    EXPECT_LE(worst, margin) << "trial " << trial;
    worst_share = std::max(worst_share, worst / margin);
  }
  EXPECT_GT(worst_share, 0.01);  // the noise moves the robot: not vacuous
}

TEST(ChairTopSpeed, NormaRefusesASpeedSetAboveTheC300sTopSpeed) {
  const auto map =
      std::make_shared<const CollisionMap>(std::make_shared<const World>(empty_world(10, 10, 0.1)));
  PlannerConfig config;
  EXPECT_NEAR(norma().top_speed, 7.0 / 3.6, 1e-12);
  for (int k = 0; k <= 15; ++k) {
    config.speed_set = k;
    const double v = SpeedSet(config.pattern, k).speed();
    if (v <= norma().top_speed) {
      EXPECT_NO_THROW({ const Planner planner(map, norma(), config); }) << "set " << k;
      continue;
    }
    try {
      const Planner planner(map, norma(), config);
      ADD_FAILURE() << "set " << k << " at " << v << " m/s was accepted for Norma";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("speed_set = " + std::to_string(k) + ": v_k = ", 0), 0u)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("m/s is above norma's top speed of 1.944 m/s"), std::string::npos)
          << e.what();
    }
    // The thesis's simulated chair has Norma's outline and no top speed.
    const Robot simulated = simulated_norma();
    EXPECT_EQ(simulated.footprint.vertices.size(), norma().footprint.vertices.size());
    EXPECT_EQ(simulated.track_width, norma().track_width);
    EXPECT_NO_THROW({ const Planner planner(map, simulated, config); }) << "set " << k;
  }
  config.speed_set = 4;
  try {
    const Planner planner(map, norma(), config);
    ADD_FAILURE();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "speed_set = 4: v_k = 2.246 m/s is above norma's top speed of 1.944 m/s");
  }
  Robot fast = norma();
  fast.top_speed = -1.0;
  EXPECT_THROW(validate(fast), InvalidArgument);
  fast.top_speed = 51.0;
  EXPECT_THROW(validate(fast), InvalidArgument);
}

// Every map of a sweep draws its own wheel noise from the sweep's seed, the map and the model's seed, the
// same for both methods and every set on it; the noise really drives the realistic runs.
TEST(SweepNoise, EveryMapDrawsItsOwnNoiseSeed) {
  SweepParams params;
  params.maps = 4;
  params.seed = 3;
  params.speed_sets = {0};
  params.jobs = 2;
  params.map.resolution = 0.25;
  params.map.obstacle_count = 4;
  params.planner.max_iterations = 8;
  params.planner.control_period = 1.0 / 30.0;
  params.model = documented_realistic_model();
  params.model.wheel_speed_noise = 0.02;
  params.model.noise_seed = 9;
  const std::vector<SweepRow> rows = run_sweep(params);
  ASSERT_EQ(rows.size(), 8u);
  std::set<std::uint64_t> seeds;
  for (const SweepRow& row : rows) {
    EXPECT_EQ(row.map_seed, sweep_map_seed(params.seed, row.map));
    EXPECT_EQ(row.noise_seed, sweep_noise_seed(row.map_seed, params.model.noise_seed));
    seeds.insert(row.noise_seed);
  }
  EXPECT_EQ(seeds.size(), 4u);  // one per map, shared by its two methods
  EXPECT_EQ(rows[0].noise_seed, rows[1].noise_seed);
  // Another model seed gives other noise, and so other deviations, on the same maps; the same one the same.
  EXPECT_EQ(run_sweep(params)[0].max_deviation, rows[0].max_deviation);
  params.model.noise_seed = 10;
  const std::vector<SweepRow> other = run_sweep(params);
  int differ = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_NE(other[i].noise_seed, rows[i].noise_seed);
    differ += other[i].max_deviation != rows[i].max_deviation;
  }
  EXPECT_GT(differ, 0);
}

}  // namespace
}  // namespace tentacles
