#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "exact_geometry.hpp"
#include "random_worlds.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/error.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/safety.hpp"
#include "tentacles/speed_set.hpp"

namespace tentacles {
namespace {

std::shared_ptr<const CollisionMap> prepare(World world) {
  return std::make_shared<const CollisionMap>(std::make_shared<const World>(std::move(world)));
}

// The clearance by brute force: the footprint against every obstacle cell's square as a polygon, every
// boundary segment and the map's four edges, with the exact geometry of the tests.
double brute_force_clearance(const World& world, const Robot& robot, const Pose& pose, double limit) {
  const std::vector<Vec2> outline = robot.footprint.at(pose);
  const OccupancyGrid& grid = world.grid;
  const double r = grid.resolution(), width = grid.width() * r, height = grid.height() * r;
  double best = limit;
  for (const Vec2& v : outline) {
    if (!(v.x >= 0.0 && v.y >= 0.0 && v.x < width && v.y < height)) return 0.0;
    best = std::min({best, v.x, v.y, width - v.x, height - v.y});
  }
  for (const Boundary& boundary : world.boundaries) {
    if (violates(boundary, outline)) return 0.0;
    for (std::size_t i = 0; i + 1 < boundary.points.size(); ++i)
      best = std::min(best, test::polygon_distance(outline, {boundary.points[i], boundary.points[i + 1]}));
  }
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x) {
      if (!is_obstacle(world, x, y)) continue;
      const std::vector<Vec2> square = {
          {x * r, y * r}, {(x + 1) * r, y * r}, {(x + 1) * r, (y + 1) * r}, {x * r, (y + 1) * r}};
      best = std::min(best, test::polygon_distance(outline, square));
    }
  return best;
}

TEST(FootprintClearance, MatchesBruteForceAndTheCollisionCheck) {
  std::mt19937_64 rng(10);
  int near = 0, touching = 0;
  for (int trial = 0; trial < 200; ++trial) {
    World world = test::random_small_world(rng, 6.0, 0.05, 6);
    if (trial % 3 == 0)
      world.boundaries.push_back(
          {{{0.0, test::uniform(rng, 0.5, 2.0)}, {6.0, test::uniform(rng, 0.5, 2.0)}}, DrivableSide::left});
    const Robot robot = trial % 4 == 0 ? point_robot() : norma();
    const auto map = prepare(world);
    const CollisionChecker checker(map, robot);
    const Pose pose{test::uniform(rng, 0.2, 5.8), test::uniform(rng, 0.2, 5.8),
                    test::uniform(rng, -3.2, 3.2)};
    constexpr double kLimit = 0.4;
    const double fast = footprint_clearance(checker, pose, kLimit);
    const double brute = brute_force_clearance(map->world(), robot, pose, kLimit);
    EXPECT_NEAR(fast, brute, 1e-9) << "trial " << trial;
    if (checker.check_pose(pose) != Elimination::none) EXPECT_EQ(fast, 0.0) << "trial " << trial;
    if (fast > 0.0) EXPECT_EQ(checker.check_pose(pose), Elimination::none) << "trial " << trial;
    near += fast > 0.0 && fast < kLimit;
    touching += fast == 0.0;
  }
  EXPECT_GT(near, 20);  // the exact part, not only the discs' shortcut
  EXPECT_GT(touching, 20);
}

SafetyParams small_safety(int cases) {
  SafetyParams params;
  params.cases = cases;
  params.seed = 11;
  params.jobs = 2;
  return params;
}

// Under the thesis model the robot drives the modified tentacles' own equations: from each planning step, the
// robot is where the chosen tentacle says when the next step comes, and the check of what it drives never
// refuses what the planner chose.
TEST(ClosedLoop, TheThesisModelDrivesTheChosenModifiedTentacleExactly) {
  SafetyParams params = small_safety(12);
  params.loop.keep_stop_free = false;  // nothing but the tentacles themselves
  int compared = 0;
  for (int index = 0; index < params.cases; ++index) {
    const SafetyCase c = make_safety_case(params, index);
    const auto map = std::make_shared<const CollisionMap>(c.world);
    PlannerConfig config = params.planner;
    config.speed_set = c.speed_set;
    Robot robot = norma();
    robot.rotational_acceleration = c.alpha;
    const Planner planner(map, robot, config);
    const RobotModelParams model;
    std::vector<LoopTick> trace;
    const ClosedLoopResult result =
        drive_closed_loop(planner, planner.checker(), c.start, c.destination, model, params.loop, &trace);
    EXPECT_EQ(result.vetoed, 0) << "case " << index;
    // Redo each planning step from the trace, with the loop's zoom and travelled length.
    const double total = std::hypot(c.destination.x - c.start.pose.x, c.destination.y - c.start.pose.y);
    const double v = planner.speed_set().speed();
    double travelled = 0.0;
    Pose last = c.start.pose;
    const std::size_t per_step = static_cast<std::size_t>(params.loop.ticks_per_replan);
    for (std::size_t k = 0; k + per_step < trace.size(); k += per_step) {
      const RobotState& s = trace[k].state;
      travelled += std::hypot(s.pose.x - last.x, s.pose.y - last.y);
      last = s.pose;
      if (!trace[k].planned || trace[k].sent != Claim::chosen) continue;
      // From rest (after a stop) the thesis robot sets off through α / |κ|, which no tentacle plans for: the
      // claim is about a robot already at v_k.
      if (s.speed != v) continue;
      const double distance = std::hypot(c.destination.x - s.pose.x, c.destination.y - s.pose.y);
      const StepResult step = planner.step({s.pose, s.yaw_rate}, c.destination,
                                           zoom_in_rate(distance, total, config.sigma), travelled);
      ASSERT_TRUE(step.chosen) << "case " << index << " at " << s.time;
      const Tentacle& chosen = step.tentacles[*step.chosen];
      EXPECT_DOUBLE_EQ(trace[k].command.speed, chosen.speed());
      const double driven = v * params.loop.ticks_per_replan / params.loop.control_rate;
      if (driven > step.verdicts[*step.chosen].checked_length) continue;
      const MotionState expected = chosen.state_at(driven);
      const RobotState& next = trace[k + per_step].state;
      EXPECT_NEAR(next.pose.x, expected.pose.x, 1e-9) << "case " << index << " at " << s.time;
      EXPECT_NEAR(next.pose.y, expected.pose.y, 1e-9) << "case " << index << " at " << s.time;
      EXPECT_NEAR(next.yaw_rate, expected.yaw_rate, 1e-9) << "case " << index << " at " << s.time;
      ++compared;
    }
  }
  EXPECT_GT(compared, 500);
}

// The documented tracking bound holds for the realistic model: over the loop's horizon, each footprint point
// of the noisy, lagging, late robot stays within tracking_margin() of a robot that obeys the same commands at
// once, but the latency and the motor lag later, with no noise.
TEST(ClosedLoop, TheRealisticModelStaysWithinTheTrackingMargin) {
  std::mt19937_64 rng(12);
  const ClosedLoopParams loop;
  const Robot robot = norma();
  const double period = 1.0 / loop.control_rate;
  double worst_share = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    RobotModelParams model = safety_models()[1].params;
    Robot driven = robot;
    driven.rotational_acceleration = test::uniform(rng, 0.1, 0.3);
    model.noise_seed = rng();
    const double v = SpeedSet(PatternParams{}, static_cast<int>(trial % 3)).speed();
    const double w0 = test::uniform(rng, -1.0, 1.0), target = test::uniform(rng, -1.5, 1.5);
    const double delay = model.command_latency + model.motor_time_constant;
    const double horizon = delay + loop.ticks_per_replan * period;
    const MotionState start{{0.0, 0.0, test::uniform(rng, -3.0, 3.0)}, w0};
    DifferentialDriveSimulator real(driven, model);
    const RobotModelParams exact;
    DifferentialDriveSimulator ideal(driven, exact);
    real.reset(start, v);
    ideal.reset(start, v);
    // The ramped commands, and the ideal robot obeying each `delay` later.
    std::vector<VelocityCommand> commands;
    double asked = w0;
    const double step = driven.rotational_acceleration * period;
    for (int m = 0; m * period < horizon + period; ++m) {
      asked = std::clamp(target, asked - step, asked + step);
      commands.push_back({v, asked});
    }
    double worst = 0.0;
    const int samples = 8;
    for (int m = 0; (m + 1) * period <= horizon + 1e-9; ++m) {
      real.command(commands[m]);
      for (int k = 1; k <= samples; ++k) {
        const double t = (m + static_cast<double>(k) / samples) * period;
        real.advance(t - real.state().time);
        // The ideal robot at t has obeyed the commands sent up to t - delay.
        while (ideal.state().time < t - 1e-12) {
          const double sent_at = ideal.state().time - delay;
          const long n = static_cast<long>(std::floor(sent_at / period + 1e-9));
          if (n >= 0) ideal.command(commands[static_cast<std::size_t>(n)]);
          const double next = std::min(t, (n + 1) * period + delay);
          ideal.advance(next - ideal.state().time);
        }
        for (const Vec2& corner : robot.footprint.vertices)
          worst = std::max(worst,
                           norm(to_world(real.state().pose, corner) - to_world(ideal.state().pose, corner)));
      }
    }
    const double margin = tracking_margin(driven, model, loop, v, robot.footprint.circumscribed_radius());
    EXPECT_LE(worst, margin) << "trial " << trial;
    worst_share = std::max(worst_share, worst / margin);
  }
  EXPECT_GT(worst_share, 0.04);  // not vacuous (about 0.08 here: the bound takes every draw at 6 sigma)
}

