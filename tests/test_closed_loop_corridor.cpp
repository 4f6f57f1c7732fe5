// Issue 11, point 7: the closed loop in the corridor that `tentacles corridor` uses
// (scenarios/corridor.yaml), under the realistic model, over seeded runs. Evidence, not a consistency check:
// the realistic model adds a latency, a motor lag and wheel noise that the planner does not integrate.

#include <gtest/gtest.h>

#include <filesystem>

#include "tentacles/closed_loop.hpp"
#include "tentacles/io/scenario.hpp"
#include "tentacles/replanning.hpp"

namespace tentacles {
namespace {

const std::filesystem::path kScenarios = TENTACLES_SOURCE_DIR "/scenarios";

struct Corridor {
  io::Scenario scenario = io::read_scenario(kScenarios / "corridor.yaml");
  std::shared_ptr<const CollisionMap> map = std::make_shared<const CollisionMap>(io::build_world(scenario));
  CollisionChecker truth{map, scenario.robot};  // the chair as it is, without the planner's padding
};

RobotModelParams realistic(std::uint64_t seed) {
  RobotModelParams model = documented_realistic_model();
  model.noise_seed = seed;
  return model;
}

// The planner pads the footprint by what the robot may stray from the checked path over one decision, as
// the ROS node's footprint_padding and tentacles safety do. `clearance_weight` > 0 adds the ClearanceCritic.
Planner padded_planner(const Corridor& c, Method method, const RobotModelParams& model,
                       const ClosedLoopParams& loop, double clearance_weight = 0.0) {
  PlannerConfig config = c.scenario.planner;
  config.method = method;
  config.clearance_weight = clearance_weight;
  Robot robot = c.scenario.robot;
  const double speed = SpeedSet(config.pattern, config.speed_set).speed();
  robot.footprint = inflate(
      robot.footprint, tracking_margin(robot, model, loop, speed, robot.footprint.circumscribed_radius()));
  return Planner(c.map, robot, config);
}

constexpr int kSeeds = 4;

// The chair in the corridor, closed loop, with room to spare (the ClearanceCritic, weight 10 per metre of
// shortfall below 0.3 m): it arrives on every seed (8 of the modified method, 4 of the classic), and never
// touches a wall. Measured on 2026-12-15: 16 of 16 seeds of the modified method and 8 of 8 of the classic
// arrive, with no commitment and no stop, the chair's footprint at least 0.096 m from the walls.
TEST(CorridorClosedLoop, WithRoomToSpareTheChairArrivesOnEverySeed) {
  const Corridor c;
  const ClosedLoopParams loop;  // 30 Hz, a planning step at 10 Hz
  for (Method method : {Method::modified, Method::classic})
    for (std::uint64_t seed = 1; seed <= (method == Method::modified ? 8u : 4u); ++seed) {
      const std::string what = std::string(to_string(method)) + ", seed " + std::to_string(seed);
      const RobotModelParams model = realistic(seed);
      const Planner planner = padded_planner(c, method, model, loop, 10.0);
      const ClosedLoopResult r =
          drive_closed_loop(planner, c.truth, c.scenario.start, c.scenario.destination, model, loop);
      EXPECT_EQ(r.outcome, LoopOutcome::arrived) << what << ": " << to_string(r.outcome);
      for (std::size_t claim = 0; claim < kClaimKinds; ++claim) {
        EXPECT_FALSE(r.collision[claim]) << what << ", " << to_string(static_cast<Claim>(claim));
        EXPECT_GT(r.closest[claim], 0.05) << what << ", " << to_string(static_cast<Claim>(claim));
      }
      EXPECT_GT(r.driven_length, 9.0) << what;
      EXPECT_LT(r.driven_length, 16.0) << what;
    }
}

// With the thesis's heuristic alone (d_g and t_path), the chair never touches a wall, whatever the noise: it
// arrives, or it comes to rest blocked. Seed 4 is blocked at the bend (x ≈ 8, y ≈ 2.6): d_g pulls the chair
// to the inner wall, the padded footprint comes to rest within the sweep's 0.45-cell margin of it, and no
// tentacle can start. A guard that the thesis's heuristic loses no more seeds; the test above is the one
// that asks for arrival.
TEST(CorridorClosedLoop, TheChairNeverTouchesAWallAndEndsAtRest) {
  const Corridor c;
  const ClosedLoopParams loop;
  int arrived = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const RobotModelParams model = realistic(seed);
    const Planner planner = padded_planner(c, Method::modified, model, loop);
    const ClosedLoopResult r =
        drive_closed_loop(planner, c.truth, c.scenario.start, c.scenario.destination, model, loop);
    EXPECT_TRUE(r.outcome == LoopOutcome::arrived || r.outcome == LoopOutcome::blocked)
        << "seed " << seed << ": " << to_string(r.outcome);
    arrived += r.outcome == LoopOutcome::arrived;
    for (std::size_t claim = 0; claim < kClaimKinds; ++claim)
      EXPECT_FALSE(r.collision[claim]) << "seed " << seed << ", " << to_string(static_cast<Claim>(claim));
    // The corridor is about 11 m long from start to goal through its bend; the chair drives no shortcut
    // through a wall and no loop.
    EXPECT_LT(r.driven_length, 16.0) << "seed " << seed;
    if (r.outcome == LoopOutcome::arrived) {
      EXPECT_GT(r.driven_length, 9.0) << "seed " << seed;
    }
  }
  EXPECT_GE(arrived, 3);  // 3 of the 4 seeds arrive
}

// Both methods under the realistic model, closed loop. In the receding-horizon loop neither may collide
// while the planner vouches for the command (an invariant of the loop, for either method). Re-planning on
// deviation (D = 0.1 m), the thesis's claim is measured: the classic chain's curvature steps make the chair
// stray, the modified chain's clothoids do not.
TEST(CorridorClosedLoop, BothMethodsUnderTheRealisticModel) {
  const Corridor c;
  const ClosedLoopParams loop;
  int deviation_replans[2] = {0, 0};
  double biggest[2][kSeeds] = {};
  for (Method method : {Method::modified, Method::classic}) {
    const int m = method == Method::classic;
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const RobotModelParams model = realistic(seed);
      const Planner padded = padded_planner(c, method, model, loop);
      const ClosedLoopResult r =
          drive_closed_loop(padded, c.truth, c.scenario.start, c.scenario.destination, model, loop);
      const std::string what = std::string(to_string(method)) + ", seed " + std::to_string(seed);
      EXPECT_FALSE(r.collision[static_cast<std::size_t>(Claim::chosen)]) << what;
      EXPECT_FALSE(r.collision[static_cast<std::size_t>(Claim::committed)]) << what;

      LoopParams on_deviation;
      on_deviation.mode = LoopMode::replan_on_deviation;
      on_deviation.replan_deviation = 0.1;
      PlannerConfig config = c.scenario.planner;
      config.method = method;
      config.control_period = 1.0 / on_deviation.closed_loop.control_rate;
      const Planner planner(c.map, c.scenario.robot, config);
      const LoopRun run =
          run_loop(planner, c.truth, c.scenario.start, c.scenario.destination, model, on_deviation);
      deviation_replans[m] += run.replans_for(ReplanReason::deviation);
      biggest[m][seed - 1] = *run.max_deviation;
    }
  }
  // Measured on 2026-12-15: modified 0 re-plans for deviation over 4 seeds (path error at most 0.041 m),
  // classic 7 (each run past 0.1 m). The margin asked is well inside that.
  EXPECT_LE(deviation_replans[0] + 4, deviation_replans[1]);
  for (int seed = 0; seed < kSeeds; ++seed)
    EXPECT_LT(biggest[0][seed], biggest[1][seed]) << "seed " << seed + 1;
}

}  // namespace
}  // namespace tentacles
