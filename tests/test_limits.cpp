// The library's ranges (tentacles/limits.hpp, docs/limits.md): each is accepted at its edges and refused
// beyond them with a message naming the field and the value; the work they bound is counted at those edges.

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <string>

#include "reference.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/error.hpp"
#include "tentacles/execution.hpp"
#include "tentacles/experiment.hpp"
#include "tentacles/limits.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/safety.hpp"

namespace tentacles {
namespace {

double any_yaw_rate(std::mt19937_64& rng) {
  return std::uniform_real_distribution<double>(-kMaxYawRate, kMaxYawRate)(rng);
}

double any_heading(std::mt19937_64& rng) {
  return std::uniform_real_distribution<double>(-std::numbers::pi, std::numbers::pi)(rng);
}

std::shared_ptr<const CollisionMap> empty_map(double width, double height, double resolution) {
  return std::make_shared<const CollisionMap>(
      std::make_shared<const World>(empty_world(width, height, resolution)));
}

// `check(value)` must accept `edge` and refuse `beyond` with exactly `message`.
struct RangeCase {
  std::string name;
  std::function<void(double)> check;
  double edge;
  double beyond;
  std::string message;
};

void expect_range(const RangeCase& c) {
  EXPECT_NO_THROW(c.check(c.edge)) << c.name << " at " << c.edge;
  try {
    c.check(c.beyond);
    ADD_FAILURE() << c.name << " accepted " << c.beyond;
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), c.message) << c.name;
  }
}

// Sets one field of a default S, then validates it.
template <typename S, typename T>
std::function<void(double)> field_of(T S::*field) {
  return [field](double value) {
    S params;
    params.*field = static_cast<T>(value);
    validate(params);
  };
}

TEST(Limits, PlannerAndPatternRangesAcceptTheirEdgesAndRefuseBeyond) {
  const double int_max = INT_MAX;
  for (const RangeCase& c : {
           RangeCase{"control_period", field_of(&PlannerConfig::control_period), 1.0, 1e300,
                     "control_period = 1e+300: must be 0 (off) or in [0.001, 1] s"},
           RangeCase{"control_period low", field_of(&PlannerConfig::control_period), 0.001, 1e-9,
                     "control_period = 1e-09: must be 0 (off) or in [0.001, 1] s"},
           RangeCase{"arrival_tolerance", field_of(&PlannerConfig::arrival_tolerance), 100.0, 1e300,
                     "arrival_tolerance = 1e+300: must be in (0, 100] m"},
           RangeCase{"sigma", field_of(&PlannerConfig::sigma), 0.01, 0.001,
                     "sigma = 0.001: must be in [0.01, 1]"},
           RangeCase{"goal_weight", field_of(&PlannerConfig::goal_weight), 1e6, 1e7,
                     "goal_weight = 10000000: must be in [0, 1000000] 1/m"},
           RangeCase{"max_iterations", field_of(&PlannerConfig::max_iterations), 10000, int_max,
                     "max_iterations = 2147483647: must be in 1..10000"},
           RangeCase{"progress_window", field_of(&PlannerConfig::progress_window), 10000, 10001,
                     "progress_window = 10001: must be in 1..10000"},
           RangeCase{"min_progress", field_of(&PlannerConfig::min_progress), 1000.0, 1e300,
                     "min_progress = 1e+300: must be in [0, 1000] m"},
           RangeCase{"end_speed", field_of(&PatternParams::end_speed), 50.0, 50.5,
                     "end_speed = 50.5: must be in (0, 50] m/s"},
           RangeCase{"rotational_acceleration", field_of(&Robot::rotational_acceleration), 0.01, 0.005,
                     "robot.rotational_acceleration = 0.005: must be in [0.01, 100] rad/s^2"},
           RangeCase{"rotational_acceleration high", field_of(&Robot::rotational_acceleration), 100.0, 1e4,
                     "robot.rotational_acceleration = 10000: must be in [0.01, 100] rad/s^2"},
           RangeCase{"tentacles_per_set", field_of(&PatternParams::tentacles_per_set), 201, 203,
                     "tentacles_per_set = 203: must be odd and in 1..201"},
           RangeCase{"speed_set_count", field_of(&PatternParams::speed_set_count), 100, int_max,
                     "speed_set_count = 2147483647: must be in 1..100"},
           RangeCase{
               "speed_scale", field_of(&PatternParams::speed_scale), 5.0, 5.1,
               "speed_scale = 5.1: must be such that the speed sets' speeds, 1.275 to 51 m/s here, lie in "
               "[0.01, 50] m/s"},
           RangeCase{
               "length_scale", field_of(&PatternParams::length_scale), 16.0, 17.0,
               "length_scale = 17: must be such that the longest tentacle, 1045.5 m here, is at most 1000 m"},
       })
    expect_range(c);
  // What the chosen set implies: its tightest tentacle at zoom sigma (set 15 is straight, so take set 0 with
  // a wide sweep), and its longest tentacle in whole control periods.
  PlannerConfig config;
  config.pattern.sweep_angle = 2.0 * std::numbers::pi;
  config.sigma = 0.01;
  EXPECT_THROW(validate(config), InvalidArgument);
  config.sigma = 0.04;
  EXPECT_NO_THROW(validate(config));
  // The top set at 48 m/s with its straight tentacle 990 m long: 21 periods of 48 m make 1008 m.
  config = PlannerConfig{};
  config.pattern.speed_scale = 4.8;
  config.pattern.length_scale = 990.0 / 61.5;
  config.speed_set = 15;
  config.control_period = 1.0;
  EXPECT_THROW(validate(config), InvalidArgument);
  config.control_period = 0.0;
  EXPECT_NO_THROW(validate(config));
}

