#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>

#include "exact_geometry.hpp"
#include "random_worlds.hpp"
#include "tentacles/error.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/planner.hpp"

namespace tentacles {
namespace {

using test::prepare;
using test::with_shapes;

PlannerConfig thesis_config(int speed_set = 0) {
  PlannerConfig config;
  config.speed_set = speed_set;
  return config;
}

TEST(Planner, RejectsDestinationsOffTheMapInsideObstaclesAndTooTight) {
  World world = with_shapes(empty_world(60.0, 40.0, 0.05),
                            {Circle{{40.0, 20.0}, 5.0}, Rectangle{{20.0, 30.0}, 10.0, 10.0, 0.0},
                             Rectangle{{20.0, 24.4}, 10.0, 0.5, 0.0}});
  world.boundaries.push_back({{{0.0, 2.0}, {60.0, 2.0}}, DrivableSide::left});
  const Planner planner(prepare(world), norma(), thesis_config());
  const MotionState start{{5.0, 15.0, 0.0}, 0.0};
  struct Case {
    Vec2 destination;
    std::string words;
  };
  for (const Case& c :
       {Case{{70.0, 10.0}, "off the map"}, Case{{40.0, 21.0}, "inside an obstacle"},
        Case{{-0.01, 10.0}, "off the map"}, Case{{30.0, 1.0}, "beyond a boundary"},
        // a 0.35 m slot between two rectangles: no room for a 0.635 m wide chair at any heading
        Case{{20.0, 24.82}, "too tight"}}) {
    const PlanResult plan = planner.plan(start, c.destination);
    EXPECT_EQ(plan.status, PlanStatus::destination_invalid) << c.words;
    EXPECT_NE(plan.message.find(c.words), std::string::npos) << plan.message;
    EXPECT_TRUE(plan.segments.empty());
  }
  EXPECT_TRUE(planner.check_destination({50.0, 30.0}).valid);
}

TEST(Planner, ChecksTheStartAtItsOwnHeading) {
  // A wall whose face is x = 10, a boundary y = 2 (drive above it), on a 20 x 10 m map at 2 cm.
  World world = with_shapes(empty_world(20.0, 10.0, 0.02), {Rectangle{{10.5, 6.0}, 1.0, 8.0, 0.0}});
  world.boundaries.push_back({{{0.0, 2.0}, {20.0, 2.0}}, DrivableSide::left});
  PlannerConfig config = thesis_config();
  config.arrival_tolerance = 1.0;
  const Planner planner(prepare(world), norma(), config);
  struct Case {
    Pose pose;
    std::string words;  // empty: a valid start
  };
  // Norma is 0.915 m long and 0.635 m wide about its axle: facing the wall 0.4 m from it its nose is 0.0575 m
  // inside; turned a quarter it stands 0.0825 m clear (four cells).
  const double quarter = std::numbers::pi / 2;
  for (const Case& c :
       {Case{{9.6, 6.0, 0.0}, "overlaps an obstacle"}, Case{{9.6, 6.0, quarter}, ""},
        Case{{5.0, 2.2, 0.0}, "touches or crosses a boundary"}, Case{{5.0, 2.4, 0.0}, ""},
        Case{{5.0, 1.0, 0.0}, "touches or crosses a boundary"}, Case{{19.6, 8.0, 0.0}, "reaches off the map"},
        Case{{19.6, 8.0, quarter}, ""},
        Case{{20.5, 8.0, 0.0}, "is off the map, which spans (0.000, 0.000) to (20.000, 10.000)"},
        Case{{-0.01, 8.0, 0.0}, "is off the map"}}) {
    const StartCheck check = planner.check_start({c.pose, 0.0});
    EXPECT_EQ(check.valid, c.words.empty()) << c.pose.x << ", " << c.pose.y << ": " << check.reason;
    if (c.words.empty()) continue;
    std::ostringstream named;
    named << "start (" << c.pose.x << ", " << c.pose.y << ")";
    EXPECT_EQ(check.reason.rfind(named.str(), 0), 0u) << check.reason;
    EXPECT_NE(check.reason.find(c.words), std::string::npos) << check.reason;
    // What the check refuses, the planner could not have driven: every tentacle is blocked at its start.
    const PlanResult plan = planner.plan({c.pose, 0.0}, {3.0, 8.0});
    ASSERT_EQ(plan.status, PlanStatus::all_blocked) << c.words;
    for (const CandidateVerdict& v : plan.steps[0].verdicts) EXPECT_EQ(v.blocked_at, 0.0) << c.words;
  }
  EXPECT_THROW(planner.check_start({{5.0, 5.0, NAN}, 0.0}), InvalidArgument);
}

TEST(Planner, StartCheckAgreesWithExactGeometry) {
  // Seeded random worlds and starts, against the brute-force distance from the footprint to the true shapes:
  // a true overlap is always refused, a start clear by more than a cell's diagonal never is.
  std::mt19937_64 rng(23);
  int refused = 0, accepted = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const double resolution = trial % 2 ? 0.05 : 0.02;
    const World world = test::random_small_world(rng, 8.0, resolution, 6);
    const Planner planner(prepare(world), norma(), thesis_config());
    for (int pose_trial = 0; pose_trial < 40; ++pose_trial) {
      const Pose pose{test::uniform(rng, 1.0, 7.0), test::uniform(rng, 1.0, 7.0),
                      test::uniform(rng, -3.2, 3.2)};
      const StartCheck check = planner.check_start({pose, 0.0});
      const double exact = test::footprint_distance(norma().footprint.at(pose), world.obstacles);
      if (exact == 0.0) EXPECT_FALSE(check.valid) << "missed an overlap";
      if (exact > std::sqrt(2.0) * resolution) EXPECT_TRUE(check.valid) << check.reason;
      if (!check.valid)
        EXPECT_NE(check.reason.find("overlaps an obstacle"), std::string::npos) << check.reason;
      (check.valid ? accepted : refused)++;
    }
  }
  EXPECT_GT(refused, 100);
  EXPECT_GT(accepted, 100);
}

TEST(Planner, StopsAndCountsReasonsWhenEveryTentacleIsBlocked) {
  // A box of walls 3 m around the start: every tentacle of set 0 (8 m or longer) hits one.
  const World boxed =
      with_shapes(empty_world(40.0, 40.0, 0.05),
                  {Rectangle{{20.0, 23.5}, 8.0, 1.0, 0.0}, Rectangle{{20.0, 16.5}, 8.0, 1.0, 0.0},
                   Rectangle{{23.5, 20.0}, 1.0, 8.0, 0.0}, Rectangle{{16.5, 20.0}, 1.0, 8.0, 0.0}});
  const Planner boxed_planner(prepare(boxed), point_robot(), thesis_config());
  PlanResult plan = boxed_planner.plan({{20.0, 20.0, 0.3}, 0.0}, {35.0, 35.0});
  ASSERT_EQ(plan.status, PlanStatus::all_blocked);
  ASSERT_EQ(plan.steps.size(), 1u);
  EXPECT_EQ(plan.steps[0].tally.count("obstacle"), 81);
  EXPECT_NE(plan.message.find("81 by obstacles"), std::string::npos) << plan.message;
  EXPECT_TRUE(plan.segments.empty());

  // Facing the map's edge 2 m away: everything leaves the map.
  const Planner edge_planner(prepare(empty_world(40.0, 40.0, 0.05)), norma(), thesis_config());
  plan = edge_planner.plan({{38.0, 20.0, 0.0}, 0.0}, {5.0, 20.0});
  ASSERT_EQ(plan.status, PlanStatus::all_blocked);
  EXPECT_EQ(plan.steps[0].tally.count("off_map"), 81);

  // Facing a boundary 1 m ahead.
  World road = empty_world(40.0, 40.0, 0.05);
  road.boundaries.push_back(
      {{{30.0, 0.0}, {30.0, 40.0}}, DrivableSide::left});  // heading north, west of x = 30 is on the left
  const Planner road_planner(prepare(road), point_robot(), thesis_config());
  plan = road_planner.plan({{29.0, 20.0, 0.0}, 0.0}, {5.0, 20.0});
  ASSERT_EQ(plan.status, PlanStatus::all_blocked);
  EXPECT_EQ(plan.steps[0].tally.count("boundary"), 81);
}

TEST(Planner, ChainsTentaclesFromTheLastEndStateAndZoomsIn) {
  // Set 8 is left out on purpose: here its tightest zoomed radius (11.7 m) makes it circle the destination,
  // which AlwaysEndsEvenWhenTheGreedyHeuristicIsTrapped covers.
  for (int k : {0, 2, 4, 6}) {
    const World world = with_shapes(empty_world(200.0, 200.0, 0.1), {Circle{{70.0, 80.0}, 8.0}});
    const Planner planner(prepare(world), simulated_norma(), thesis_config(k));
    const MotionState start{{20.0, 25.0, 0.0}, 0.0};
    const Vec2 destination{150.0, 160.0};
    const PlanResult plan = planner.plan(start, destination);
    ASSERT_EQ(plan.status, PlanStatus::arrived) << plan.message;
    const double total = std::hypot(destination.x - start.pose.x, destination.y - start.pose.y);
    MotionState expected_start = start;
    for (const Segment& segment : plan.segments) {
      const MotionState& s = segment.tentacle.start();
      EXPECT_NEAR(s.pose.x, expected_start.pose.x, 1e-9);
      EXPECT_NEAR(s.pose.y, expected_start.pose.y, 1e-9);
      EXPECT_NEAR(std::remainder(s.pose.theta - expected_start.pose.theta, 2 * M_PI), 0.0, 1e-9);
      EXPECT_NEAR(s.yaw_rate, expected_start.yaw_rate, 1e-12) << "the yaw rate carries over";
      const double d = std::hypot(destination.x - s.pose.x, destination.y - s.pose.y);
      EXPECT_NEAR(segment.zoom, std::clamp(0.4 + 0.6 * d / total, 0.4, 1.0), 1e-12);
      expected_start = segment.tentacle.state_at(segment.length);
    }
    const MotionState end = plan.end_state();
    EXPECT_LE(std::hypot(end.pose.x - destination.x, end.pose.y - destination.y), 5.0 + 1e-9);
  }
}

TEST(Planner, ArrivalCutsTheTentacleWhereItFirstEntersTheCircle) {
  std::mt19937_64 rng(41);
  const PatternParams params;
  for (int trial = 0; trial < 200; ++trial) {
    const int k = std::uniform_int_distribution<int>(0, 12)(rng);
    const SpeedSet set(params, k);
    const Tentacle t(
        Method::modified, {{0.0, 0.0, 0.0}, std::uniform_real_distribution<double>(-0.1, 0.1)(rng)},
        tentacle_spec(set, std::uniform_int_distribution<int>(0, 80)(rng), Robot{}.rotational_acceleration));
    const MotionState probe = t.state_at(std::uniform_real_distribution<double>(0.3, 1.0)(rng) * t.length());
    const Vec2 destination{probe.pose.x + std::uniform_real_distribution<double>(-6, 6)(rng),
                           probe.pose.y + std::uniform_real_distribution<double>(-6, 6)(rng)};
    const double tolerance = 5.0;
    // Brute force: the first of 0.5 mm samples inside the circle.
    std::optional<double> expected;
    for (const auto& s : t.sample(0.0005))
      if (std::hypot(s.state.pose.x - destination.x, s.state.pose.y - destination.y) <= tolerance) {
        expected = s.arc_length;
        break;
      }
    const auto found = first_arrival(t, destination, tolerance);
    ASSERT_EQ(found.has_value(), expected.has_value()) << trial;
    if (found) EXPECT_NEAR(*found, *expected, 0.0006) << trial;
  }
}

TEST(Planner, FinalSelectionPicksTheLowestHeuristic) {
  std::mt19937_64 rng(43);
  for (int trial = 0; trial < 100; ++trial) {
    RandomMapParams params;
    params.resolution = 0.25;
    params.seed = rng();
    const MotionState start{{20.0, 25.0, std::uniform_real_distribution<double>(-3, 3)(rng)}, 0.0};
    const Vec2 destination{65.0, 55.0};
    PlannerConfig config = thesis_config(std::uniform_int_distribution<int>(0, 8)(rng));
    config.dead_end_check = false;
    config.candidate_checks = CandidateChecks::all;
    const Planner planner(prepare(random_obstacle_world(params, {{20.0, 25.0}, destination})), point_robot(),
                          config);
    const double travelled = std::uniform_real_distribution<double>(0.0, 30.0)(rng);
    const StepResult step = planner.step(start, destination, 0.8, travelled);
    std::optional<int> best;
    double best_cost = INFINITY;
    int feasible = 0;
    for (std::size_t i = 0; i < step.tentacles.size(); ++i) {
      if (!step.verdicts[i].feasible) continue;
      ++feasible;
      const MotionState end = step.tentacles[i].state_at(step.verdicts[i].checked_length);
      const double d_g = std::hypot(end.pose.x - destination.x, end.pose.y - destination.y);
      const double t_path = (travelled + step.verdicts[i].checked_length) / planner.speed_set().speed();
      const double h = 4.0 * d_g + 1.0 * t_path;
      if (h < best_cost) best_cost = h, best = static_cast<int>(i);
    }
    EXPECT_EQ(step.tally.feasible, feasible);
    EXPECT_EQ(step.tally.feasible + step.tally.eliminated(SelectionStage::prerequisite), 81);
    EXPECT_EQ(step.chosen, best) << trial;
  }
}

TEST(Planner, AlwaysEndsEvenWhenTheGreedyHeuristicIsTrapped) {
  // A U-shaped trap opening away from the destination: straight-line d_g pulls the robot into it.
  const World world = with_shapes(empty_world(100.0, 100.0, 0.1), {Rectangle{{60.0, 50.0}, 2.0, 40.0, 0.0},
                                                                   Rectangle{{45.0, 70.0}, 30.0, 2.0, 0.0},
                                                                   Rectangle{{45.0, 30.0}, 30.0, 2.0, 0.0}});
  for (bool dead_end_check : {true, false}) {
    PlannerConfig config = thesis_config(0);
    config.dead_end_check = dead_end_check;
    config.max_iterations = 300;
    const Planner planner(prepare(world), point_robot(), config);
    const PlanResult plan = planner.plan({{40.0, 50.0, 0.0}, 0.0}, {90.0, 50.0});
    EXPECT_NE(plan.status, PlanStatus::arrived);
    EXPECT_LE(plan.segments.size(), 300u);
    EXPECT_FALSE(plan.message.empty());
  }
}

TEST(Planner, IterationCapStopsTheLoop) {
  PlannerConfig config = thesis_config(0);
  config.max_iterations = 2;
  const Planner planner(prepare(empty_world(300.0, 300.0, 0.25)), point_robot(), config);
  const PlanResult plan = planner.plan({{10.0, 10.0, 0.7}, 0.0}, {290.0, 290.0});
  EXPECT_EQ(plan.status, PlanStatus::iteration_limit);
  EXPECT_EQ(plan.segments.size(), 2u);
}

// Brute force: the footprint along every chosen segment, every 5 cm, against the exact obstacle shapes.
double closest_approach(const Segment& segment, const Robot& robot, const std::vector<Shape>& shapes) {
  double closest = INFINITY;
  for (const auto& s : segment.tentacle.sample(0.05)) {
    if (s.arc_length > segment.length) break;
    closest = std::min(closest, test::footprint_distance(robot.footprint.at(s.state.pose), shapes));
  }
  return closest;
}

// A wall a billion metres long across the map: its cells are marked (no longer left off by an int conversion
// out of range), and no plan crosses it.
TEST(Planner, DoesNotPlanThroughAWallLongerThanTheMap) {
  World world = with_shapes(empty_world(40.0, 40.0, 0.05), {Rectangle{{20.0, 20.0}, 1e9, 1.0, 0.0}});
  for (int x = 0; x < world.grid.width(); ++x)
    for (int y = static_cast<int>(19.5 / 0.05); y < static_cast<int>(20.5 / 0.05); ++y)
      ASSERT_EQ(world.grid.at(x, y), OccupancyGrid::kOccupied) << x << "," << y;
  PlannerConfig config = thesis_config(0);
  config.pattern.length_scale = 0.3;
  config.arrival_tolerance = 1.0;
  const Planner planner(prepare(world), norma(), config);
  const PlanResult plan = planner.plan({{20.0, 5.0, 1.5}, 0.0}, {20.0, 35.0});
  EXPECT_NE(plan.status, PlanStatus::arrived) << plan.message;
  for (const Segment& segment : plan.segments)
    ASSERT_GT(closest_approach(segment, norma(), world.obstacles), 0.0);
}

TEST(Planner, NoChosenTentacleCollidesOnAThousandRandomMaps) {
  std::mt19937_64 rng(2017);
  int arrived = 0, segments = 0;
  for (int map_index = 0; map_index < 1000; ++map_index) {
    RandomMapParams params;
    params.resolution = 0.25;
    params.rotate_rectangles = map_index % 2 == 1;
    params.seed = rng();
    const Vec2 start{20.0, 25.0}, destination{65.0, 55.0};
    const World world = random_obstacle_world(params, {start, destination});
    PlannerConfig config = thesis_config(static_cast<int>(map_index % 3) * 4);
    config.method = map_index % 4 < 2 ? Method::modified : Method::classic;
    config.max_iterations = 12;
    const Robot robot = map_index % 5 == 0 ? point_robot() : simulated_norma();
    const Planner planner(prepare(world), robot, config);
    const PlanResult plan = planner.plan({{start.x, start.y, std::atan2(30.0, 45.0)}, 0.0}, destination);
    arrived += plan.status == PlanStatus::arrived;
    for (const Segment& segment : plan.segments) {
      ++segments;
      ASSERT_GT(closest_approach(segment, robot, world.obstacles), 0.0)
          << "map " << map_index << " segment through tentacle " << segment.tentacle.index();
    }
  }
  EXPECT_GT(arrived, 500);
  EXPECT_GT(segments, 2000);
}

TEST(Planner, FastAndReferenceChecksPlanTheSamePath) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 12; ++trial) {
    RandomMapParams params;
    params.resolution = 0.1;
    params.seed = rng();
    const World world = random_obstacle_world(params, {{20.0, 25.0}, {65.0, 55.0}});
    auto map = prepare(world);
    PlannerConfig fast = thesis_config(static_cast<int>(trial % 3) * 4), reference = fast;
    fast.candidate_checks = reference.candidate_checks = CandidateChecks::all;
    reference.check_mode = CheckMode::reference;
    const MotionState start{{20.0, 25.0, 0.6}, 0.0};
    const PlanResult a = Planner(map, simulated_norma(), fast).plan(start, {65.0, 55.0});
    const PlanResult b = Planner(map, simulated_norma(), reference).plan(start, {65.0, 55.0});
    ASSERT_EQ(a.status, b.status);
    ASSERT_EQ(a.segments.size(), b.segments.size());
    for (std::size_t i = 0; i < a.segments.size(); ++i) {
      EXPECT_EQ(a.segments[i].tentacle.index(), b.segments[i].tentacle.index());
      EXPECT_EQ(a.steps[a.segments[i].step].tally, b.steps[b.segments[i].step].tally);
    }
  }
}

