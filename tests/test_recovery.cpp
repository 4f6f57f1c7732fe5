// Issue 13 points 2, 5 and 8: the turn on the spot (its sweep against a closed form and brute force), the
// recovery from a corner, the final approach, the goal heading, the footprint's safety margin, and Norma
// through a doorway; points 5 and 7: the recovery's straight reverse and its own margin. The driving tests
// are evidence, not consistency checks: closed loop (drive_closed_loop) on the realistic model (latency,
// motor lag, wheel noise that the planner does not integrate), over seeded runs, the unpadded footprint
// checked all the way.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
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
using test::uniform;
using test::with_shapes;

constexpr double kPi = std::numbers::pi;

// The project's indoor settings (scenarios/corridor.yaml): speed set 0 at 0.25 m/s, a tenth of the lengths.
PlannerConfig indoor() {
  PlannerConfig c;
  c.pattern.length_scale = 0.1;
  c.time_weight = 0.25;
  c.arrival_tolerance = 0.5;
  return c;
}

RobotModelParams realistic(std::uint64_t seed) {
  RobotModelParams model = documented_realistic_model();
  model.noise_seed = seed;
  return model;
}

// The margin that covers what the realistic model strays from the forecast over one decision.
double margin_for(const Robot& robot, const RobotModelParams& model, const ClosedLoopParams& loop,
                  const PlannerConfig& config) {
  const double speed = SpeedSet(config.pattern, config.speed_set).speed();
  return tracking_margin(robot, model, loop, speed, robot.footprint.circumscribed_radius());
}

bool collided(const ClosedLoopResult& r) {
  for (const auto& c : r.collision)
    if (c) return true;
  return false;
}

// --- the rotation sweep ---------------------------------------------------------------------------------

// Norma (0.915 x 0.635 m about the axle) turning toward a wall x >= d in front of it: its corner at radius R
// = hypot(0.4575, 0.3175), at angle φ0 = atan(0.3175 / 0.4575) off the axis, reaches x = d after turning
// φ0 - acos(d / R). The sweep fails within the grid's and the sweep's margins of that angle.
TEST(RotationSweep, NormaTurningTowardAWallFailsWhereItsCornerReachesIt) {
  const Robot norma_robot = norma();
  const double half_length = 0.4575, half_width = 0.3175, resolution = 0.01;
  const double radius = std::hypot(half_length, half_width), corner = std::atan2(half_width, half_length);
  for (const double d : {0.48, 0.5, 0.52, 0.54}) {
    const World world =
        with_shapes(empty_world(6.0, 6.0, resolution), {Rectangle{{3.0 + d + 1.0, 3.0}, 2.0, 6.0}});
    const CollisionChecker checker(prepare(world), norma_robot);
    const Pose pose{3.0, 3.0, 0.0};
    ASSERT_EQ(checker.check_pose(pose), Elimination::none) << d;
    const double expected = corner - std::acos(d / radius);
    for (const int direction : {1, -1}) {
      const RotationSweepResult r = checker.sweep_rotation(pose, direction * kPi / 2.0);
      ASSERT_EQ(r.reason, Elimination::obstacle) << d;
      // Up to about 1.5 cells early (the grown footprint and the cell edges), never late.
      EXPECT_LE(std::abs(r.turned), expected + 1e-9 + 0.02 / radius) << d;
      EXPECT_GE(std::abs(r.turned), corner - std::acos((d - 1.5 * resolution) / radius) - 0.02 / radius) << d;
      EXPECT_EQ(r.turned > 0.0, direction > 0) << d;
    }
    // Turning by less than that is free.
    EXPECT_EQ(checker.sweep_rotation(pose, 0.5 * expected).reason, Elimination::none) << d;
  }
}