TEST(Limits, MotionRobotAndModelRangesAcceptTheirEdgesAndRefuseBeyond) {
  auto tentacle = [](const MotionState& start, TentacleSpec spec) {
    Tentacle(Method::modified, start, spec);
  };
  for (const RangeCase& c : {
           RangeCase{"start yaw rate",
                     [&](double w) {
                       tentacle({{}, w}, {0, 1.0, 0.0, 5.0, 0.2});
                     },
                     -10.0, 1e4, "start.yaw_rate = 10000: must be in [-10, 10] rad/s"},
           RangeCase{"start x",
                     [&](double x) {
                       tentacle({{x, 0.0, 0.0}, 0.0}, {0, 1.0, 0.0, 5.0, 0.2});
                     },
                     1e8, 1.5e8, "start.x = 150000000: must be in [-100000000, 100000000] m"},
           RangeCase{"speed",
                     [&](double v) {
                       tentacle({}, {0, v, 0.0, 5.0, 0.2});
                     },
                     50.0, 1e300, "speed = 1e+300: must be in [0.01, 50] m/s"},
           RangeCase{"slow speed",
                     [&](double v) {
                       tentacle({}, {0, v, 0.0, 5.0, 0.2});
                     },
                     0.01, 0.001, "speed = 0.001: must be in [0.01, 50] m/s"},
           RangeCase{
               "curvature",
               [&](double k) {
                 tentacle({}, {0, 0.5, k, 5.0, 0.2});
               },
               20.0, 21.0,
               "curvature = 21: must be in [-20, 20] 1/m, a steady yaw rate of at most 10 rad/s at 0.5 m/s"},
           RangeCase{"length",
                     [&](double l) {
                       tentacle({}, {0, 1.0, 0.0, l, 0.2});
                     },
                     1000.0, 1000.5, "length = 1000.5: must be in (0, 1000] m"},
           RangeCase{"track_width", field_of(&Robot::track_width), 10.0, 11.0,
                     "robot.track_width = 11: must be in [0.01, 10] m"},
           RangeCase{"command_latency", field_of(&RobotModelParams::command_latency), 10.0, 1e300,
                     "command_latency = 1e+300: must be in [0, 10] s"},
           RangeCase{"wheel_speed_noise", field_of(&RobotModelParams::wheel_speed_noise), 10.0, 11.0,
                     "wheel_speed_noise = 11: must be in [0, 10] m/s"},
           RangeCase{"control_rate", field_of(&ExecutionParams::control_rate), 1.0, 1e-9,
                     "control_rate = 1e-09: must be in [1, 1000] Hz"},
           RangeCase{"substeps", field_of(&ExecutionParams::substeps), 100000, 100001,
                     "substeps = 100001: must be in 1..100000"},
           RangeCase{"footprint vertex",
                     [](double x) {
                       Robot robot = norma();
                       robot.footprint.vertices[1].x = x;
                       robot.footprint.vertices[2].x = x;
                       validate(robot);
                     },
                     50.0, 51.0, "robot.footprint[1].x = 51: must be in [-50, 50] m"},
           RangeCase{"footprint vertices",
                     [](double n) {
                       Robot robot = norma();
                       robot.footprint.vertices.clear();
                       for (int i = 0; i < n; ++i) {
                         const double a = 2.0 * std::numbers::pi * i / n;
                         robot.footprint.vertices.push_back({0.5 * std::cos(a), 0.5 * std::sin(a)});
                       }
                       validate(robot);
                     },
                     64, 65, "robot.footprint vertices = 65: must be 0 (a point robot) or in 3..64"},
           RangeCase{"advance",
                     [](double duration) {
                       DifferentialDriveSimulator simulator(Robot{}, RobotModelParams{});
                       simulator.advance(duration);
                     },
                     10.0, 10.5, "duration = 10.5: must be in [0, 10] s"},
           RangeCase{"command yaw rate",
                     [](double w) {
                       DifferentialDriveSimulator simulator(Robot{}, RobotModelParams{});
                       simulator.command({1.0, w});
                     },
                     10.0, 1e4, "command.yaw_rate = 10000: must be in [-10, 10] rad/s"},
       })
    expect_range(c);
}

