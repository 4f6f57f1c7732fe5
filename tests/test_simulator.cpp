#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "reference.hpp"
#include "tentacles/deviation.hpp"
#include "tentacles/execution.hpp"
#include "tentacles/experiment.hpp"
#include "tentacles/pattern.hpp"

namespace tentacles {
namespace {

double distance(const Pose& a, const Pose& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

TEST(Simulator, ConstantCommandsDriveExactArcs) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const double v = std::uniform_real_distribution<double>(0.1, 5.0)(rng);
    const double w = std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
    const Pose start{std::uniform_real_distribution<double>(-10, 10)(rng), 3.0,
                     std::uniform_real_distribution<double>(-3, 3)(rng)};
    for (RobotModelKind kind : {RobotModelKind::thesis, RobotModelKind::realistic}) {
      RobotModelParams params;
      params.kind = kind;
      DifferentialDriveSimulator sim(Robot{}, params);
      sim.reset({start, w}, v);
      for (int tick = 0; tick < 300; ++tick) {
        sim.command({v, w});
        sim.advance(1.0 / 30.0);
      }
      const Pose expected = test::circle_end(start, w / v, v * 10.0);
      // Closed form for the thesis model; 1 ms steps of second order for the realistic one.
      EXPECT_LT(distance(sim.state().pose, expected), kind == RobotModelKind::thesis ? 1e-9 : 1e-6);
      EXPECT_NEAR(sim.state().time, 10.0, 1e-9);
      EXPECT_NEAR(sim.state().left_wheel, v - w * 0.27, 1e-12);
      EXPECT_NEAR(sim.state().right_wheel, v + w * 0.27, 1e-12);
    }
  }
}

TEST(Simulator, YawRateSlewsAtAlphaTowardTheCommand) {
  RobotModelParams params;
  DifferentialDriveSimulator sim(Robot{}, params);
  sim.reset({{0.0, 0.0, 0.0}, 0.0}, 1.0);
  sim.command({1.0, 0.5});
  sim.advance(1.0);
  EXPECT_NEAR(sim.state().yaw_rate, 0.2, 1e-12);  // α = 0.2 rad/s^2 for 1 s
  sim.advance(2.0);
  EXPECT_NEAR(sim.state().yaw_rate, 0.5, 1e-12);  // reached after 2.5 s, then held
  // The same as a modified tentacle from ω0 = 0 toward κ = 0.5 / 1.
  const Tentacle t(Method::modified, {{0.0, 0.0, 0.0}, 0.0}, TentacleSpec{-1, 1.0, 0.5, 3.0, 0.2});
  EXPECT_LT(distance(sim.state().pose, t.end().pose), 1e-12);
}

TEST(Simulator, SeededNoiseReproducesExactly) {
  RobotModelParams params;
  params.kind = RobotModelKind::realistic;
  params.wheel_speed_noise = 0.02;
  params.motor_time_constant = 0.1;
  params.command_latency = 0.1;
  params.wheel_acceleration_limit = 0.5;
  auto run = [&](std::uint64_t seed) {
    params.noise_seed = seed;
    DifferentialDriveSimulator sim(Robot{}, params);
    sim.reset({{1.0, 2.0, 0.3}, 0.0}, 0.25);
    for (int tick = 0; tick < 200; ++tick) {
      sim.command({0.25, tick < 100 ? 0.2 : -0.1});
      sim.advance(1.0 / 30.0);
    }
    return sim.state();
  };
  const RobotState a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a.pose.x, b.pose.x);
  EXPECT_EQ(a.pose.y, b.pose.y);
  EXPECT_EQ(a.pose.theta, b.pose.theta);
  EXPECT_EQ(a.left_wheel, b.left_wheel);
  EXPECT_GT(distance(a.pose, c.pose), 1e-4);
}