// Sound on random worlds: a turn that the sweep passes has every pose along it free, checked exactly at
// 2000 headings; one with a colliding pose among them fails.
TEST(RotationSweep, PassesOnlyTurnsWhosePosesAreAllFree) {
  std::mt19937_64 rng(13);
  int free = 0, blocked = 0;
  for (int i = 0; i < 500; ++i) {
    const World world = test::random_small_world(rng, 6.0, 0.05, 10);
    const CollisionChecker checker(prepare(world), norma());
    const Pose pose{uniform(rng, 1.2, 4.8), uniform(rng, 1.2, 4.8), uniform(rng, -kPi, kPi)};
    if (checker.check_pose(pose) != Elimination::none) continue;
    const double turn = uniform(rng, -2.0 * kPi, 2.0 * kPi);
    const RotationSweepResult r = checker.sweep_rotation(pose, turn);
    bool any = false;
    for (int k = 0; k <= 2000 && !any; ++k)
      any = checker.check_pose({pose.x, pose.y, pose.theta + turn * k / 2000.0}) != Elimination::none;
    if (any) EXPECT_NE(r.reason, Elimination::none) << i;
    if (r.reason == Elimination::none) {
      EXPECT_FALSE(any) << i;
      EXPECT_EQ(r.turned, turn);
      ++free;
    } else {
      ++blocked;
    }
  }
  EXPECT_GT(free, 15) << blocked;
  EXPECT_GT(blocked, 15) << free;
}

TEST(RotationSweep, RefusesABadTurn) {
  const CollisionChecker checker(prepare(empty_world(4.0, 4.0, 0.05)), norma());
  try {
    checker.sweep_rotation({2.0, 2.0, 0.0}, 20.0);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "turn = 20: must be in [-12.566370614359172, 12.566370614359172] rad");
  }
}

// --- the footprint's safety margin ----------------------------------------------------------------------

TEST(FootprintMargin, PadsTheFootprintThatThePlannerChecks) {
  const auto map = prepare(empty_world(6.0, 6.0, 0.05));
  PlannerConfig config = indoor();
  config.footprint_margin = 0.1;
  const Planner planner(map, norma(), config);
  const Footprint expected = inflate(norma().footprint, 0.1);
  ASSERT_EQ(planner.checker().robot().footprint.vertices.size(), expected.vertices.size());
  for (std::size_t i = 0; i < expected.vertices.size(); ++i) {
    EXPECT_EQ(planner.checker().robot().footprint.vertices[i].x, expected.vertices[i].x);
    EXPECT_EQ(planner.checker().robot().footprint.vertices[i].y, expected.vertices[i].y);
  }
  // A wall 0.52 m ahead of the axle: Norma's front (0.4575 m) clears it, padded by 0.1 it does not.
  const World wall = with_shapes(empty_world(6.0, 6.0, 0.01), {Rectangle{{3.0 + 0.52 + 0.5, 3.0}, 1.0, 6.0}});
  const Planner plain(prepare(wall), norma(), indoor()), padded_planner(prepare(wall), norma(), config);
  EXPECT_TRUE(plain.check_start({{3.0, 3.0, 0.0}, 0.0}).valid);
  EXPECT_FALSE(padded_planner.check_start({{3.0, 3.0, 0.0}, 0.0}).valid);
  config.footprint_margin = 1.5;
  try {
    Planner(map, norma(), config);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "footprint_margin = 1.5: must be in [0, 1] m");
  }
}

// --- recovery from a corner -----------------------------------------------------------------------------

// A corner: two walls meeting at (5, 5), the chair 1.3 m from it facing it (45 degrees), the goal behind.
struct Corner {
  World world = with_shapes(empty_world(8.0, 8.0, 0.05),
                            {Rectangle{{2.5, 5.5}, 7.0, 1.0}, Rectangle{{5.5, 2.5}, 1.0, 7.0}});
  std::shared_ptr<const CollisionMap> map = prepare(world);
  MotionState start{{5.0 - 1.3 * std::cos(kPi / 4), 5.0 - 1.3 * std::sin(kPi / 4), kPi / 4}, 0.0};
  Vec2 goal{1.5, 2.0};
};