TEST(Limits, MapRangesNameTheRealProblem) {
  for (const RangeCase& c : {
           RangeCase{"resolution", [](double r) { empty_world(1.0, 1.0, r); }, 0.001, 1e-300,
                     "resolution = 1e-300: must be in [0.001, 10] m/cell"},
           RangeCase{
               "random map cells",
               [](double side) {
                 RandomMapParams params;
                 params.width = params.height = side;
                 params.resolution = 0.001;
                 validate(params);
               },
               31.6, 1e5,
               "cells = 1e+16: must be at most 1000000000 (100000000 x 100000000 cells of 0.001 m for 100000 "
               "x 100000 m)"},
           RangeCase{"grid cells",
                     [](double width) {
                       OccupancyGrid(GridInfo{static_cast<int>(width), 1, 0.02, {}});
                     },
                     1e6, INT_MAX, "cells = 2147483647: must be at most 1000000000 (2147483647 x 1 cells)"},
           RangeCase{"map corner",
                     [](double x) {
                       OccupancyGrid(GridInfo{10, 10, 1.0, {x, 0.0, 0.0}});
                     },
                     1e8 - 10.0, 1e9, "origin.x = 1000000000: must be in [-100000000, 100000000] m"},
           RangeCase{"random obstacles", field_of(&RandomMapParams::obstacle_count), 1000, INT_MAX,
                     "obstacles = 2147483647: must be in 0..1000"},
           RangeCase{"shape size",
                     [](double length) {
                       OccupancyGrid grid(GridInfo{10, 10, 1.0, {}});
                       rasterize(grid, Rectangle{{5.0, 5.0}, length, 1.0, 0.3});
                     },
                     1e9, 1e300, "shape.length = 1e+300: must be in [0, 1000000000] m"},
       })
    expect_range(c);
  // The corner of a map that starts in range but reaches out of it.
  EXPECT_THROW(OccupancyGrid(GridInfo{100, 10, 1.0, {1e8 - 10.0, 0.0, 0.0}}), InvalidArgument);
  try {
    empty_world(1e5, 1e5, 0.001);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "map cells = 1e+16: must be at most 1000000000 (100000000 x 100000000 cells of 0.001 m for "
                 "100000 x 100000 m)");
  }
}

TEST(Limits, SweepRunsAndValuesAreChecked) {
  SweepParams params;
  params.maps = INT_MAX;
  try {
    run_sweep(params);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "maps = 2147483647: must be in 1..100000");
  }
  params.maps = 100000;
  params.speed_sets = {0, 1, 2, 3, 4, 5};
  try {
    run_sweep(params);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "runs = 1200000: must be at most 1000000 (maps x speed sets x 2 methods)");
  }
  EXPECT_THROW(spread({1.0, std::nan(""), 2.0}), InvalidArgument);
}

