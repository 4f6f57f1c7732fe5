// Issue 14 points 2-3: the chair among people, closed loop on the realistic model (latency, motor lag, wheel
// noise that the planner does not integrate), seeing only what its simulated laser shows it. Evidence, not a
// consistency check: the pedestrians walk blind along their paths, and the truth checked along the driven
// path holds them where they are at each instant.

#include <gtest/gtest.h>

#include <filesystem>

#include "tentacles/closed_loop.hpp"
#include "tentacles/crowd.hpp"
#include "tentacles/io/scenario.hpp"
#include "tentacles/replanning.hpp"

namespace tentacles {
namespace {

const std::filesystem::path kScenarios = TENTACLES_SOURCE_DIR "/scenarios";

RobotModelParams realistic(std::uint64_t seed) {
  RobotModelParams model = documented_realistic_model();
  model.noise_seed = seed;
  return model;
}

// The corridor scenario's chair (Norma, 0.25 m/s, tentacles 0.8-2.8 m), its footprint padded by the tracking
// margin as tentacles safety and bench-nav pad it.
Planner chair_planner(const io::Scenario& scenario, std::shared_ptr<const CollisionMap> map,
                      const RobotModelParams& model, const ClosedLoopParams& loop) {
  Robot robot = scenario.robot;
  const double speed = SpeedSet(scenario.planner.pattern, scenario.planner.speed_set).speed();
  robot.footprint = inflate(
      robot.footprint, tracking_margin(robot, model, loop, speed, robot.footprint.circumscribed_radius()));
  return Planner(std::move(map), robot, scenario.planner);
}

// The chair drives east along y = 5 in an open hall 14 x 10 m, from rest at (1, 5) to (12, 5). A pedestrian
// steps into its way at 1.4 m/s: from (`x`, -7) north to (x, 5), the middle of the chair's way, reaching it
// at time `at` [s]; stands there 20 s; then walks back.
struct SteppingIn {
  io::Scenario scenario = io::read_scenario(kScenarios / "corridor.yaml");
  std::shared_ptr<const CollisionMap> map =
      std::make_shared<const CollisionMap>(std::make_shared<const World>(empty_world(14.0, 10.0, 0.02)));
  CollisionChecker truth{map, scenario.robot};
  MotionState start{{1.0, 5.0, 0.0}, 0.0};
  Vec2 goal{12.0, 5.0};