// Every tentacle is blocked there; without recovery the chair stops for good, with it the chair turns on the
// spot, then drives out and arrives: on every seed, with no collision of the unpadded footprint.
TEST(Recovery, APivotGetsTheChairOutOfACorner) {
  const Corner c;
  const CollisionChecker truth(c.map, norma());
  ClosedLoopParams loop;
  loop.time_limit = 120.0;
  PlannerConfig config = indoor();
  {
    const Planner planner(c.map, norma(), config);
    const StepResult step = planner.step(c.start, c.goal, 1.0, 0.0);
    ASSERT_FALSE(step.chosen) << "the corner must block every tentacle";
    EXPECT_EQ(drive_closed_loop(planner, truth, c.start, c.goal, realistic(1), loop).outcome,
              LoopOutcome::blocked);
  }
  config.pivot_recovery = true;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RobotModelParams model = realistic(seed);
    config.footprint_margin = margin_for(norma(), model, loop, config);
    const Planner planner(c.map, norma(), config);
    const ClosedLoopResult r = drive_closed_loop(planner, truth, c.start, c.goal, model, loop);
    EXPECT_EQ(r.outcome, LoopOutcome::arrived) << "seed " << seed << ": " << to_string(r.outcome);
    EXPECT_FALSE(collided(r)) << "seed " << seed;
    EXPECT_GT(r.turning_steps, 0) << "seed " << seed;
    EXPECT_GT(r.duration[static_cast<std::size_t>(Claim::turning)], 1.0) << "seed " << seed;
  }
}

// The first update of an online session, from rest at `start`.
SessionUpdate first_update(const Planner& planner, Vec2 goal, const MotionState& start) {
  SessionParams params;
  params.progress_timeout = 30.0;
  PlanningSession session(planner, goal, start, params);
  SessionInput input;
  input.measured = start;
  return session.update(input);
}

// Boxed in on every side so that no turn of 15 degrees or more is free: blocked, and the status says that
// recovery failed.
TEST(Recovery, SaysSoWhenNoTurnIsFree) {
  // A slot 0.7 m wide and 1.0 m long around Norma (0.635 x 0.915): it fits, but cannot turn.
  const World world = with_shapes(empty_world(6.0, 6.0, 0.01), {Rectangle{{3.0, 3.0 + 0.35 + 0.5}, 6.0, 1.0},
                                                                Rectangle{{3.0, 3.0 - 0.35 - 0.5}, 6.0, 1.0},
                                                                Rectangle{{3.0 + 0.5 + 0.5, 3.0}, 1.0, 6.0}});
  PlannerConfig config = indoor();
  config.pivot_recovery = true;
  const Planner planner(prepare(world), norma(), config);
  const SessionUpdate u = first_update(planner, {0.5, 3.0}, {{3.0, 3.0, 0.0}, 0.0});
  EXPECT_EQ(u.status, SessionStatus::blocked);
  EXPECT_NE(u.message.find("recovery failed: no turn on the spot"), std::string::npos) << u.message;
  EXPECT_EQ(u.command.speed, 0.0);
  EXPECT_EQ(u.command.yaw_rate, 0.0);
}

// Issue 14: a rear-aware recovery turns only as far as the caller's seen_turn says was seen free: toward
// the side seen, or not at all; and a turn under way that would sweep further is refused.
TEST(Recovery, TurnsOnlyTowardWhatWasSeenFree) {
  const Corner c;
  PlannerConfig config = indoor();
  config.pivot_recovery = true;
  const Planner planner(c.map, norma(), config);
  auto update_with = [&](std::function<double(const Pose&, double)> seen) {
    SessionParams params;
    params.progress_timeout = 30.0;
    PlanningSession session(planner, c.goal, c.start, params);
    SessionInput input;
    input.measured = c.start;
    input.seen_turn = std::move(seen);
    return session.update(input);
  };
  const SessionUpdate free = update_with({});
  ASSERT_EQ(free.status, SessionStatus::recovering) << free.message;
  const double way = free.command.yaw_rate > 0.0 ? 1.0 : -1.0;
  // That side unseen: the other way, if the map leaves it free (the corner is symmetric about the chair).
  int asked = 0;
  const SessionUpdate other = update_with([&](const Pose&, double turn) {
    ++asked;
    return turn * way > 0.0 ? 0.0 : std::abs(turn);
  });
  EXPECT_GT(asked, 0);
  ASSERT_EQ(other.status, SessionStatus::recovering) << other.message;
  EXPECT_LT(other.command.yaw_rate * way, 0.0) << other.message;
  // Seen 20 degrees each way: less than a 15-degree heading plus the tolerance on neither side? 15 + the
  // 0.1 rad tolerance is 23.7 degrees: no heading is reached, so no turn.
  const SessionUpdate none =
      update_with([](const Pose&, double turn) { return std::min(std::abs(turn), 0.35); });
  EXPECT_EQ(none.status, SessionStatus::blocked) << none.message;
  EXPECT_NE(none.message.find("recovery failed: no turn on the spot"), std::string::npos) << none.message;
  EXPECT_EQ(none.command.yaw_rate, 0.0);
}