// The shortest decimal text that reads back as `value`, as the library's messages print it.
std::string shortest(double value) {
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

// The safety experiment's realistic model with another wheel noise, and Norma at α = 0.1 rad/s².
RobotModelParams noisy(double wheel_speed_noise) {
  RobotModelParams model = documented_realistic_model();
  model.wheel_speed_noise = wheel_speed_noise;
  return model;
}
Robot slow_norma() {
  Robot robot = norma();
  robot.rotational_acceleration = 0.1;
  return robot;
}

TEST(Limits, ClosedLoopAndSafetyRangesAcceptTheirEdgesAndRefuseBeyond) {
  const double int_max = INT_MAX;
  auto safety = [](auto change) {
    return [change](double value) {
      SafetyParams params;
      params.cases = 1;
      params.speed_sets = {0};
      change(params, value);
      validate(params);
    };
  };
  for (const RangeCase& c : {
           RangeCase{"control_rate", field_of(&ClosedLoopParams::control_rate), 1000.0, 1001.0,
                     "control_rate = 1001: must be in [1, 1000] Hz"},
           RangeCase{"control_rate low", field_of(&ClosedLoopParams::control_rate), 1.0, 0.5,
                     "control_rate = 0.5: must be in [1, 1000] Hz"},
           RangeCase{"ticks_per_replan", field_of(&ClosedLoopParams::ticks_per_replan), 1000, int_max,
                     "ticks_per_replan = 2147483647: must be in 1..1000"},
           RangeCase{"progress_timeout", field_of(&ClosedLoopParams::progress_timeout), 1e4, 1e300,
                     "progress_timeout = 1e+300: must be in (0, 10000] s"},
           RangeCase{"time_limit", field_of(&ClosedLoopParams::time_limit), 1e4, 0.0,
                     "time_limit = 0: must be in (0, 10000] s"},
           RangeCase{"clearance_limit", field_of(&ClosedLoopParams::clearance_limit), 10.0, 10.5,
                     "clearance_limit = 10.5: must be in (0, 10] m"},
           RangeCase{"min_side", field_of(&SafetyMapParams::min_side), 20.0, std::nan(""),
                     "min_side = nan: must be in (0, 1000] m"},
           RangeCase{"max_side", field_of(&SafetyMapParams::max_side), 1000.0, 1000.5,
                     "max_side = 1000.5: must be in [20, 1000] m"},
           RangeCase{"resolution", field_of(&SafetyMapParams::resolution), 0.001, 0.0005,
                     "resolution = 0.0005: must be in [0.001, 10] m/cell"},
           RangeCase{"max_obstacles", field_of(&SafetyMapParams::max_obstacles), 1000, 1001,
                     "max_obstacles = 1001: must be in 8..1000"},
           RangeCase{"max_walls", field_of(&SafetyMapParams::max_walls), 100, -1,
                     "max_walls = -1: must be in 0..100"},
           RangeCase{"max_goal_distance", field_of(&SafetyMapParams::max_goal_distance), 16.99, 17.0,
                     "max_goal_distance = 17: must be < min_side - 2 edge_margin = 17 m"},
           RangeCase{"cases", safety([](SafetyParams&p, double v) { p.cases = static_cast<int>(v); }), 100000,
                     100001, "cases = 100001: must be in 1..100000"},
           RangeCase{"jobs", safety([](SafetyParams&p, double v) { p.jobs = static_cast<int>(v); }), 256, 257,
                     "jobs = 257: must be in 1..256"},
           RangeCase{"max_alpha", safety([](SafetyParams&p, double v) { p.max_alpha = v; }), 100.0, 0.05,
                     "max_alpha = 0.05: must be in [0.1, 100] rad/s^2"},
           // Every planner a run would build is built first: here the realistic model's tracking margin, 6
           // standard deviations of a 9 m/s wheel noise over 0.25 s, is more than inflate() takes.
           RangeCase{"wheel noise",
                     safety([](SafetyParams&p, double v) { p.models[1].params.wheel_speed_noise = v; }), 0.1,
                     9.0,
                     "speed set 0, modified, model realistic, robot norma, alpha 0.1: margin = " +
                         shortest(tracking_margin(slow_norma(), noisy(9.0), ClosedLoopParams{}, 0.25,
                                                  norma().footprint.circumscribed_radius())) +
                         ": must be in [0, 50] m"},
       })
    expect_range(c);
  // The largest map's cells.
  SafetyMapParams map;
  map.max_side = 1000.0;
  map.resolution = 0.01;
  EXPECT_THROW(validate(map), InvalidArgument);
  // Runs, and each method, model and robot once.
  SafetyParams params;
  params.cases = 100000;
  params.robots = {norma(), point_robot()};
  EXPECT_NO_THROW(validate(params));
  params.models.push_back({"noisier", params.models[1].params});
  params.models.back().params.wheel_speed_noise = 0.01;
  try {
    validate(params);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "runs = 1200000: must be at most 1000000 (cases x methods x models x robots)");
  }
  params.cases = 1;
  params.models.back().name = "thesis";
  try {
    validate(params);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "models: must name each once (thesis twice)");
  }
}