TEST(Simulator, LatencyDelaysTheCommand) {
  RobotModelParams params;
  params.kind = RobotModelKind::realistic;
  params.command_latency = 0.5;
  DifferentialDriveSimulator sim(Robot{}, params);
  sim.reset({{0.0, 0.0, 0.0}, 0.0}, 1.0);
  sim.command({1.0, 1.0});
  sim.advance(0.5);
  EXPECT_NEAR(sim.state().yaw_rate, 0.0, 1e-12);
  sim.advance(0.5);
  EXPECT_NEAR(sim.state().yaw_rate, 0.1, 1e-9);  // ramping at α for the 0.5 s since it took effect
}

std::shared_ptr<const CollisionMap> random_map(std::uint64_t seed, double resolution) {
  RandomMapParams params;
  params.resolution = resolution;
  params.seed = seed;
  return std::make_shared<const CollisionMap>(
      std::make_shared<const World>(random_obstacle_world(params, {{20.0, 25.0}, {65.0, 55.0}})));
}

// The path error (cross track) that measure_deviation finds through its hash grid of chords is the distance
// to the nearest chord of the 2 cm polyline, as every chord gives it by brute force: for true points on the
// path, near it, and up to 300 m away, where the ring search gives way to every chord.
TEST(Execution, CrossTrackIsTheBruteForceDistanceToThePlannedPolyline) {
  std::mt19937_64 rng(23);
  int far = 0, compared = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto map = random_map(seed * 7, 0.25);
    PlannerConfig config;
    config.speed_set = static_cast<int>(seed % 3) * 4;
    const Planner planner(map, point_robot(), config);
    const MotionState start{{20.0, 25.0, 0.6}, 0.0};
    const PlanResult plan = planner.plan(start, {65.0, 55.0});
    if (plan.segments.empty()) continue;
    std::vector<Vec2> polyline;
    for (const PathPoint& p : path_points(plan, start, 0.02)) polyline.push_back({p.x, p.y});
    Execution execution;
    const double end = plan.duration();
    const int ticks = 400;
    for (int i = 0; i < ticks; ++i) {
      const double t = end * i / ticks;
      const MotionState on = planned_state_at(plan, start, t);
      const double reach = i % 4 == 0 ? 0.0 : i % 4 == 1 ? 0.5 : i % 4 == 2 ? 20.0 : 300.0;
      const double angle = std::uniform_real_distribution<double>(-3.2, 3.2)(rng);
      const double r = std::uniform_real_distribution<double>(0.0, 1.0)(rng) * reach;
      execution.ticks.push_back({t, {on.pose.x + r * std::cos(angle), on.pose.y + r * std::sin(angle), 0.0}});
    }
    const Deviation d = measure_deviation(plan, start, execution);
    ASSERT_EQ(d.cross_track.size(), execution.ticks.size());
    for (std::size_t i = 0; i < d.cross_track.size(); ++i) {
      const Vec2 p{execution.ticks[i].pose.x, execution.ticks[i].pose.y};
      double brute = INFINITY;
      for (std::size_t k = 0; k + 1 < polyline.size(); ++k)
        brute = std::min(brute, distance_to_segment(p, polyline[k], polyline[k + 1]));
      ASSERT_NEAR(d.cross_track[i], brute, 1e-12) << "seed " << seed << ", tick " << i;
      far += brute > 50.0;
      ++compared;
    }
  }
  EXPECT_GT(compared, 1500);
  EXPECT_GT(far, 100);  // the fallback to every chord was exercised
}