// --- the final approach and the goal heading ------------------------------------------------------------

// In open space, with an arrival tolerance of 0.2 m, goals 0.5 and 0.7 m from the chair at twelve bearings
// all around: the plain planner circles some of them until the progress timeout (measured on 2026-12-15: 4
// of 24, those 45 degrees to either side, each after more than 30 s and 7 m of driving); with the final
// approach within 2 m, every one is reached, without a collision.
TEST(FinalApproach, ArrivesInOpenSpaceWhereThePlainPlannerCircles) {
  const auto map = prepare(empty_world(14.0, 14.0, 0.05));
  const CollisionChecker truth(map, norma());
  ClosedLoopParams loop;
  loop.time_limit = 90.0;
  const MotionState start{{7.0, 7.0, 0.0}, 0.0};
  PlannerConfig plain = indoor();
  plain.arrival_tolerance = 0.2;
  PlannerConfig approach = plain;
  approach.final_approach_distance = 2.0;
  const Planner plain_planner(map, norma(), plain), approach_planner(map, norma(), approach);
  int plain_arrived = 0, approach_arrived = 0, goals = 0;
  for (const double distance : {0.5, 0.7})
    for (int k = 0; k < 12; ++k) {
      const double bearing = -kPi + (k + 0.5) * kPi / 6.0;
      const Vec2 goal{7.0 + distance * std::cos(bearing), 7.0 + distance * std::sin(bearing)};
      const std::string what =
          "goal " + std::to_string(distance) + " m at " + std::to_string(bearing) + " rad";
      ++goals;
      const RobotModelParams model = realistic(static_cast<std::uint64_t>(k + 1));
      const ClosedLoopResult p = drive_closed_loop(plain_planner, truth, start, goal, model, loop);
      const ClosedLoopResult a = drive_closed_loop(approach_planner, truth, start, goal, model, loop);
      plain_arrived += p.outcome == LoopOutcome::arrived;
      approach_arrived += a.outcome == LoopOutcome::arrived;
      if (p.outcome != LoopOutcome::arrived) EXPECT_GT(p.driven_length, 5.0) << what << ": it circled";
      EXPECT_EQ(a.outcome, LoopOutcome::arrived) << what << ": " << to_string(a.outcome);
      EXPECT_LT(a.time, 15.0) << what;
      EXPECT_FALSE(collided(a)) << what;
    }
  EXPECT_LT(plain_arrived, goals) << "the plain planner reached every goal: nothing to show";
  EXPECT_EQ(approach_arrived, goals);
}

// After arrival the chair turns on the spot to the goal heading, within the yaw tolerance (and what the
// latency and the motor lag add after the stop), from headings all around.
TEST(GoalHeading, IsReachedByATurnOnTheSpot) {
  const auto map = prepare(empty_world(12.0, 12.0, 0.05));
  const CollisionChecker truth(map, norma());
  const PlannerConfig config = indoor();
  const Planner planner(map, norma(), config);
  const MotionState start{{3.0, 6.0, 0.0}, 0.0};
  const Vec2 goal{7.0, 6.0};
  for (const double yaw : {kPi / 2.0, -kPi / 2.0, 3.0, -2.0, 0.05}) {
    ClosedLoopParams loop;
    loop.goal_yaw = yaw;
    std::vector<LoopTick> trace;
    const ClosedLoopResult r = drive_closed_loop(planner, truth, start, goal, realistic(7), loop, &trace);
    ASSERT_EQ(r.outcome, LoopOutcome::arrived) << yaw;
    const Pose& end = trace.back().state.pose;
    EXPECT_LE(std::hypot(end.x - goal.x, end.y - goal.y), config.arrival_tolerance + 0.1) << yaw;
    EXPECT_LE(std::abs(std::remainder(end.theta - yaw, 2.0 * kPi)), 0.15) << yaw;
    EXPECT_FALSE(collided(r));
  }
}

// --- Norma through a doorway ----------------------------------------------------------------------------