// The model's range bounds the transient to 2 ω_max / α_min = 2000 s and its phase to (ω_max + √α_min) 2000 s
// = 20,200 rad: 40,400 panels. Every corner of the range stays at or under that, and the worst one reaches
// it.
TEST(Limits, ClothoidPanelsStayUnderTheCapAtEveryCornerOfTheRange) {
  const int bound = static_cast<int>(std::ceil((kMaxYawRate + std::sqrt(kMinRotationalAcceleration)) * 2.0 *
                                               kMaxYawRate / kMinRotationalAcceleration / 0.5));
  ASSERT_EQ(bound, 40400);
  ASSERT_LE(bound, kMaxQuadraturePanels);
  int most = 0;
  for (double v : {kMinSpeed, 0.5, 5.0, kMaxSpeed})
    for (double alpha : {kMinRotationalAcceleration, 0.1, 1.0, kMaxRotationalAcceleration})
      for (double w0 : {-kMaxYawRate, 0.0, kMaxYawRate})
        for (double wj : {-kMaxYawRate, 0.0, kMaxYawRate}) {
          const Tentacle t(Method::modified, {{}, w0}, {0, v, wj / v, kMaxTentacleLength, alpha});
          const double k0 = w0 / v, rate = (wj > w0 ? alpha : -alpha) / (v * v);
          const int panels = w0 == wj ? 0 : clothoid_panels(k0, rate, t.transient_length());
          EXPECT_LE(panels, bound) << v << " " << alpha << " " << w0 << " " << wj;
          most = std::max(most, panels);
        }
  EXPECT_EQ(most, bound);
  // Beyond the cap, advance() refuses rather than lose accuracy.
  EXPECT_EQ(clothoid_panels(1e4, 1.0, 10.0), kMaxQuadraturePanels + 1);
  EXPECT_THROW(advance({}, 1e4, 1.0, 10.0), InvalidArgument);
  EXPECT_EQ(clothoid_panels(1.0, 0.0, 1e9), 0);  // a circle is closed form
}

// A modified tentacle's end, independently: the transient by Boole's rule in time (its heading in closed
// form), then the steady circle in closed form; `per_second` intervals a second of transient.
Pose reference_end(const test::ReferenceCase& c, double per_second) {
  const double ramp = std::abs(c.yaw_rate_target - c.yaw_rate0) / c.alpha;
  const double transient = std::min(ramp, c.duration);
  const double slope = c.yaw_rate_target > c.yaw_rate0 ? c.alpha : -c.alpha;
  const long intervals = 4 * static_cast<long>(std::ceil(transient * per_second / 4.0));
  const Pose end = test::integrate_in_time(c.start, c.speed, c.yaw_rate0, slope, transient, intervals);
  if (c.duration <= transient) return end;
  return test::circle_end(end, c.yaw_rate_target / c.speed, c.speed * (c.duration - transient));
}