// Bound for the modified method under the thesis model. The planner rounds every length to whole control
// periods (L = v n Δt), so each command lasts exactly its tentacle's duration, and within a tick the
// simulator integrates the same equations (yaw rate ramping at α toward ω_j, then holding) in the same closed
// form as the tentacle. The two differ only by floating-point rounding, about 1e-16 relative per operation:
// over N ≤ 1e5 ticks of paths shorter than 1e3 m that is below N · 1e-15 · 1e3 m = 1e-7 m. We assert 1e-6 m.
TEST(Execution, ModifiedPlansAreDrivenExactlyUnderTheThesisModel) {
  constexpr double kBound = 1e-6;
  for (int k : {0, 4, 8, 12}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const auto map = random_map(seed * 31 + k, 0.25);
      PlannerConfig config;
      config.speed_set = k;
      config.control_period = 1.0 / 30.0;
      const Planner planner(map, point_robot(), config);
      const MotionState start{{20.0, 25.0, 0.6}, 0.0};
      const PlanResult plan = planner.plan(start, {65.0, 55.0});
      if (plan.segments.empty()) continue;
      DifferentialDriveSimulator sim(Robot{}, RobotModelParams{});
      const Execution execution = execute_open_loop(plan, start, sim, ExecutionParams{});
      const Deviation d = measure_deviation(plan, start, execution);
      ASSERT_FALSE(d.time_aligned.empty());
      EXPECT_LT(d.max_time_aligned, kBound) << "set " << k << " seed " << seed;
      EXPECT_LT(d.max_cross_track, kBound + 0.02 * 0.02) << "the chord of a 2 cm polyline sags by < 0.4 mm";
    }
  }
}

// α has one owner, the Robot: the planner's tentacles and plan_and_drive's simulator both take it from the
// planner's robot, so the thesis model drives a modified chain exactly at any α (the consistency check above,
// now at α far from the default), while a model at another α (the old hand copy gone wrong) does not.
TEST(Experiment, ThePlannerAndTheModelTakeAlphaFromTheRobot) {
  for (double alpha : {0.05, 0.35}) {
    Robot robot = point_robot();
    robot.rotational_acceleration = alpha;
    PlannerConfig config;
    config.speed_set = 4;
    config.control_period = 1.0 / 30.0;
    const Planner planner(random_map(17, 0.25), robot, config);
    const MotionState start{{20.0, 25.0, 0.6}, 0.3};
    const tentacles::Run run =
        plan_and_drive(planner, start, {65.0, 55.0}, RobotModelParams{}, ExecutionParams{});
    ASSERT_GT(run.plan.segments.size(), 2u) << "alpha " << alpha;
    for (const Segment& segment : run.plan.segments)
      EXPECT_EQ(segment.tentacle.rotational_acceleration(), alpha);
    EXPECT_LT(run.deviation.max_time_aligned, 1e-6) << "alpha " << alpha;
    DifferentialDriveSimulator other(point_robot(), RobotModelParams{});  // α = 0.2
    const Execution execution = execute_open_loop(run.plan, start, other, ExecutionParams{});
    EXPECT_GT(measure_deviation(run.plan, start, execution).max_time_aligned, 1e-3) << "alpha " << alpha;
  }
}

// The sub-step rule: the fewest poses per tick that keep each step of the recorded path within half a cell,
// checked against its definition over random speeds, rates and cells.
TEST(Experiment, CellSubstepsAreTheFewestThatKeepEveryStepWithinHalfACell) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 10000; ++trial) {
    const double speed = std::uniform_real_distribution<double>(0.0, 50.0)(rng);
    const double rate = std::uniform_real_distribution<double>(1.0, 1000.0)(rng);
    const double cell = std::uniform_real_distribution<double>(0.001, 1.0)(rng);
    const double n = cell_substeps(speed, rate, cell);
    ASSERT_EQ(n, std::floor(n));
    ASSERT_GE(n, 1.0);
    const double step = speed / rate;  // driven in a tick [m]
    EXPECT_LE(step / n, 0.5 * cell * (1.0 + 1e-12)) << trial;
    if (n > 1.0) EXPECT_GT(step / (n - 1.0), 0.5 * cell) << trial;
  }
  EXPECT_EQ(cell_substeps(0.0, 30.0, 0.02), 1.0);
  EXPECT_EQ(cell_substeps(4.9, 30.0, 0.02), 17.0);  // the demo's set 8 on its 2 cm map
  EXPECT_TRUE(std::isnan(cell_substeps(NAN, 30.0, 0.02)));
}