// A 1.8 m hallway running east (y in [1, 2.8]), and in its north wall a 0.9 m doorway (x in [5.55, 6.45])
// into a room. Norma starts in the hallway heading east and must end in the room. Heuristic route, closed
// loop, the realistic model, the turn on the spot for recovery.
TEST(Doorway, NormaPassesA09mDoorwayOffA18mHallway) {
  const double door_left = 5.55, door_right = 6.45, wall_low = 2.8, wall_high = 3.0;
  const World world = with_shapes(
      empty_world(10.0, 7.0, 0.02),
      {Rectangle{{5.0, 0.5}, 10.0, 1.0},  // the hallway's south wall
       Rectangle{{door_left / 2.0, (wall_low + wall_high) / 2.0}, door_left, 0.2},
       Rectangle{{(door_right + 10.0) / 2.0, (wall_low + wall_high) / 2.0}, 10.0 - door_right, 0.2}});
  const auto map = prepare(world);
  const CollisionChecker truth(map, norma());
  ClosedLoopParams loop;
  loop.time_limit = 120.0;
  PlannerConfig config = indoor();
  config.heuristic = Heuristic::route;
  config.pivot_recovery = true;
  config.final_approach_distance = 1.0;
  const MotionState start{{1.0, 1.9, 0.0}, 0.0};
  const Vec2 goal{6.0, 4.5};
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RobotModelParams model = realistic(seed);
    config.footprint_margin = margin_for(norma(), model, loop, config);
    const Planner planner(map, norma(), config);
    const ClosedLoopResult r = drive_closed_loop(planner, truth, start, goal, model, loop);
    EXPECT_EQ(r.outcome, LoopOutcome::arrived) << "seed " << seed << ": " << to_string(r.outcome);
    EXPECT_FALSE(collided(r)) << "seed " << seed;
  }
}

// --- issue 13 points 5 and 7: the straight reverse and the recovery's own margin ------------------------
// Each test drives a few runs of under 30 s of robot time.

// indoor() with the route heuristic and the turn on the spot.
PlannerConfig indoor_recovery() {
  PlannerConfig c = indoor();
  c.heuristic = Heuristic::route;
  c.pivot_recovery = true;
  return c;
}

double margin_at(const Robot& robot, const RobotModelParams& model, const ClosedLoopParams& loop,
                 double speed) {
  return tracking_margin(robot, model, loop, speed, robot.footprint.circumscribed_radius());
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
    const SessionUpdate u = first_update(planner, {5.5, 3.0}, {{3.0, 3.0, 0.0}, 0.0});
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

// The ROS node replaces its GoalSession's planner in place on every new live map (Planner::with_map), and
// its checkers with it. A manoeuvre under way with the recovery's margin must go on being checked with the
// new planner's recovery_checker(), never the old one's: the session once kept a pointer to the old, freed
// checker (AddressSanitizer found it in the node: heap-use-after-free in sweep_rotation during a turn).
TEST(RecoveryMargin, FollowsAPlannerReplacedInPlace) {
  const Robot robot = jackal();
  const auto map = prepare(
      with_shapes(empty_world(6.0, 6.0, 0.02), {Rectangle{{3.0 + 0.21 + 0.06 + 0.25, 3.0}, 0.5, 1.2}}));
  PlannerConfig config = indoor_recovery();
  config.heuristic = Heuristic::euclidean;
  config.footprint_margin = 0.08;
  config.recovery_margin = 0.03;
  config.reverse_distance = 0.3;
  const MotionState start{{3.0, 3.0, 0.0}, 0.0};
  Planner planner(map, robot, config);
  SessionParams params;
  params.progress_timeout = 30.0;
  PlanningSession session(planner, {5.0, 3.0}, start, params);
  SessionInput input;
  input.measured = start;
  SessionUpdate u = session.update(input);
  ASSERT_EQ(u.status, SessionStatus::recovering) << u.message;
  ASSERT_EQ(&session.manoeuvre_checker(), planner.recovery_checker());
  const CollisionChecker* const old = planner.recovery_checker();
  planner = Planner(map, robot, config);  // as GoalSession::planner = planner_->with_map(merged)
  ASSERT_NE(planner.recovery_checker(), old);
  EXPECT_EQ(&session.manoeuvre_checker(), planner.recovery_checker());
  input.time = 0.1;
  u = session.update(input);
  EXPECT_EQ(u.status, SessionStatus::recovering) << u.message;
  EXPECT_EQ(&session.manoeuvre_checker(), planner.recovery_checker());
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