// The step a control loop runs (fast checks, in order of cost, stopping at the chosen one) against the
// straightforward one (the reference check of every candidate), on seeded random maps, states and zooms.
TEST(Planner, CheckingUntilChosenChoosesWhatTheReferenceChooses) {
  std::mt19937_64 rng(53);
  int chosen = 0, blocked_steps = 0, unchecked = 0, steps = 0;
  for (int trial = 0; trial < 60; ++trial) {
    auto world = std::make_shared<World>(test::random_small_world(rng, 40.0, 0.1, 30));
    if (trial % 4 == 0)
      world->boundaries.push_back(
          {{{0.0, test::uniform(rng, 2, 10)}, {40.0, test::uniform(rng, 2, 10)}}, DrivableSide::left});
    auto map = std::make_shared<const CollisionMap>(world);
    const Robot robot = trial % 3 ? simulated_norma() : point_robot();
    for (int state_trial = 0; state_trial < 6; ++state_trial) {
      PlannerConfig fast = thesis_config(std::uniform_int_distribution<int>(0, 8)(rng)), reference = fast;
      fast.pattern.length_scale = reference.pattern.length_scale = test::uniform(rng, 0.2, 1.0);
      fast.dead_end_check = reference.dead_end_check = state_trial % 2 == 0;
      reference.check_mode = CheckMode::reference;
      reference.candidate_checks = CandidateChecks::all;
      const MotionState start = test::random_state_in_40m_world(rng);
      const Vec2 destination{test::uniform(rng, 0, 40), test::uniform(rng, 0, 40)};
      const double zoom = test::uniform(rng, 0.4, 1.0), travelled = test::uniform(rng, 0, 20);
      const StepResult a = Planner(map, robot, fast).step(start, destination, zoom, travelled);
      const StepResult b = Planner(map, robot, reference).step(start, destination, zoom, travelled);
      ASSERT_EQ(a.chosen, b.chosen) << "trial " << trial << " state " << state_trial;
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.tally.count("dead_end"), b.tally.count("dead_end"));
      int checked = 0;
      for (std::size_t i = 0; i < a.verdicts.size(); ++i) {
        EXPECT_DOUBLE_EQ(a.verdicts[i].cost, b.verdicts[i].cost);
        if (!a.verdicts[i].checked) continue;
        ++checked;
        ASSERT_EQ(a.verdicts[i].eliminated_by, b.verdicts[i].eliminated_by)
            << "trial " << trial << " tentacle " << i;
        EXPECT_EQ(a.verdicts[i].feasible, b.verdicts[i].feasible);
        EXPECT_DOUBLE_EQ(a.verdicts[i].blocked_at, b.verdicts[i].blocked_at);
      }
      EXPECT_EQ(checked + a.unchecked, 81);
      EXPECT_LE(a.tally.feasible, b.tally.feasible);
      ASSERT_EQ(a.tally.reasons.size(), b.tally.reasons.size());
      for (std::size_t r = 0; r < a.tally.reasons.size(); ++r)
        EXPECT_LE(a.tally.reasons[r].count, b.tally.reasons[r].count) << a.tally.reasons[r].reason.name;
      if (!a.chosen) {
        EXPECT_EQ(a.tally, b.tally) << "with nothing chosen, every candidate is checked";
        ++blocked_steps;
      }
      chosen += a.chosen.has_value();
      unchecked += a.unchecked;
      ++steps;
    }
  }
  // The sweep covers both outcomes, and stopping early does skip work.
  EXPECT_GT(chosen, steps / 2);
  EXPECT_GT(blocked_steps, 0);
  EXPECT_GT(unchecked, 20 * steps);
}

}  // namespace
}  // namespace tentacles