// The tentacle that needs the most panels, spinning at 10 rad/s and braking to -10 rad/s at 0.01 rad/s^2 for
// the whole 2000 s (1000 m) of it; and the other corners: the fastest ramp at the top speed, the slowest
// speed.
TEST(Limits, TentaclesAtTheEdgesOfTheRangeMatchConvergedReferences) {
  const double v = 0.5;
  int most = 0;
  for (const test::ReferenceCase& c : {
           test::ReferenceCase{{1.0, -2.0, 0.3},
                               v,
                               kMaxYawRate,
                               -kMaxYawRate,
                               kMinRotationalAcceleration,
                               kMaxTentacleLength / v},
           test::ReferenceCase{{0.0, 0.0, 0.0},
                               kMaxSpeed,
                               kMaxYawRate,
                               -kMaxYawRate,
                               kMaxRotationalAcceleration,
                               kMaxTentacleLength / kMaxSpeed},
           test::ReferenceCase{{0.0, 0.0, 1.0}, kMinSpeed, -kMaxYawRate, kMaxYawRate, 1.0, 25.0},
           test::ReferenceCase{
               {5.0, 5.0, -2.0}, kMinSpeed, kMaxYawRate, 0.0, kMinRotationalAcceleration, 40.0},
       }) {
    const Tentacle t(Method::modified, {c.start, c.yaw_rate0},
                     {0, c.speed, c.yaw_rate_target / c.speed, c.speed * c.duration, c.alpha});
    const Pose coarse = reference_end(c, 500.0), fine = reference_end(c, 1000.0);
    ASSERT_LT(std::hypot(coarse.x - fine.x, coarse.y - fine.y), 1e-10) << "reference not converged";
    EXPECT_LT(std::hypot(t.end().pose.x - fine.x, t.end().pose.y - fine.y), 1e-9)
        << c.speed << " " << c.alpha;
    EXPECT_NEAR(test::angle_difference(t.end().pose.theta, fine.theta), 0.0, 1e-9);
    const double rate = (c.yaw_rate_target > c.yaw_rate0 ? c.alpha : -c.alpha) / (c.speed * c.speed);
    most = std::max(most, clothoid_panels(c.yaw_rate0 / c.speed, rate, t.transient_length()));
  }
  EXPECT_EQ(most, 40400) << "the first case is the worst one";
}

TEST(Limits, SamplingRefusesMorePointsThanItsMaximum) {
  const Tentacle t(Method::modified, {{}, 0.1}, {0, 1.0, 0.2, 1.0, 0.2});
  EXPECT_EQ(t.sample(1.0 / (kMaxTentacleSamples - 1.0)).size(),
            static_cast<std::size_t>(kMaxTentacleSamples));
  try {
    t.sample(1e-7);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(
        e.what(),
        "spacing = 1e-07: must be at least 1.01e-06 m: 10000001 points for this 1 m tentacle, at most "
        "1000000");
  }
  // path_points counts before it allocates, and names the least spacing that fits.
  PlanResult plan;
  const Tentacle long_one(Method::modified, {}, {0, 1.0, 0.0, 1000.0, 0.2});
  for (int i = 0; i < 3; ++i) plan.segments.push_back({long_one, 1000.0, 1.0, 0});
  EXPECT_EQ(path_points(plan, {}, 0.5).size(), 6001u);
  try {
    path_points(plan, {}, 1e-7);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(
        e.what(),
        "spacing = 1e-07: must be at least 0.000301 m: 30000000001 points for this 3000 m path, at most "
        "10000000");
  }
}