TEST(ClosedLoop, ArrivesInTheOpenAndBrakesToRest) {
  const auto map = prepare(empty_world(20.0, 10.0, 0.05));
  PlannerConfig config = chair_planner_config();
  const Planner planner(map, norma(), config);
  for (const SafetyModel& model : safety_models()) {
    const ClosedLoopResult r =
        drive_closed_loop(planner, planner.checker(), {{2.0, 5.0, 0.0}, 0.0}, {14.0, 5.0}, model.params, {});
    EXPECT_EQ(r.outcome, LoopOutcome::arrived) << model.name;
    // 11.5 m at 0.25 m/s, then the stop; the realistic chair also sets off from rest (its latency, lag and
    // 0.5 m/s² acceleration cost about half a second more).
    EXPECT_NEAR(r.time, 11.5 / 0.25, 1.5) << model.name;
    EXPECT_NEAR(r.driven_length, 11.5, 0.1) << model.name;
    for (const auto& collision : r.collision) EXPECT_FALSE(collision) << model.name;
    EXPECT_EQ(r.stops, 0) << model.name;
  }
}

TEST(ClosedLoop, StopsFreeWhenWalledIn) {
  // A ring of wall 1.5 m from the start: every tentacle of set 0 (0.8 m and longer, tightest radius 0.42 m)
  // leaves the room or meets the wall; the stop, along the curvature inside the room, is free.
  World world = empty_world(10.0, 10.0, 0.05);
  for (const Shape& wall :
       {Shape{Rectangle{{5.0, 3.5}, 3.4, 0.2, 0.0}}, Shape{Rectangle{{5.0, 6.5}, 3.4, 0.2, 0.0}},
        Shape{Rectangle{{3.5, 5.0}, 0.2, 3.4, 0.0}}, Shape{Rectangle{{6.5, 5.0}, 0.2, 3.4, 0.0}}}) {
    world.obstacles.push_back(wall);
    rasterize(world.grid, wall);
  }
  const auto map = prepare(world);
  const Planner planner(map, norma(), chair_planner_config());
  for (const SafetyModel& model : safety_models()) {
    const ClosedLoopResult r =
        drive_closed_loop(planner, planner.checker(), {{5.0, 5.0, 0.3}, 0.1}, {9.0, 9.0}, model.params, {});
    for (const auto& collision : r.collision) EXPECT_FALSE(collision) << model.name;
    // Moving at the start (the thesis model), every tentacle is blocked and the loop stops. At rest (after
    // that stop, which the thesis model makes at once, or from the realistic model's start) the chair finds
    // the tightest tentacles' circle inside the room free and may drive it, never colliding, until no
    // progress ends the run: a safe end too.
    if (!starts_at_rest(model.params)) EXPECT_GE(r.stops, 1) << model.name;
    EXPECT_TRUE(r.outcome == LoopOutcome::blocked || r.outcome == LoopOutcome::no_progress)
        << model.name << ": " << to_string(r.outcome);
  }
}