  CrowdLoopParams crowd(double x, double at, bool blind) const {
    CrowdLoopParams c;
    Pedestrian walker;
    walker.from = {x, -7.0};
    walker.to = {x, 5.0};
    walker.speed = 1.4;
    walker.pause = 20.0;
    // Walked the 12 m to `to` at time `at`.
    walker.phase = 12.0 - 1.4 * at;
    c.crowd.people.push_back(walker);
    c.lidar.seed = 3;
    // A blind laser (1 mm of range) sees nothing: the control run.
    if (blind) c.lidar.range_max = 0.001, c.lidar.range_min = 0.0;
    return c;
  }
};

// The crossings of the prediction's test: where the walker crosses y = 5, and when.
constexpr std::uint64_t kCrossingSeeds = 4;
constexpr double kCrossingX[kCrossingSeeds] = {3.6, 3.8, 4.0, 4.2};  // [m]
constexpr double kCrossingAt = 8.0;                                  // [s]

// The pedestrian steps in 2 m ahead of the chair's axle: the blind control run drives into it while moving.
// The chair that sees stops short of it, or steers round it, and never touches it while moving; then it goes
// on and arrives.
TEST(CrowdClosedLoop, APedestrianCrossingAt1_4MetresASecondMakesTheChairStopShort) {
  const SteppingIn c;
  ClosedLoopParams loop;
  loop.time_limit = 90.0;
  const RobotModelParams model = realistic(1);
  const Planner planner = chair_planner(c.scenario, c.map, model, loop);
  constexpr double kX = 4.4, kAt = 8.0;

  // The control: blind, the chair drives into the pedestrian standing in its way.
  loop.crowd = c.crowd(kX, kAt, true);
  const ClosedLoopResult blind = drive_closed_loop(planner, c.truth, c.start, c.goal, model, loop);
  ASSERT_TRUE(blind.moving_contact) << "the pedestrian must stand in a blind chair's way";

  // Seeing: no contact while moving; near the pedestrian it stood still short of it, or went round it.
  loop.crowd = c.crowd(kX, kAt, false);
  std::vector<LoopTick> trace;
  const ClosedLoopResult seeing = drive_closed_loop(planner, c.truth, c.start, c.goal, model, loop, &trace);
  EXPECT_FALSE(seeing.moving_contact) << "at t = " << seeing.moving_contact->time;
  for (std::size_t claim = 0; claim < kClaimKinds; ++claim) EXPECT_FALSE(seeing.collision[claim]);
  EXPECT_GT(seeing.scans, 0);
  const Pedestrian& walker = loop.crowd->crowd.people[0];
  bool stopped_short = false, steered = false;
  for (const LoopTick& tick : trace) {
    const Vec2 person = position(walker, tick.state.time);
    const double ahead = person.x - tick.state.pose.x;  // the walker's lead along the chair's way [m]
    const bool in_the_way = std::abs(person.y - 5.0) < 0.1;
    if (in_the_way && ahead > 0.0 && ahead < 2.0 && std::abs(tick.state.speed) < 0.05) stopped_short = true;
    if (in_the_way && std::abs(ahead) < 0.2 && std::abs(tick.state.pose.y - 5.0) > 0.6) steered = true;
  }
  EXPECT_TRUE(stopped_short || steered);
  EXPECT_EQ(seeing.outcome, LoopOutcome::arrived) << to_string(seeing.outcome);
}

// Issue 14: a pedestrian that reacts (the social force model) keeps out of the way of a chair that cannot
// see it: the blind chair that drove into the blind pedestrian above drives past this one without a contact
// while moving, the pedestrian stepping away once it has noticed the chair. The seeing chair among reacting
// people still never touches one while moving, and arrives. Both runs are deterministic.
TEST(CrowdClosedLoop, AReactingPedestrianStepsOutOfABlindChairsWay) {
  const SteppingIn c;
  ClosedLoopParams loop;
  loop.time_limit = 90.0;
  const RobotModelParams model = realistic(1);
  const Planner planner = chair_planner(c.scenario, c.map, model, loop);
  for (const bool blind : {true, false}) {
    CrowdLoopParams crowd = c.crowd(4.4, 8.0, blind);
    crowd.crowd.reaction = PedestrianReaction::social_force;
    crowd.crowd.people[0].reaction_time = 1.0;
    loop.crowd = crowd;
    const ClosedLoopResult r = drive_closed_loop(planner, c.truth, c.start, c.goal, model, loop);
    EXPECT_FALSE(r.moving_contact) << (blind ? "blind" : "seeing") << " at t = " << r.moving_contact->time;
    EXPECT_FALSE(r.rest_contact) << (blind ? "blind" : "seeing");
    EXPECT_EQ(r.outcome, LoopOutcome::arrived) << to_string(r.outcome);
    const ClosedLoopResult again = drive_closed_loop(planner, c.truth, c.start, c.goal, model, loop);
    EXPECT_EQ(again.time, r.time);
    EXPECT_EQ(again.driven_length, r.driven_length);
  }
}

// Without a crowd the loop is the one it was: the crowd block is opt-in, and an empty crowd seen by the laser
// changes no decision on an open hall (the laser sees nothing the map does not hold).
TEST(CrowdClosedLoop, AnEmptyCrowdDrivesAsTheMapAlone) {
  const SteppingIn c;
  ClosedLoopParams loop;
  loop.time_limit = 90.0;
  const RobotModelParams model = realistic(2);
  const Planner planner = chair_planner(c.scenario, c.map, model, loop);
  const ClosedLoopResult alone = drive_closed_loop(planner, c.truth, c.start, c.goal, model, loop);
  loop.crowd = CrowdLoopParams{};
  const ClosedLoopResult seen = drive_closed_loop(planner, c.truth, c.start, c.goal, model, loop);
  EXPECT_EQ(alone.outcome, LoopOutcome::arrived);
  EXPECT_EQ(seen.outcome, alone.outcome);
  EXPECT_EQ(seen.time, alone.time);
  EXPECT_EQ(seen.driven_length, alone.driven_length);
  EXPECT_FALSE(seen.rest_contact);
}

// A short seeded sweep in the corridor (scenarios/corridor.yaml) with 3 pedestrians and 2 unmapped
// obstacles: no collision while the chair moves, on any seed. It need not arrive: pedestrians pacing without
// rest across a 2 m hallway block it for good (measured: seeds 1-4 end no_progress after 0.6-5 m). Two seeds,
// to keep the suite fast; the sweep over more seeds, and with 5 people and 3 obstacles, is bench-nav's. (The
// 200-run figures of issue 14 point 5 are measured with bench-nav, not here.)
TEST(CrowdClosedLoop, InTheCorridorAmongPeopleNoSeedCollidesWhileMoving) {
  const io::Scenario scenario = io::read_scenario(kScenarios / "corridor.yaml");
  const auto map = std::make_shared<const CollisionMap>(io::build_world(scenario));
  const CollisionChecker truth(map, scenario.robot);
  ClosedLoopParams loop;
  loop.time_limit = 45.0;
  double longest = 0.0;  // [m]
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const RobotModelParams model = realistic(seed);
    const Planner planner = chair_planner(scenario, map, model, loop);
    CrowdParams params;
    params.people = 3;
    params.unmapped = 2;
    params.seed = seed;
    params.min_path_length = 1.0;
    params.keep_passable = 0.32;
    CrowdLoopParams crowd;
    crowd.crowd = make_crowd(params, *map, {{1.0, 2.0}, {9.0, 2.0}, {9.0, 7.0}});
    crowd.lidar.seed = seed;
    loop.crowd = crowd;
    const ClosedLoopResult r =
        drive_closed_loop(planner, truth, scenario.start, scenario.destination, model, loop);
    EXPECT_FALSE(r.moving_contact) << "seed " << seed << " at t = " << r.moving_contact->time;
    for (std::size_t claim = 0; claim < kClaimKinds; ++claim) EXPECT_FALSE(r.collision[claim]) << seed;
    longest = std::max(longest, r.driven_length);
  }
  EXPECT_GT(longest, 0.5);  // it drives among them
}

// Point 3, prediction (CrowdLoopParams::predict): a pedestrian crossing the chair's way at 1.4 m/s without
// stopping, from (x, -7) north to (x, 17), timed to pass y = 5 when the chair's front is near x. The chair
// that only sees the live layer (the control) is walked into while moving on some of the timings; the chair
// that predicts is never touched while moving, on any of them, and still arrives.
TEST(CrowdClosedLoop, APedestrianCrossingAt1_4MetresASecondNeverMeetsAPredictingChairWhileItMoves) {
  const SteppingIn c;
  ClosedLoopParams loop;
  loop.time_limit = 90.0;
  int control_contacts = 0;
  for (std::uint64_t seed = 1; seed <= kCrossingSeeds; ++seed) {
    const RobotModelParams model = realistic(seed);
    const Planner planner = chair_planner(c.scenario, c.map, model, loop);
    CrowdLoopParams crowd = c.crowd(0.0, 0.0, false);
    Pedestrian& walker = crowd.crowd.people[0];
    walker.pause = 0.0;
    walker.from = {kCrossingX[seed - 1], -7.0};
    walker.to = {kCrossingX[seed - 1], 17.0};
    walker.phase = 12.0 - 1.4 * kCrossingAt;  // at y = 5 at kCrossingAt
    crowd.lidar.seed = seed;
    loop.crowd = crowd;
    const ClosedLoopResult control = drive_closed_loop(planner, c.truth, c.start, c.goal, model, loop);
    if (control.moving_contact) ++control_contacts;
    loop.crowd->predict = true;
    const ClosedLoopResult predicting = drive_closed_loop(planner, c.truth, c.start, c.goal, model, loop);
    EXPECT_FALSE(predicting.moving_contact)
        << "seed " << seed << " at t = " << predicting.moving_contact->time;
    for (std::size_t claim = 0; claim < kClaimKinds; ++claim)
      EXPECT_FALSE(predicting.collision[claim]) << seed;
    EXPECT_GT(predicting.predicted_steps, 0) << seed;
    EXPECT_EQ(predicting.outcome, LoopOutcome::arrived) << seed << ": " << to_string(predicting.outcome);
  }
  EXPECT_GT(control_contacts, 0) << "the crossing must reach a chair that does not predict";
}

}  // namespace
}  // namespace tentacles