TEST(Limits, ThePlannerChecksItsWorstSweepUpFrontAndNoSweepExceedsIt) {
  PlannerConfig config;  // set 0: 0.25 m/s, tentacles up to 28 m
  const Planner planner(empty_map(40.0, 40.0, 0.02), norma(), config);
  // Independently: Norma grown by 0.45 cells, a curvature of up to 10 rad/s / 0.25 m/s, 0.9 cells per sample.
  const double radius = std::hypot(0.4575 + 0.009, 0.3175 + 0.009);
  const double spacing = 0.9 * 0.02 / (1.0 + radius * 40.0);
  const double expected = std::ceil(28.0 / spacing) + 1.0;
  EXPECT_GE(planner.worst_sweep_samples(), expected);
  EXPECT_LE(planner.worst_sweep_samples(), expected + 2.0);
  // Random states, zooms and tentacles stay under it; the straight tentacle at zoom 1 from the fastest spin
  // comes within two samples of it.
  std::mt19937_64 rng(61);
  double most = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const double w0 = trial < 20 ? (trial % 2 ? kMaxYawRate : -kMaxYawRate) : any_yaw_rate(rng);
    const double zoom = trial < 20 ? 1.0 : std::uniform_real_distribution<double>(config.sigma, 1.0)(rng);
    const int j = trial < 20 ? 40 : std::uniform_int_distribution<int>(0, 80)(rng);
    const Tentacle t(
        config.method, {{20.0, 20.0, 0.5}, w0},
        tentacle_spec(planner.speed_set(), j, planner.checker().robot().rotational_acceleration, zoom));
    const SweepResult sweep = planner.checker().sweep(t, t.length());
    ASSERT_LE(sweep.samples, planner.worst_sweep_samples()) << trial;
    EXPECT_LE(sweep.visited, sweep.samples);
    EXPECT_LE(sweep.exact_checks, sweep.visited);
    most = std::max(most, static_cast<double>(sweep.samples));
  }
  EXPECT_GE(most, planner.worst_sweep_samples() - 2.0);

  // At 1 mm cells, with tentacles twice as long, a sweep could need 1.45 million samples: refused when the
  // planner is built.
  config.pattern.length_scale = 2.0;
  try {
    Planner(empty_map(1.0, 1.0, 0.001), norma(), config);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("sweep samples = "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be at most 1000000 (the worst sweep of speed set 0"),
              std::string::npos)
        << e.what();
  }
  // A sweep asked for directly: a straight line on 1 mm cells, 0.9 mm a sample, at the edge and beyond it.
  const CollisionChecker fine(empty_map(1.0, 1.0, 0.001), point_robot());
  const Tentacle line(Method::classic, {{0.5, 0.5, 0.0}, 0.0}, {0, 1.0, 0.0, 1000.0, 0.2});
  const double edge = (kMaxSweepSamples - 1.5) * fine.sample_spacing(line);
  EXPECT_EQ(fine.sweep(line, edge).samples, static_cast<int>(kMaxSweepSamples));
  EXPECT_EQ(fine.sweep(line, edge).reason, Elimination::off_map);
  EXPECT_THROW(fine.sweep(line, edge + 0.01), InvalidArgument);
}

TEST(Limits, AStepSweepsAtMostItsCandidatesAndTheirLookAheads) {
  std::mt19937_64 rng(67);
  const PlannerConfig config;
  const int n = config.pattern.tentacles_per_set;
  int with_dead_ends = 0;
  for (int trial = 0; trial < 40; ++trial) {
    RandomMapParams params;
    params.width = params.height = 40.0;
    params.resolution = 0.1;
    params.obstacle_count = 40;
    params.min_size = 0.5;
    params.max_size = 3.0;
    params.seed = rng();
    const Planner planner(std::make_shared<const CollisionMap>(std::make_shared<const World>(
                              random_obstacle_world(params, {{20.0, 20.0}, {38.0, 38.0}}))),
                          norma(), config);
    const StepResult step =
        planner.step({{20.0, 20.0, any_heading(rng)}, 0.05 * any_yaw_rate(rng)}, {38.0, 38.0}, 1.0, 0.0);
    EXPECT_LE(step.work.sweeps, n + n * n);
    EXPECT_LE(step.work.look_ahead_tentacles, n * n);
    EXPECT_LE(static_cast<double>(step.work.samples_visited),
              step.work.sweeps * planner.worst_sweep_samples());
    int checked = 0;
    for (const CandidateVerdict& v : step.verdicts) checked += v.checked;
    // Every checked candidate is swept once; each look-ahead tentacle at most once.
    EXPECT_GE(step.work.sweeps, checked);
    EXPECT_LE(step.work.sweeps, checked + step.work.look_ahead_tentacles);
    with_dead_ends += step.tally.count("dead_end") > 0;
  }
  EXPECT_GT(with_dead_ends, 0) << "the look-ahead's worst case was not exercised";
  // The common case: the cheapest candidate is free, and so is the first tentacle from its end.
  const Planner open(empty_map(80.0, 40.0, 0.1), norma(), config);
  const StepResult step = open.step({{20.0, 20.0, 0.0}, 0.0}, {75.0, 25.0}, 1.0, 0.0);
  EXPECT_EQ(step.work.sweeps, 2);
  EXPECT_EQ(step.work.look_ahead_tentacles, 1);
}

