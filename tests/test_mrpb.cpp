// Issue 13 point 7 (MRPB): what Norma needs in MRPB's narrow passages on its 0.1 m maps. The thin sweep
// margin (PlannerConfig::sweep_margin) is checked for soundness against brute force (every pose along a
// passed sweep, 1 mm apart, checked exactly), and for what it changes by driving: closed loop
// (drive_closed_loop) on the realistic model (latency, motor lag, wheel noise that the planner does not
// integrate), over seeded runs, the unpadded footprint checked all the way. Evidence, not a consistency
// check.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "random_worlds.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/error.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/speed_set.hpp"

namespace tentacles {
namespace {

constexpr double kPi = std::numbers::pi;

bool collided(const ClosedLoopResult& r) {
  for (const auto& c : r.collision)
    if (c) return true;
  return false;
}

// On random worlds at MRPB's 0.1 m cells, a sweep with a 1 cm margin that passes a tentacle has every pose
// along it free (checked exactly every millimetre), and where it fails the last sample before is free: the
// thinner margin with the closer samples cannot tunnel. The same for turns on the spot.
TEST(SweepMargin, AThinMarginPassesOnlyFreePoses) {
  std::mt19937_64 rng(7);
  int passed = 0, failed = 0, turns_passed = 0;
  for (int i = 0; i < 300; ++i) {
    const World world = test::random_small_world(rng, 8.0, 0.1, 12);
    const auto map = test::prepare(world);
    const CollisionChecker thin(map, norma(), CheckMode::fast, 0.01);
    const Pose pose{test::uniform(rng, 1.5, 6.5), test::uniform(rng, 1.5, 6.5),
                    test::uniform(rng, -kPi, kPi)};
    if (thin.check_pose(pose) != Elimination::none) continue;
    const double curvature = test::uniform(rng, -2.5, 2.5), length = test::uniform(rng, 0.3, 3.0);
    const Method method = i % 2 == 0 ? Method::modified : Method::classic;
    const Tentacle tentacle(method, MotionState{pose, test::uniform(rng, -0.2, 0.2)},
                            TentacleSpec{0, 0.25, curvature, length, norma().rotational_acceleration});
    const SweepResult r = thin.sweep(tentacle, length);
    const double free_to = r.reason == Elimination::none ? length : r.free_length;
    for (double s = 0.0; s <= free_to; s += 0.001)
      ASSERT_EQ(thin.check_pose(tentacle.state_at(s).pose), Elimination::none) << i << " at " << s;
    ++(r.reason == Elimination::none ? passed : failed);
    const double turn = test::uniform(rng, -kPi, kPi);
    const RotationSweepResult t = thin.sweep_rotation(pose, turn);
    if (t.reason == Elimination::none) {
      ++turns_passed;
      for (int k = 0; k <= 2000; ++k)
        ASSERT_EQ(thin.check_pose({pose.x, pose.y, pose.theta + turn * k / 2000.0}), Elimination::none) << i;
    }
  }
  EXPECT_GT(passed, 20) << failed;
  EXPECT_GT(failed, 20) << passed;
  EXPECT_GT(turns_passed, 20);
}

// The default grows the footprint by 0.45 cells; a thin margin by at most that, never more.
TEST(SweepMargin, IsTheSmallerOfItAndHalfACellAndIsChecked) {
  const auto map = test::prepare(empty_world(4.0, 4.0, 0.1));
  const Pose pose{2.0, 2.0, 0.0};
  // clearance() adds the margin back to what the grown outline has: the same answer within a cell's
  // rounding either way, so compare the two on a pose far from everything (the map's edge 1.44 m away).
  const double by_default = CollisionChecker(map, norma()).clearance(pose);
  const double thin = CollisionChecker(map, norma(), CheckMode::fast, 0.01).clearance(pose);
  const double coarse = CollisionChecker(map, norma(), CheckMode::fast, 0.5).clearance(pose);
  EXPECT_NEAR(thin, by_default, 0.1);
  EXPECT_EQ(coarse, by_default);  // 0.5 m is above 0.45 cells: the default
  for (const double bad : {0.0005, 1.5, -0.01}) {
    try {
      CollisionChecker(map, norma(), CheckMode::fast, bad);
      FAIL() << bad;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("sweep_margin = "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("must be 0 (0.45 cells) or in [0.001, 1] m"), std::string::npos)
          << e.what();
    }
    PlannerConfig config;
    config.sweep_margin = bad;
    EXPECT_THROW(validate(config), InvalidArgument) << bad;
  }
}

// A wall across a 0.1 m map with a 0.8 m gap, Norma (0.635 m wide) 2.5 m before it heading for a goal
// 2.5 m beyond, the planner's footprint padded by 5 cm a side (the tracking margin and some): with the
// default sweep margin (4.5 cm) the padded, grown chair is 0.825 m wide and the gap is closed to it; with a
// 1 cm margin it is 0.755 m wide and drives through, on every seed, without a collision of the plain
// footprint. The thesis's indoor set 0 (0.25 m/s), closed loop, the realistic model. About a second.
TEST(SweepMargin, NormaDrivesThroughAGapThatTheDefaultMarginCloses) {
  // Cells at 0.1 m; the free cells of the gap have centres 2.65 ... 3.35, so the gap is [2.6, 3.4].
  const World world = test::with_shapes(
      empty_world(6.0, 8.0, 0.1), {Rectangle{{1.29, 4.0}, 2.58, 0.4}, Rectangle{{4.71, 4.0}, 2.58, 0.4}});
  const auto map = test::prepare(world);
  const CollisionChecker truth(map, norma());
  ClosedLoopParams loop;
  loop.time_limit = 60.0;
  loop.progress_timeout = 10.0;
  PlannerConfig config;
  config.pattern.length_scale = 0.1;
  config.time_weight = 0.25;
  config.arrival_tolerance = 0.5;
  config.heuristic = Heuristic::route;
  config.pivot_recovery = true;
  const MotionState start{{3.0, 1.5, kPi / 2.0}, 0.0};
  const Vec2 goal{3.0, 6.5};
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    RobotModelParams model = documented_realistic_model();
    model.noise_seed = seed;
    const double speed = SpeedSet(config.pattern, config.speed_set).speed();
    const double tracking =
        tracking_margin(norma(), model, loop, speed, norma().footprint.circumscribed_radius());
    ASSERT_LT(tracking, 0.05);
    config.footprint_margin = 0.05;
    config.sweep_margin = 0.0;
    std::vector<LoopTick> trace;
    const ClosedLoopResult closed =
        drive_closed_loop(Planner(map, norma(), config), truth, start, goal, model, loop, &trace);
    EXPECT_NE(closed.outcome, LoopOutcome::arrived) << "seed " << seed;
    EXPECT_FALSE(collided(closed)) << "seed " << seed;
    // It never gets through: the axle never passes the wall's far side (y = 4.2).
    double furthest = 0.0;
    for (const LoopTick& tick : trace) furthest = std::max(furthest, tick.state.pose.y);
    EXPECT_LT(furthest, 4.2) << "seed " << seed;
    config.sweep_margin = 0.01;
    const ClosedLoopResult thin =
        drive_closed_loop(Planner(map, norma(), config), truth, start, goal, model, loop);
    EXPECT_EQ(thin.outcome, LoopOutcome::arrived) << "seed " << seed << ": " << to_string(thin.outcome);
    EXPECT_FALSE(collided(thin)) << "seed " << seed;
    EXPECT_GT(thin.driven_length, 4.5) << "seed " << seed;
  }
}

}  // namespace
}  // namespace tentacles