// A robot model whose noise throws the measured yaw rate far beyond the core's 10 rad/s: the loop never
// hands such a state to the planner (which would refuse it), it sends a stop at every such tick, planning or
// not, and says why.
TEST(ClosedLoop, AMeasuredStateOutOfTheCoresRangeIsNotPlannedFrom) {
  const auto map = prepare(empty_world(30.0, 30.0, 0.05));
  const Planner planner(map, norma(), chair_planner_config());
  RobotModelParams wild = documented_realistic_model();
  wild.wheel_speed_noise = 10.0;  // [m/s]: the yaw rate's noise has a deviation of 26 rad/s
  ClosedLoopParams loop;
  loop.time_limit = 10.0;
  std::vector<LoopTick> trace;
  const ClosedLoopResult r = drive_closed_loop(planner, planner.checker(), {{15.0, 15.0, 0.0}, 0.0},
                                               {25.0, 15.0}, wild, loop, &trace);
  int out_of_range = 0;
  for (const LoopTick& tick : trace) {
    if (std::abs(tick.state.yaw_rate) <= 10.0 && std::abs(tick.state.speed) <= 50.0) continue;
    ++out_of_range;
    EXPECT_EQ(tick.sent, Claim::stopping) << "at " << tick.state.time;
    EXPECT_EQ(tick.command.speed, 0.0) << "at " << tick.state.time;
  }
  EXPECT_EQ(r.unusable_measurements, out_of_range);
  EXPECT_GT(out_of_range, 10);
  EXPECT_EQ(r.unusable_reason.rfind("measured.", 0), 0u) << r.unusable_reason;
  EXPECT_NE(r.unusable_reason.find(": must be in [-"), std::string::npos) << r.unusable_reason;
}