TEST(Limits, ExecutionCountsItsPosesBeforeDriving) {
  PlannerConfig config;
  config.control_period = 1.0 / 30.0;
  const Planner planner(empty_map(60.0, 60.0, 0.1), point_robot(), config);
  const MotionState start{{10.0, 10.0, 0.7}, 0.0};
  const PlanResult plan = planner.plan(start, {50.0, 45.0});
  ASSERT_EQ(plan.status, PlanStatus::arrived);
  DifferentialDriveSimulator simulator(Robot{}, RobotModelParams{});
  const ExecutionParams params;
  const Execution execution = execute_open_loop(plan, start, simulator, params);
  long ticks = 0;
  for (const Segment& s : plan.segments) ticks += std::lround(s.length / s.tentacle.speed() * 30.0);
  EXPECT_EQ(execution.commands.size(), static_cast<std::size_t>(ticks));
  EXPECT_EQ(execution.ticks.size(), static_cast<std::size_t>(ticks + 1));
  EXPECT_EQ(execution.fine.size(), static_cast<std::size_t>(ticks * params.substeps + 1));
  // One sub-step too many a tick for the 1e7 poses: refused before anything is driven.
  ExecutionParams many;
  many.substeps = static_cast<int>(kMaxExecutionPoses / (ticks + 1)) + 1;
  EXPECT_THROW(execute_open_loop(plan, start, simulator, many), InvalidArgument);
}

TEST(Limits, OneSimulatorAdvanceIsBounded) {
  RobotModelParams realistic;
  realistic.kind = RobotModelKind::realistic;
  realistic.command_latency = 0.5;
  DifferentialDriveSimulator simulator(Robot{}, realistic);
  simulator.reset({{}, kMaxYawRate}, kMaxSpeed);
  simulator.command({-kMaxSpeed, -kMaxYawRate});
  simulator.advance(kMaxAdvance);
  // 1 ms steps, split where the delayed command takes effect: 500 before, 9500 after.
  EXPECT_EQ(simulator.integration_steps(), 10000);

  // The thesis model's hardest piece: from -10 to 10 rad/s at 1 rad/s^2, crawling at 1 cm/s, for 10 s: two
  // closed-form pieces at most, the clothoid on at most 400 panels, and exact against the reference.
  Robot agile;
  agile.rotational_acceleration = 1.0;
  DifferentialDriveSimulator crawler(agile, RobotModelParams{});
  crawler.reset({{}, -kMaxYawRate}, kMinSpeed);
  crawler.command({kMinSpeed, kMaxYawRate});
  crawler.advance(kMaxAdvance);
  EXPECT_EQ(crawler.integration_steps(), 1);
  EXPECT_LE(clothoid_panels(-kMaxYawRate / kMinSpeed, 1.0 / (kMinSpeed * kMinSpeed), kMinSpeed * kMaxAdvance),
            400);
  const Pose expected = test::integrate_in_time({}, kMinSpeed, -kMaxYawRate, 1.0, kMaxAdvance, 400000);
  EXPECT_LT(std::hypot(crawler.state().pose.x - expected.x, crawler.state().pose.y - expected.y), 1e-10);
  // A speed too small to move: turns in place rather than overflow the curvature.
  crawler.reset({{}, 1.0}, 1e-200);
  crawler.command({1e-200, 1.0});
  crawler.advance(1.0);
  EXPECT_EQ(crawler.state().pose.x, 0.0);
  EXPECT_DOUBLE_EQ(crawler.state().pose.theta, 1.0);
}

}  // namespace
}  // namespace tentacles
