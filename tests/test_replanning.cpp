// The loop modes (replanning.hpp). Which is which: a run of the thesis model on a modified chain is a
// consistency check (the simulator integrates the planner's own equations, so it must not deviate); the runs
// of the realistic model and of classic chains measure something that could have come out otherwise.

#include <gtest/gtest.h>

#include <cmath>

#include "tentacles/error.hpp"
#include "tentacles/experiment.hpp"
#include "tentacles/replanning.hpp"
#include "tentacles/safety.hpp"

namespace tentacles {
namespace {

// Chair-scale cases (chair_planner_config, random cluttered maps of 20-30 m, 4-12 m to go) at set 0.
struct Case {
  SafetyCase safety;
  std::shared_ptr<const CollisionMap> map;
};

Case chair_case(int index) {
  SafetyParams params;
  params.speed_sets = {0};
  Case c{make_safety_case(params, index), nullptr};
  c.map = std::make_shared<const CollisionMap>(c.safety.world);
  return c;
}

Planner chair_planner(const Case& c, Method method) {
  PlannerConfig config = chair_planner_config();
  config.method = method;
  config.speed_set = 0;
  config.control_period = 1.0 / 30.0;
  Robot robot = norma();
  robot.rotational_acceleration = c.safety.alpha;  // the planner's and the model's
  return Planner(c.map, robot, config);
}

RobotModelParams thesis_model() {
  return RobotModelParams{};
}

RobotModelParams realistic_model(std::uint64_t seed) {
  RobotModelParams model = documented_realistic_model();
  model.noise_seed = seed;
  return model;
}

LoopParams on_deviation(double d) {
  LoopParams params;
  params.mode = LoopMode::replan_on_deviation;
  params.replan_deviation = d;
  params.closed_loop.time_limit = 120.0;
  return params;
}

// What every replan_on_deviation run must satisfy, whatever the robot does.
void expect_consistent(const LoopRun& run, double d, const std::string& what) {
  ASSERT_FALSE(run.trace.empty()) << what;
  ASSERT_TRUE(run.max_deviation.has_value()) << what;
  // One chain to begin with, one per re-plan (a re-plan from an unusable state plans nothing).
  EXPECT_GE(run.plans.size(), 1u) << what;
  EXPECT_LE(run.plans.size(), run.replans.size() + 1) << what;
  double previous = -1.0;
  for (const Replan& r : run.replans) {
    if (r.reason == ReplanReason::deviation) EXPECT_GT(r.deviation, d) << what << " at t = " << r.time;
    if (r.reason == ReplanReason::chain_end) EXPECT_LE(r.deviation, d) << what << " at t = " << r.time;
    EXPECT_LE(r.deviation, *run.max_deviation) << what;
    EXPECT_GE(r.time, previous) << what;
    previous = r.time;
  }
  for (std::size_t i = 1; i < run.plans.size(); ++i) {
    // Each chain starts where the robot was measured when it was planned.
    const Replan& r = run.replans[i - 1];
    EXPECT_EQ(run.plans[i].start.pose.x, r.measured.pose.x) << what;
    EXPECT_EQ(run.plans[i].start.yaw_rate, r.measured.yaw_rate) << what;
    EXPECT_EQ(run.plans[i].time, r.time) << what;
  }
}

// Consistency check (not evidence): the thesis model drives a modified chain exactly, so following it never
// strays, even by 2 cm; it re-plans only where a chain ends short of the goal.
TEST(ReplanOnDeviation, TheThesisModelOnAModifiedChainNeverReplansForDeviation) {
  int arrived = 0;
  for (int index = 0; index < 8; ++index) {
    const Case c = chair_case(index);
    const Planner planner = chair_planner(c, Method::modified);
    const LoopRun run = run_loop(planner, planner.checker(), c.safety.start, c.safety.destination,
                                 thesis_model(), on_deviation(0.02));
    const std::string what = "case " + std::to_string(index);
    expect_consistent(run, 0.02, what);
    EXPECT_EQ(run.replans_for(ReplanReason::deviation), 0) << what;
    EXPECT_LT(*run.max_deviation, 1e-3) << what;
    EXPECT_FALSE(run.collision) << what;
    arrived += run.outcome == DriveOutcome::arrived;
  }
  EXPECT_GE(arrived, 6);
}

// Measured: a classic chain's curvature steps cannot be followed by a robot whose yaw rate slews at α, so
// even the thesis model strays from it; with D = 2 cm that triggers re-plans.
TEST(ReplanOnDeviation, TheThesisModelStraysFromAClassicChain) {
  int replans = 0;
  for (int index = 0; index < 8; ++index) {
    const Case c = chair_case(index);
    const Planner planner = chair_planner(c, Method::classic);
    const LoopRun run = run_loop(planner, planner.checker(), c.safety.start, c.safety.destination,
                                 thesis_model(), on_deviation(0.02));
    expect_consistent(run, 0.02, "case " + std::to_string(index));
    replans += run.replans_for(ReplanReason::deviation);
  }
  EXPECT_GE(replans, 8);
}

// Measured: the realistic model (latency, motor lag, noise) strays from any chain; with a small D it
// re-plans, with a large one it does so less.
TEST(ReplanOnDeviation, TheRealisticModelReplansWhenDIsSmall) {
  int small = 0, large = 0;
  for (int index = 0; index < 6; ++index) {
    const Case c = chair_case(index);
    const Planner planner = chair_planner(c, Method::modified);
    for (double d : {0.02, 0.5}) {
      const LoopRun run = run_loop(planner, planner.checker(), c.safety.start, c.safety.destination,
                                   realistic_model(7 + index), on_deviation(d));
      expect_consistent(run, d, "case " + std::to_string(index) + ", D = " + std::to_string(d));
      (d < 0.1 ? small : large) += run.replans_for(ReplanReason::deviation);
    }
  }
  EXPECT_GE(small, 6);
  EXPECT_LT(large, small);
}

// The open mode is plan_and_drive's run: the same chain and, driven again with the same noise, the same path.
TEST(LoopModes, OpenIsPlanAndDrive) {
  const Case c = chair_case(3);
  const Planner planner = chair_planner(c, Method::classic);
  const RobotModelParams model = realistic_model(5);
  LoopParams params;
  const LoopRun run =
      run_loop(planner, planner.checker(), c.safety.start, c.safety.destination, model, params);
  const tentacles::Run reference =
      plan_and_drive(planner, c.safety.start, c.safety.destination, model,
                     ExecutionParams{params.closed_loop.control_rate, params.substeps});
  ASSERT_EQ(run.plans.size(), 1u);
  EXPECT_TRUE(run.replans.empty());
  EXPECT_EQ(run.plans[0].plan.segments.size(), reference.plan.segments.size());
  ASSERT_EQ(run.trace.size(), reference.execution.ticks.size());
  for (std::size_t i = 0; i < run.trace.size(); ++i) {
    EXPECT_NEAR(run.trace[i].pose.x, reference.execution.ticks[i].pose.x, 1e-6) << i;
    EXPECT_NEAR(run.trace[i].pose.y, reference.execution.ticks[i].pose.y, 1e-6) << i;
  }
  // The path error is the distance to the chain at the robot's progress, so about the cross-track distance,
  // and at most the time-aligned deviation (the distance to one point of the chain), to the follower's 1 cm
  // chords.
  EXPECT_LE(*run.max_deviation, reference.deviation.max_time_aligned + 1e-3);
  EXPECT_NEAR(*run.max_deviation, reference.deviation.max_cross_track, 1e-3);
  EXPECT_GT(*run.max_deviation, 0.0);
}

// The receding mode is drive_closed_loop's run: its planning steps, one every ticks_per_replan ticks.
TEST(LoopModes, RecedingRecordsEveryPlanningStep) {
  const Case c = chair_case(1);
  const Planner planner = chair_planner(c, Method::modified);
  LoopParams params;
  params.mode = LoopMode::receding;
  const RobotModelParams model = realistic_model(3);
  const LoopRun run =
      run_loop(planner, planner.checker(), c.safety.start, c.safety.destination, model, params);
  const ClosedLoopResult reference = drive_closed_loop(planner, planner.checker(), c.safety.start,
                                                       c.safety.destination, model, params.closed_loop);
  EXPECT_EQ(static_cast<int>(run.replans.size()) + 1, reference.steps + reference.unusable_measurements);
  const double step = params.closed_loop.ticks_per_replan / params.closed_loop.control_rate;
  for (std::size_t i = 1; i < run.replans.size(); ++i)
    EXPECT_NEAR(run.replans[i].time - run.replans[i - 1].time, step, 1e-9);
  EXPECT_EQ(run.driven_length, reference.driven_length);
  EXPECT_FALSE(run.max_deviation);
}

TEST(LoopModes, BadParametersNameTheFieldAndTheValue) {
  auto message = [](LoopParams params) {
    try {
      validate(params);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  LoopParams p;
  p.replan_deviation = 0.0;
  EXPECT_EQ(message(p), "replan_deviation = 0: must be in (0, 10] m");
  p.replan_deviation = 10.5;
  EXPECT_EQ(message(p), "replan_deviation = 10.5: must be in (0, 10] m");
  p = {};
  p.max_replans = 0;
  EXPECT_EQ(message(p), "max_replans = 0: must be in 1..100000");
  p = {};
  p.follower.lateral = -1.0;
  EXPECT_EQ(message(p), "follower.lateral = -1: must be in [0, 100] 1/m^2");
  p = {};
  p.substeps = 0;
  EXPECT_EQ(message(p), "substeps = 0: must be in 1..100000");
  EXPECT_EQ(message(LoopParams{}), "accepted");
}

}  // namespace
}  // namespace tentacles