// A command that takes effect 9.9 s late at 1 Hz, the edges of the ranges: ten commands are in flight when a
// decision is checked, and until the first takes effect the robot drives 9.9 s on its start's motion, close
// to the simulator's longest advance (10 s). The loop drives the late robot without a collision while it
// claims the way safe.
TEST(ClosedLoop, LongLatenciesStayWithinTheSimulatorsRange) {
  const auto map = prepare(empty_world(30.0, 10.0, 0.05));
  const Planner planner(map, norma(), chair_planner_config());
  ClosedLoopParams loop;
  loop.control_rate = 1.0;
  loop.time_limit = 200.0;
  RobotModelParams late;
  late.kind = RobotModelKind::realistic;
  late.command_latency = 9.9;  // [s]
  const ClosedLoopResult r =
      drive_closed_loop(planner, planner.checker(), {{2.0, 5.0, 0.0}, 0.0}, {20.0, 5.0}, late, loop);
  EXPECT_GE(r.steps, 10);
  EXPECT_FALSE(r.collision[static_cast<std::size_t>(Claim::chosen)]);
  EXPECT_FALSE(r.collision[static_cast<std::size_t>(Claim::committed)]);
  EXPECT_GT(r.driven_length, 5.0);
}

TEST(Safety, CasesAreReproducibleAndValid) {
  const SafetyParams params = small_safety(200);
  for (int index = 0; index < params.cases; ++index) {
    const SafetyCase a = make_safety_case(params, index), b = make_safety_case(params, index);
    EXPECT_EQ(a.world->grid.data(), b.world->grid.data());
    EXPECT_EQ(a.start.pose.x, b.start.pose.x);
    EXPECT_EQ(a.start.yaw_rate, b.start.yaw_rate);
    EXPECT_EQ(a.destination.y, b.destination.y);
    const double distance = std::hypot(a.destination.x - a.start.pose.x, a.destination.y - a.start.pose.y);
    EXPECT_GE(distance, params.map.min_goal_distance);
    EXPECT_LE(distance, params.map.max_goal_distance);
    PlannerConfig config = params.planner;
    config.speed_set = a.speed_set;
    const Planner planner(std::make_shared<const CollisionMap>(a.world), norma(), config);
    EXPECT_TRUE(planner.check_destination(a.destination).valid) << "case " << index;
    EXPECT_GE(footprint_clearance(planner.checker(), a.start.pose, 1.0), 0.3) << "case " << index;
    const double reach = SpeedSet(config.pattern, a.speed_set).speed() *
                         std::abs(SpeedSet(config.pattern, a.speed_set).curvature(0));
    EXPECT_LE(std::abs(a.start.yaw_rate), reach);
  }
}

