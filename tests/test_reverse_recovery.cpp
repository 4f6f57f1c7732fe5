// Issue 13 points 5 and 7: the recovery's straight reverse and its own margin where the padded footprint
// overlaps something already. Evidence, not consistency checks: closed loop (drive_closed_loop) on the
// realistic model (latency, motor lag, wheel noise that the planner does not integrate), over seeded runs,
// the unpadded footprint checked all the way. Each test drives a few runs of under 30 s of robot time.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "random_worlds.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/error.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/session.hpp"
#include "tentacles/speed_set.hpp"

namespace tentacles {
namespace {

using test::prepare;
using test::with_shapes;

constexpr double kPi = std::numbers::pi;

// The project's indoor settings at speed set 0 (0.25 m/s), a tenth of the lengths, the route heuristic and
// the turn on the spot.
PlannerConfig indoor_recovery() {
  PlannerConfig c;
  c.pattern.length_scale = 0.1;
  c.time_weight = 0.25;
  c.arrival_tolerance = 0.5;
  c.heuristic = Heuristic::route;
  c.pivot_recovery = true;
  return c;
}

RobotModelParams realistic(std::uint64_t seed) {
  RobotModelParams model = documented_realistic_model();
  model.noise_seed = seed;
  return model;
}

double margin_at(const Robot& robot, const RobotModelParams& model, const ClosedLoopParams& loop,
                 double speed) {
  return tracking_margin(robot, model, loop, speed, robot.footprint.circumscribed_radius());
}

bool collided(const ClosedLoopResult& r) {
  for (const auto& c : r.collision)
    if (c) return true;
  return false;
}

// A dead end for the Jackal (0.42 x 0.33 m): a slot 0.5 m wide along x, closed at x = 4, too narrow for
// any turn on the spot (a turn needs twice the half-diagonal, 0.534 m); the Jackal inside it facing the
// closed end, the goal behind it, outside the slot.
struct DeadEnd {
  static constexpr double kHalfWidth = 0.25, kOpenAt = 2.5, kClosedAt = 4.0;
  World world = with_shapes(empty_world(6.0, 6.0, 0.02),
                            {Rectangle{{(kOpenAt + 6.0) / 2.0, 3.0 + kHalfWidth + 0.5}, 6.0 - kOpenAt, 1.0},
                             Rectangle{{(kOpenAt + 6.0) / 2.0, 3.0 - kHalfWidth - 0.5}, 6.0 - kOpenAt, 1.0},
                             Rectangle{{kClosedAt + 1.0, 3.0}, 2.0, 2.0 * kHalfWidth}});
  std::shared_ptr<const CollisionMap> map = prepare(world);
  MotionState start{{3.6, 3.0, 0.0}, 0.0};
  Vec2 goal{1.0, 4.0};
};

// A pivot cannot leave the slot: without the reverse the recovery fails and the Jackal stops for good; with
// it, the Jackal drives straight back out of the slot (several reverses: each ends where the planner is
// still blocked), turns and arrives, on every seed, with no collision of its own footprint.
TEST(ReverseRecovery, BacksOutOfADeadEndThatAPivotCannotLeave) {
  const DeadEnd d;
  const Robot robot = jackal();
  const CollisionChecker truth(d.map, robot);
  ClosedLoopParams loop;
  loop.time_limit = 60.0;
  PlannerConfig config = indoor_recovery();
  config.footprint_margin = margin_at(robot, realistic(1), loop, SpeedSet(config.pattern, 0).speed());
  {
    const Planner planner(d.map, robot, config);
    ASSERT_TRUE(planner.check_start(d.start).valid);
    ASSERT_FALSE(planner.step(d.start, d.goal, 1.0, 0.0).chosen) << "the dead end must block every tentacle";
    EXPECT_EQ(planner.checker().sweep_rotation(d.start.pose, kPi / 12.0).reason, Elimination::obstacle);
    EXPECT_EQ(planner.checker().sweep_rotation(d.start.pose, -kPi / 12.0).reason, Elimination::obstacle);
    EXPECT_EQ(drive_closed_loop(planner, truth, d.start, d.goal, realistic(1), loop).outcome,
              LoopOutcome::blocked);
  }
  config.reverse_distance = 0.3;
  config.reverse_speed = 0.1;
  const Planner planner(d.map, robot, config);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    std::vector<LoopTick> trace;
    const ClosedLoopResult r =
        drive_closed_loop(planner, truth, d.start, d.goal, realistic(seed), loop, &trace);
    EXPECT_EQ(r.outcome, LoopOutcome::arrived) << "seed " << seed << ": " << to_string(r.outcome);
    EXPECT_FALSE(collided(r)) << "seed " << seed;
    // It left the slot backwards: every tick before the axle passed the slot's mouth (less the half-length)
    // with a clear turn ran at a speed <= 0 and a heading within noise of the start's.
    double least_x = INFINITY, most_back = 0.0;
    for (const LoopTick& tick : trace) {
      if (tick.state.pose.x > DeadEnd::kOpenAt - 0.3) {
        EXPECT_LE(tick.command.speed, 0.0) << "seed " << seed << " at t = " << tick.state.time;
        EXPECT_LT(std::abs(tick.state.pose.theta), 0.1) << "seed " << seed << " at t = " << tick.state.time;
      }
      least_x = std::min(least_x, tick.state.pose.x);
      most_back = std::min(most_back, tick.state.speed);
    }
    EXPECT_LT(most_back, -0.05) << "seed " << seed;
    EXPECT_LT(least_x, DeadEnd::kOpenAt - 0.27) << "seed " << seed << ": it never left the slot";
  }
}

// The recovery in a session, one update: in a box that the Jackal fits but cannot turn in, the session
// reverses (a command (-reverse_speed, 0), status recovering) when the free way behind holds a reverse of
// kMinReverse and its allowance, else it stops, saying that neither a turn nor a reverse is free.
TEST(ReverseRecovery, ASessionReversesOnlyWhereTheWayBackIsFree) {
  for (const double back_gap : {0.25, 0.06}) {
    // Slot walls 0.06 m from the Jackal's sides, an end wall 0.1 m ahead of it and one back_gap behind.
    const double half_width = 0.165 + 0.06, front = 3.0 + 0.21 + 0.1, back = 3.0 - 0.21 - back_gap;
    const World world =
        with_shapes(empty_world(6.0, 6.0, 0.01),
                    {Rectangle{{3.0, 3.0 + half_width + 0.5}, 6.0, 1.0},
                     Rectangle{{3.0, 3.0 - half_width - 0.5}, 6.0, 1.0},
                     Rectangle{{front + 0.5, 3.0}, 1.0, 2.0}, Rectangle{{back - 0.5, 3.0}, 1.0, 2.0}});
    PlannerConfig config = indoor_recovery();
    config.heuristic = Heuristic::euclidean;
    config.reverse_distance = 0.3;
    config.reverse_speed = 0.12;
    const Planner planner(prepare(world), jackal(), config);
    SessionParams params;
    params.progress_timeout = 30.0;
    const MotionState start{{3.0, 3.0, 0.0}, 0.0};
    PlanningSession session(planner, {5.5, 3.0}, start, params);
    SessionInput input;
    input.measured = start;
    const SessionUpdate u = session.update(input);
    if (back_gap > 0.1) {
      EXPECT_EQ(u.status, SessionStatus::recovering) << u.message;
      EXPECT_EQ(u.command.speed, -0.12);
      EXPECT_EQ(u.command.yaw_rate, 0.0);
      // What is free behind, less the allowance: 0.2 m, short by the sweep's margins (a cell or two).
      const std::size_t at = u.message.find("reversing at 0.12 m/s, ");
      ASSERT_NE(at, std::string::npos) << u.message;
      const double to_go = std::stod(u.message.substr(at + 23));
      EXPECT_LE(to_go, back_gap - kReverseStopAllowance + 1e-9) << u.message;
      EXPECT_GE(to_go, back_gap - kReverseStopAllowance - 0.03) << u.message;
    } else {
      EXPECT_EQ(u.status, SessionStatus::blocked) << u.message;
      EXPECT_EQ(u.command.speed, 0.0);
      EXPECT_NE(u.message.find("no turn on the spot of up to 165 degrees either way is free, nor a reverse"),
                std::string::npos)
          << u.message;
    }
  }
}

// The Jackal 0.06 m from a wall ahead, its footprint padded by 0.08 m for the planner: the padded footprint
// overlaps the wall at the start, so every tentacle, turn and reverse fails at its first pose and the
// Jackal stops for good. With the recovery's margin (the tracking error of the slow reverse, about 3 cm) it
// reverses until the padded footprint is free, then drives round the wall and arrives; on every seed, with
// no collision of its own footprint.
TEST(RecoveryMargin, GetsThePaddedFootprintOffAWallItOverlaps) {
  const Robot robot = jackal();
  const World world =
      with_shapes(empty_world(6.0, 6.0, 0.02), {Rectangle{{3.0 + 0.21 + 0.06 + 0.25, 3.0}, 0.5, 1.2}});
  const auto map = prepare(world);
  const CollisionChecker truth(map, robot);
  ClosedLoopParams loop;
  loop.time_limit = 60.0;
  PlannerConfig config = indoor_recovery();
  config.footprint_margin = 0.08;
  config.reverse_distance = 0.3;
  const MotionState start{{3.0, 3.0, 0.0}, 0.0};
  const Vec2 goal{5.0, 3.0};
  {
    const Planner planner(map, robot, config);
    ASSERT_NE(planner.checker().sweep_rotation(start.pose, 0.0).reason, Elimination::none);
    ASSERT_EQ(truth.check_pose(start.pose), Elimination::none);
    EXPECT_EQ(drive_closed_loop(planner, truth, start, goal, realistic(1), loop).outcome,
              LoopOutcome::blocked);
  }
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RobotModelParams model = realistic(seed);
    config.recovery_margin = margin_at(robot, model, loop, config.reverse_speed);
    ASSERT_LT(config.recovery_margin, 0.035);
    const Planner planner(map, robot, config);
    ASSERT_NE(planner.recovery_checker(), nullptr);
    EXPECT_EQ(planner.recovery_checker()->sweep_rotation(start.pose, 0.0).reason, Elimination::none);
    const ClosedLoopResult r = drive_closed_loop(planner, truth, start, goal, model, loop);
    EXPECT_EQ(r.outcome, LoopOutcome::arrived) << "seed " << seed << ": " << to_string(r.outcome);
    EXPECT_FALSE(collided(r)) << "seed " << seed;
    EXPECT_GT(r.turning_steps, 0) << "seed " << seed;
  }
}

TEST(RecoveryMargin, IsRefusedAboveTheFootprintMarginAndTheReverseOutOfRange) {
  const auto map = prepare(empty_world(4.0, 4.0, 0.05));
  PlannerConfig config = indoor_recovery();
  config.footprint_margin = 0.05;
  config.recovery_margin = 0.06;
  auto refused = [&](const char* message) {
    try {
      Planner(map, jackal(), config);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const InvalidArgument& e) {
      EXPECT_STREQ(e.what(), message);
    }
  };
  refused("recovery_margin = 0.06: must be -1 (never) or in [0, 0.05] m (at most footprint_margin)");
  config.recovery_margin = 0.05;
  EXPECT_NO_THROW(Planner(map, jackal(), config));
  config.reverse_distance = 11.0;
  refused("reverse_distance = 11: must be in [0, 10] m");
  config.reverse_distance = 0.3;
  config.reverse_speed = 0.0;
  refused("reverse_speed = 0: must be in [0.01, 50] m/s");
}

}  // namespace
}  // namespace tentacles