// Thesis Fig. 2.2: classic tentacle 0, then 68, in set 0, driven by a robot whose yaw rate slews at α. The
// true path is computed here independently: the first arc is driven exactly (the robot already turns at ω_0),
// the second starts with the yaw rate ramping from ω_0 to ω_68, integrated with RK4; the plan is two circles
// in closed form.
TEST(Execution, ClassicDeviationOnTwoChainedTentaclesMatchesAnIndependentCalculation) {
  const PatternParams params;
  const SpeedSet set(params, 0);
  const double v = set.speed(), w0 = set.yaw_rate(0), w68 = set.yaw_rate(68);
  const MotionState start{{0.0, 0.0, 0.0}, w0};
  PlanResult plan;
  const Tentacle first(Method::classic, start, tentacle_spec(set, 0, Robot{}.rotational_acceleration));
  const Tentacle second(Method::classic, first.end(),
                        tentacle_spec(set, 68, Robot{}.rotational_acceleration));
  plan.segments.push_back({first, first.length(), 1.0, 0});
  plan.segments.push_back({second, second.length(), 1.0, 0});

  DifferentialDriveSimulator sim(Robot{}, RobotModelParams{});
  const Execution execution = execute_open_loop(plan, start, sim, ExecutionParams{});
  const Deviation d = measure_deviation(plan, start, execution);

  const double dt = 1.0 / 30.0, t1 = first.length() / v, t_end = t1 + second.length() / v;
  const Pose first_end = test::circle_end(start.pose, w0 / v, first.length());
  double expected_max = 0.0;
  std::size_t ticks = 0;
  Pose driven = first_end;
  double previous_t = t1;
  for (int n = 0; n * dt <= t_end + 1e-9; ++n, ++ticks) {
    const double t = n * dt;
    Pose planned;
    if (t <= t1) {
      planned = driven = test::circle_end(start.pose, w0 / v, v * t);
      if (t + dt > t1) driven = first_end;
    } else {
      planned = test::circle_end(first_end, w68 / v, v * (t - t1));
      // On from the previous tick: the yaw rate there is ω_0 ramped at α toward ω_68 for (previous_t − t1) s.
      const double ramped = std::max(w68, w0 - 0.2 * (previous_t - t1));
      driven = test::integrate_reference({driven, v, ramped, w68, 0.2, t - previous_t}, 20000.0);
      previous_t = t;
    }
    expected_max = std::max(expected_max, distance(planned, driven));
  }
  ASSERT_EQ(d.time_aligned.size(), ticks);
  EXPECT_NEAR(d.max_time_aligned, expected_max, 1e-6);
  EXPECT_GT(d.max_time_aligned, 0.1);  // the classic method really does stray: here by about a metre
}

TEST(Execution, ModifiedDeviatesLessThanClassicAtEverySpeedSet) {
  for (int k = 0; k <= 15; ++k) {
    double sum[2] = {0.0, 0.0};
    int runs = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const auto map = random_map(1000 + seed * 16 + k, 0.25);
      const MotionState start{{20.0, 25.0, 0.6}, 0.0};
      double deviation[2];
      bool both = true;
      for (Method method : {Method::modified, Method::classic}) {
        PlannerConfig config;
        config.speed_set = k;
        config.method = method;
        config.max_iterations = 20;
        config.control_period = 1.0 / 30.0;
        const PlanResult plan = Planner(map, point_robot(), config).plan(start, {65.0, 55.0});
        if (plan.segments.empty()) both = false;
        DifferentialDriveSimulator sim(Robot{}, RobotModelParams{});
        const Execution execution = execute_open_loop(plan, start, sim, ExecutionParams{});
        deviation[method == Method::classic] = measure_deviation(plan, start, execution).max_time_aligned;
      }
      if (!both) continue;
      sum[0] += deviation[0];
      sum[1] += deviation[1];
      ++runs;
    }
    ASSERT_GT(runs, 0) << "set " << k;
    if (k == 15) {
      // Every tentacle of the top set is straight: there is nothing to ramp, and both are exact.
      EXPECT_LT(sum[0], 1e-6);
      EXPECT_LT(sum[1], 1e-6);
    } else {
      EXPECT_LT(sum[0], sum[1]) << "set " << k;
      EXPECT_LT(sum[0] / runs, 1e-6) << "set " << k;
    }
  }
}

}  // namespace
}  // namespace tentacles