TEST(Safety, RowsDoNotDependOnTheNumberOfThreads) {
  SafetyParams params = small_safety(4);
  params.jobs = 1;
  const std::vector<SafetyRow> one = run_safety(params);
  params.jobs = 3;
  const std::vector<SafetyRow> three = run_safety(params);
  ASSERT_EQ(one.size(), 4u * 2u * 2u);
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].case_index, three[i].case_index);
    EXPECT_EQ(one[i].model, three[i].model);
    EXPECT_EQ(one[i].method, three[i].method);
    EXPECT_EQ(one[i].result.outcome, three[i].result.outcome);
    EXPECT_EQ(one[i].result.time, three[i].result.time);
    EXPECT_EQ(one[i].result.driven_length, three[i].result.driven_length);
    EXPECT_EQ(one[i].result.closest, three[i].result.closest);
  }
}

// Issue 10, point 10, at a reduced count: the README's run is `tentacles safety --cases 10000`.
TEST(Safety, NoCollisionWhileThePlannerClaimsTheWaySafe) {
  const SafetyParams params = small_safety(40);
  const std::vector<SafetyRow> rows = run_safety(params);
  const std::vector<SafetySummary> summary = summarize_safety(rows, params);
  ASSERT_EQ(summary.size(), 4u);
  for (const SafetySummary& s : summary) {
    const std::string name = std::string(to_string(s.method)) + " " + s.model;
    EXPECT_EQ(s.runs, params.cases) << name;
    EXPECT_EQ(s.claimed, 0) << name;
    EXPECT_GT(s.closest[static_cast<std::size_t>(Claim::chosen)], 0.0) << name;
    // Not vacuous: many runs drive to the destination.
    EXPECT_GT(s.arrived, params.cases / 3) << name;
  }
  double claimed_time = 0.0;
  for (const SafetyRow& row : rows)
    claimed_time += row.result.duration[static_cast<std::size_t>(Claim::chosen)] +
                    row.result.duration[static_cast<std::size_t>(Claim::committed)];
  EXPECT_GT(claimed_time, 500.0);  // seconds of robot time under the planner's claim
}

TEST(Safety, RejectsBadParameters) {
  SafetyParams params = small_safety(1);
  params.cases = 0;
  EXPECT_THROW(run_safety(params), InvalidArgument);
  params = small_safety(1);
  params.map.max_goal_distance = 50.0;
  EXPECT_THROW(run_safety(params), InvalidArgument);
  params = small_safety(1);
  params.loop.time_limit = 1e9;
  EXPECT_THROW(run_safety(params), InvalidArgument);
  params = small_safety(1);
  params.speed_sets.clear();
  EXPECT_THROW(make_safety_case(params, 0), InvalidArgument);
  EXPECT_THROW(make_safety_case(small_safety(1), 100000), InvalidArgument);
  params = small_safety(1);
  params.models.clear();
  EXPECT_THROW(run_safety(params), InvalidArgument);
}

}  // namespace
}  // namespace tentacles
