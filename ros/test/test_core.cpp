// What the nodes add to the library (core.hpp) and how they drive it, without ROS (C++17, as the nodes): the
// corridor map files, maps and clearances, padding, the yaw-rate bound and ramp, the receding horizon's goal
// session against the library's own, and the thesis mode's follower driving the library's simulator.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <random>

#include "corridor_settings.hpp"
#include "tentacles/angles.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/collision.hpp"
#include "tentacles/error.hpp"
#include "tentacles/follower.hpp"
#include "tentacles/io/map_server.hpp"
#include "tentacles/io/scenario.hpp"
#include "tentacles/obstacle_clearance.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/session.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles/speed_set.hpp"
#include "tentacles_ros/core.hpp"

namespace tentacles_ros {
namespace {

const std::string kSource = TENTACLES_SOURCE_DIR;
const std::string kCorridorMap = kSource + "/ros/maps/corridor.yaml";
using tentacles::kPi;
namespace t = tentacles;

std::shared_ptr<const t::CollisionMap> corridor_map() {
  return prepare_map(t::io::load_map_server(kCorridorMap), false);
}

// What tentacles_sim publishes on ~clearance.
double clearance(const t::CollisionMap& map, const t::Robot& robot, const t::Pose& pose, double limit) {
  return t::obstacle_clearance(map, robot.footprint.at(pose), limit);
}

TEST(RosCore, CorridorMapFilesMatchTheGeometryScenario) {
  const tentacles::OccupancyGrid file = tentacles::io::load_map_server(kCorridorMap);
  EXPECT_EQ(file.width(), 600);
  EXPECT_EQ(file.height(), 500);
  EXPECT_DOUBLE_EQ(file.resolution(), 0.02);
  const auto scenario = tentacles::io::read_scenario(kSource + "/scenarios/corridor.yaml");
  const auto geometry = tentacles::io::build_world(scenario);
  tentacles::World loaded;
  loaded.grid = file;
  // The same cells: two points inside every cell, a quarter cell from its edges, get the same verdict.
  int compared = 0, free = 0;
  for (int j = 0; j < file.height(); ++j) {
    for (int i = 0; i < file.width(); ++i) {
      for (double f : {0.25, 0.75}) {
        const double x = (i + f) * 0.02, y = (j + f) * 0.02;
        const tentacles::GridPoint a = file.to_grid(x, y), b = geometry->grid.to_grid(x, y);
        const bool in_file = tentacles::is_obstacle(loaded, int(a.x), int(a.y));
        const bool in_geometry = tentacles::is_obstacle(*geometry, int(b.x), int(b.y));
        ASSERT_EQ(in_file, in_geometry) << "at (" << x << ", " << y << ")";
        ++compared;
        free += !in_file;
      }
    }
  }
  EXPECT_EQ(compared, 2 * 600 * 500);
  EXPECT_EQ(free, 2 * (500 * 100 + 100 * 300));  // 10 x 2 m plus 2 x 6 m of hallway, in 0.02 m cells
}

TEST(RosCore, TheMapScenarioPlansAsTheGeometryOne) {
  auto plan = [](const std::string& name) {
    const auto scenario = tentacles::io::read_scenario(kSource + "/scenarios/" + name);
    const tentacles::Planner planner(
        std::make_shared<const tentacles::CollisionMap>(tentacles::io::build_world(scenario)), scenario.robot,
        scenario.planner);
    return planner.plan(scenario.start, scenario.destination);
  };
  const tentacles::PlanResult geometry = plan("corridor.yaml"), file = plan("corridor_map.yaml");
  ASSERT_EQ(file.status, tentacles::PlanStatus::arrived) << file.message;
  ASSERT_EQ(geometry.status, tentacles::PlanStatus::arrived) << geometry.message;
  ASSERT_EQ(file.segments.size(), geometry.segments.size());
  for (std::size_t i = 0; i < file.segments.size(); ++i)
    EXPECT_EQ(file.segments[i].tentacle.index(), geometry.segments[i].tentacle.index()) << i;
  EXPECT_NEAR(file.length(), geometry.length(), 1e-9);
}

TEST(RosCore, BadSettingsAreOneLineErrorsThatNameTheField) {
  t::PlannerConfig c = corridor_settings();
  c.speed_set = 16;
  try {
    t::validate(c);
    FAIL() << "no exception";
  } catch (const t::InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "speed_set = 16: must be in 0..15");  // the node adds "~"
  }
  try {
    padded(t::norma(), -0.1);
    FAIL() << "no exception";
  } catch (const t::InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "footprint_padding = -0.1: must be a finite number >= 0 [m]");
  }
  EXPECT_THROW(padded(t::norma(), NAN), t::InvalidArgument);
  t::Robot clockwise = t::norma();
  std::reverse(clockwise.footprint.vertices.begin(), clockwise.footprint.vertices.end());
  EXPECT_THROW(padded(clockwise, 0.05), t::InvalidArgument);
  EXPECT_THROW(t::io::load_map_server(kSource + "/ros/maps/missing.yaml"), std::runtime_error);
  // Norma's top speed (1.94 m/s) refuses speed set 4 (2 m/s) when the planner is built, as the node builds it
  // at start-up on one cell.
  c = corridor_settings();
  c.speed_set = 4;
  const auto cell = prepare_map(t::OccupancyGrid(t::GridInfo{1, 1, 0.05, {}}), false);
  EXPECT_THROW(t::Planner(cell, padded(t::norma(), 0.05), c), t::InvalidArgument);
  EXPECT_NO_THROW(t::Planner(cell, padded(t::norma(), 0.05), corridor_settings()));
}

TEST(RosCore, GridsArePreparedAndUnknownCellsBlockUnlessFree) {
  t::OccupancyGrid g(t::GridInfo{3, 2, 0.5, {1.0, -2.0, kPi / 2}});
  g.data() = {0, 100, -1, 0, 0, 50};
  const auto blocked = prepare_map(g, false);
  EXPECT_TRUE(blocked->obstacle(1, 0));
  EXPECT_TRUE(blocked->obstacle(2, 0));  // unknown
  EXPECT_TRUE(blocked->obstacle(2, 1));  // 50: at the threshold
  EXPECT_FALSE(blocked->obstacle(0, 0));
  EXPECT_FALSE(prepare_map(g, true)->obstacle(2, 0));
  EXPECT_EQ(blocked->grid().data(), g.data());
  EXPECT_DOUBLE_EQ(blocked->grid().info().origin.theta, kPi / 2);
}

// tentacles_sim's ~clearance: the gap between the unpadded footprint and the nearest obstacle cell. The map's
// edge does not count: the corridor is open to its west edge, 0.54 m behind the start's footprint, where
// footprint_clearance() (which counts the edge) finds less.
TEST(RosCore, ClearanceIsTheGapToTheNearestWall) {
  const auto map = corridor_map();
  const t::Robot norma = t::norma();
  // Centred in the 2 m hallway, heading along it: 1 - 0.635 / 2 to either wall.
  EXPECT_NEAR(clearance(*map, norma, {5.0, 2.0, 0.0}, 1.0), 1.0 - 0.3175, 1e-9);
  EXPECT_NEAR(clearance(*map, norma, {5.0, 1.5, 0.0}, 1.0), 0.5 - 0.3175, 1e-9);
  EXPECT_NEAR(clearance(*map, norma, {5.0, 2.0, 0.0}, 0.3), 0.3, 1e-12);  // capped at the limit
  EXPECT_EQ(clearance(*map, norma, {5.0, 1.2, 0.0}, 1.0), 0.0);           // overlaps the wall
  // Turned across the hallway: the half-length 0.4575 counts instead.
  EXPECT_NEAR(clearance(*map, norma, {5.0, 2.0, kPi / 2}, 1.0), 1.0 - 0.4575, 1e-9);
  // A point robot: the distance of the point. In the corner the nearest wall is diagonal.
  EXPECT_NEAR(clearance(*map, t::point_robot(), {5.0, 2.25, 0.0}, 1.0), 0.75, 1e-9);
  EXPECT_NEAR(clearance(*map, t::point_robot(), {8.3, 2.6, 0.0}, 1.0), std::hypot(0.3, 0.4), 1e-9);
  // At the start, 1 m from the open end.
  EXPECT_NEAR(clearance(*map, norma, {1.0, 2.0, 0.0}, 1.0), 1.0 - 0.3175, 1e-9);
  const t::CollisionChecker checker(map, norma);
  EXPECT_NEAR(t::footprint_clearance(checker, {1.0, 2.0, 0.0}, 1.0), 1.0 - 0.4575, 1e-9);
  EXPECT_EQ(checker.check_pose({5.0, 2.0, 0.0}), t::Elimination::none);
  EXPECT_EQ(checker.check_pose({5.0, 1.2, 0.0}), t::Elimination::obstacle);
  EXPECT_EQ(checker.check_pose({0.2, 2.0, 0.0}), t::Elimination::off_map);
}

TEST(RosCore, PaddingGrowsTheFootprintOnEverySide) {
  const t::Robot norma = t::norma();
  const t::Robot grown = padded(norma, 0.05);
  const auto& v = grown.footprint.vertices;
  ASSERT_EQ(v.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::abs(v[i].x), 0.4575 + 0.05, 1e-12) << i;
    EXPECT_NEAR(std::abs(v[i].y), 0.3175 + 0.05, 1e-12) << i;
    EXPECT_EQ(std::signbit(v[i].x), std::signbit(norma.footprint.vertices[i].x));
  }
  EXPECT_NO_THROW(t::validate(grown));
  EXPECT_EQ(grown.top_speed, norma.top_speed);
  const auto map = corridor_map();
  EXPECT_NEAR(clearance(*map, grown, {5.0, 1.8, 0.0}, 1.0) + 0.05,
              clearance(*map, norma, {5.0, 1.8, 0.0}, 1.0), 1e-9);
  // A triangle: every vertex moves out so that each edge lies `padding` farther from the old one.
  t::Robot triangle;
  triangle.name = "t";
  triangle.footprint.vertices = {{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}};
  triangle.track_width = 0.5;
  const auto t2 = padded(triangle, 0.1).footprint.vertices;
  EXPECT_NEAR(t2[0].x, -0.1, 1e-12);
  EXPECT_NEAR(t2[0].y, -0.1, 1e-12);
  EXPECT_NEAR(t2[1].y, -0.1, 1e-12);
  EXPECT_NEAR((t2[1].x + t2[1].y - 1.0) / std::sqrt(2.0), 0.1, 1e-12);
  EXPECT_EQ(padded(t::point_robot(), 0.1).footprint.vertices.size(), 4u);
  EXPECT_EQ(padded(norma, 0.0).footprint.vertices[2].x, norma.footprint.vertices[2].x);
}

// The path the node publishes: the chosen tentacle's part that counts, from its start, every path_spacing
// metres or a little less, ending where the part ends.
TEST(RosCore, ThePublishedPathIsTheTentaclesPartThatCounts) {
  const t::Planner planner(corridor_map(), t::norma(), corridor_settings());
  const t::StepResult step = planner.step({{7.0, 2.0, 0.6}, 0.05}, {9.0, 8.0}, 0.9, 3.0);
  ASSERT_TRUE(step.chosen);
  const t::Tentacle& chosen = step.tentacles[*step.chosen];
  const double length = step.verdicts[*step.chosen].checked_length;
  std::vector<t::MotionState> path;
  for (const t::TentacleSample& s : chosen.sample(0.05, length, t::SampleSpacing::even)) path.push_back(s.state);
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.size(), 1 + static_cast<std::size_t>(std::ceil(length / 0.05 - 1e-9)));
  EXPECT_NEAR(path.front().pose.x, 7.0, 1e-12);
  const t::MotionState end = chosen.state_at(length);
  EXPECT_NEAR(path.back().pose.x, end.pose.x, 1e-9);
  EXPECT_NEAR(path.back().pose.y, end.pose.y, 1e-9);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double gap = std::hypot(path[i].pose.x - path[i - 1].pose.x, path[i].pose.y - path[i - 1].pose.y);
    EXPECT_LE(gap, 0.05 + 1e-9) << i;
    EXPECT_GT(gap, 0.0) << i;
  }
}

// The node refuses to publish a yaw rate beyond max_step_yaw_rate: it must be the largest a step can choose.
// Brute force: every tentacle of the pattern at the smallest zoom, and every command of seeded random steps.
TEST(RosCore, NoStepCommandsMoreThanMaxStepYawRate) {
  const t::PlannerConfig settings = corridor_settings();
  const double bound = max_step_yaw_rate(settings);
  double fastest = 0.0;
  for (const auto& tentacle :
       t::make_pattern(settings.pattern, t::norma().rotational_acceleration, t::Method::modified, {},
                       settings.speed_set, settings.sigma))
    fastest = std::max(fastest, std::abs(tentacle.yaw_rate()));
  EXPECT_NEAR(bound, fastest, 1e-12 * fastest);
  EXPECT_NEAR(bound, 0.25 / 0.42 / 0.4, 0.02);  // the README's tightest radius, 0.42 m, at sigma 0.4

  const t::Planner planner(corridor_map(), t::norma(), settings);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int chosen = 0;
  for (int i = 0; i < 300; ++i) {
    const t::MotionState state{{1.0 + 8.5 * unit(random), 1.5 + unit(random), 6.3 * unit(random) - 3.15},
                               0.4 * unit(random) - 0.2};
    const double zoom = settings.sigma + (1.0 - settings.sigma) * unit(random);
    const t::StepResult step = planner.step(state, {9.0, 7.0}, zoom, 0.0);
    if (!step.chosen) continue;
    ++chosen;
    EXPECT_LE(std::abs(step.tentacles[*step.chosen].yaw_rate()), bound) << i;
  }
  EXPECT_GT(chosen, 100);
}

// The soak's collision: a robot still turning after a stop (the thesis model slews its yaw rate down at alpha
// with the speed at zero) is given a tentacle whose transient starts at the measured yaw rate. Commands
// ramped from the measured yaw rate drive that tentacle; ramped from zero, as the node did, the robot first
// slows its turn and drives wide of it, by more than the corridor's 5 cm of padding.
TEST(RosCore, AfterAStopTheRampStartsFromTheMeasuredYawRate) {
  const t::PlannerConfig settings = corridor_settings();
  const t::MotionState start{{2.0, 2.0, 0.3}, 0.4};  // turning left at 0.4 rad/s
  const auto pattern = t::make_pattern(settings.pattern, t::norma().rotational_acceleration, t::Method::modified,
                                       start, settings.speed_set, 1.0);
  const tentacles::Tentacle& tightest = pattern.front();
  ASSERT_GT(std::abs(tightest.yaw_rate()), 0.5);
  const double rate = 30.0, step = t::norma().rotational_acceleration / rate, length = 0.8;
  const auto drive = [&](bool from_measured) {
    tentacles::RobotModelParams model;
    tentacles::DifferentialDriveSimulator robot(t::norma(), model);
    // Already at the tentacle's speed, as the modified tentacle assumes: from rest the thesis model now sets
    // off through its limits (issue 11), which no tentacle plans for.
    robot.reset(start, tightest.speed());
    std::optional<double> last;
    if (!from_measured) last = 0.0;  // what the node's ramp held after a stop
    double worst = 0.0;
    for (double travelled = 0.0; travelled < length;) {
      const double w = ramp_yaw_rate(tightest.yaw_rate(), last, robot.state().yaw_rate, step);
      last = w;
      robot.command({tightest.speed(), w});
      robot.advance(1.0 / rate);
      travelled += tightest.speed() / rate;
      const tentacles::MotionState planned = tightest.state_at(std::min(travelled, tightest.length()));
      worst = std::max(
          worst, std::hypot(robot.state().pose.x - planned.pose.x, robot.state().pose.y - planned.pose.y));
    }
    return worst;
  };
  const double on = drive(true), wide = drive(false);
  std::cout << "off the tentacle after 0.8 m: ramped from the measured yaw rate " << on << " m, from zero "
            << wide << " m\n";
  EXPECT_LT(on, 0.01);   // a fifth of the padding: the 30 Hz commands' steps (8 mm measured)
  EXPECT_GT(wide, 0.1);  // twice the padding (0.26 m measured)
}

TEST(RosCore, DestinationsAreChecked) {
  const t::Planner planner(corridor_map(), t::norma(), corridor_settings());
  EXPECT_TRUE(planner.check_destination({9.0, 8.0}).valid);
  const t::DestinationCheck inside = planner.check_destination({4.0, 6.0});
  ASSERT_FALSE(inside.valid);
  EXPECT_NE(inside.reason.find("inside an obstacle"), std::string::npos) << inside.reason;
  EXPECT_FALSE(planner.check_destination({20.0, 2.0}).valid);  // off the map
}

// --- the receding horizon's goal session ----------------------------------------------------------------

// The node's session settings for the corridor (ros/config/norma_corridor.yaml: padding 0.05 m, 10 Hz).
t::SessionParams corridor_session() {
  t::SessionParams s;
  s.progress_timeout = 30.0;
  s.commitment_tolerance = 0.025;         // half the padding
  s.min_commitment_length = 0.25 / 10.0;  // v_k / replan_rate
  return s;
}

// What the node gives the session each cycle: the robot as measured (here, the simulator's state) at its
// time.
t::SessionInput measured(const t::RobotState& robot, bool plan) {
  t::SessionInput input;
  input.time = robot.time;
  input.measured = {robot.pose, robot.yaw_rate};
  input.measured_speed = robot.speed;
  input.plan = plan;
  return input;
}

struct SessionDrive {
  std::map<std::string, int> statuses;  // of the planning updates
  t::SessionStatus final_status = t::SessionStatus::blocked;
  double final_distance = INFINITY;
  double min_clearance = INFINITY;  // of the unpadded footprint [m]
  double time = 0.0;                // [s]
  int planning_updates = 0;
};

// The node's receding-horizon loop without ROS: a planning update at 10 Hz, arrival at the 30 Hz control rate
// in between, the yaw rate ramped at alpha, the robot the library's simulator. With `reference`, a session on
// the scenario's own planner (corridor_map.yaml, read by adapters/io) is given the same inputs at every
// update and must decide the same: the node's map, padding and settings are the scenario's.
SessionDrive drive_session(const t::CollisionMap& map, const t::Planner& planner,
                           const t::RobotModelParams& model, t::PlanningSession* reference,
                           const t::SessionParams& session_settings = corridor_session()) {
  const t::PlannerConfig settings = corridor_settings();
  const t::Robot norma = t::norma();
  const t::MotionState start{{1.0, 2.0, 0.0}, 0.0};
  const t::Vec2 goal{9.0, 7.0};
  GoalSession goal_session(planner, goal, start, session_settings);
  t::PlanningSession& session = goal_session.session;
  EXPECT_NEAR(session.total_distance(), std::hypot(8.0, 5.0), 1e-12);
  t::DifferentialDriveSimulator robot(norma, model);
  robot.reset(start, 0.0);
  const double rate = 30.0, dt = 1.0 / rate;
  std::optional<double> last_yaw_rate;
  SessionDrive d;
  for (int tick = 0; tick < 30 * 200; ++tick) {  // no_progress ends a run long before 200 s
    const t::RobotState sim = robot.state();
    const bool plan = tick % 3 == 0;
    const t::SessionInput input = measured(sim, plan);
    const t::SessionUpdate u = session.update(input);
    if (reference) {
      const t::SessionUpdate r = reference->update(input);
      EXPECT_EQ(u.status, r.status) << tick;
      EXPECT_EQ(u.command.speed, r.command.speed) << tick;
      EXPECT_EQ(u.command.yaw_rate, r.command.yaw_rate) << tick;
      EXPECT_EQ(u.message, r.message) << tick;
      EXPECT_EQ(u.step.has_value(), r.step.has_value()) << tick;
      EXPECT_EQ(u.tentacle.has_value(), r.tentacle.has_value()) << tick;
      if (u.tentacle && r.tentacle) {
        EXPECT_EQ(u.tentacle->index(), r.tentacle->index()) << tick;
        EXPECT_EQ(u.checked_length, r.checked_length) << tick;
      }
      if (u.step && r.step) {
        EXPECT_EQ(u.step->tentacles.size(), r.step->tentacles.size()) << tick;
        EXPECT_EQ(u.step->chosen, r.step->chosen) << tick;
      }
      EXPECT_EQ(session.travelled(), reference->travelled()) << tick;
      EXPECT_EQ(session.steps(), reference->steps()) << tick;
    }
    if (plan) {
      ++d.planning_updates;
      ++d.statuses[std::string(t::to_string(u.status))];
    }
    d.time = sim.time;
    d.final_status = u.status;
    d.final_distance = std::hypot(goal.x - sim.pose.x, goal.y - sim.pose.y);
    d.min_clearance = std::min(d.min_clearance, clearance(map, norma, sim.pose, 0.2));  // up to 0.2 m
    if (t::is_final(u.status)) break;
    t::VelocityCommand command;
    if (u.status == t::SessionStatus::driving || u.status == t::SessionStatus::committed) {
      command = u.command;
      command.yaw_rate = ramp_yaw_rate(command.yaw_rate, last_yaw_rate, sim.yaw_rate,
                                       norma.rotational_acceleration / rate);
      last_yaw_rate = command.yaw_rate;
    } else {
      last_yaw_rate.reset();
    }
    robot.command(command);
    robot.advance(dt);
  }
  return d;
}

// The node's goal session, on the map file as the node loads it, its padding and its settings, decides every
// update of a drive down the corridor as a session on the scenario's planner (corridor_map.yaml) does. The
// thesis model integrates the planner's own equations: this is a consistency check of the node's loop, not
// evidence about driving.
TEST(RosSession, IsTheLibrarysSession) {
  const auto map = corridor_map();
  const t::Planner planner(map, padded(t::norma(), 0.05), corridor_settings());
  auto scenario = t::io::read_scenario(kSource + "/scenarios/corridor_map.yaml");
  scenario.planner.candidate_checks = t::CandidateChecks::all;  // as the node reads its settings
  t::Robot padded_norma = t::norma();
  padded_norma.footprint = t::inflate(padded_norma.footprint, 0.05);
  const t::Planner library(std::make_shared<const t::CollisionMap>(t::io::build_world(scenario)),
                           padded_norma, scenario.planner);
  t::SessionParams params;
  params.progress_timeout = 30.0;
  params.commitment_tolerance = 0.025;
  params.min_commitment_length = 0.025;
  t::PlanningSession reference(library, {9.0, 7.0}, {{1.0, 2.0, 0.0}, 0.0}, params);

  const SessionDrive d = drive_session(*map, planner, t::RobotModelParams{}, &reference);
  EXPECT_EQ(d.final_status, t::SessionStatus::arrived);
  EXPECT_LE(d.final_distance, 0.5);
  EXPECT_GT(d.min_clearance, 0.0);
  EXPECT_GT(d.planning_updates, 100);
  std::cout << "thesis model: arrived after " << d.time << " s, " << d.planning_updates
            << " planning updates, clearance " << d.min_clearance << " m\n";
}

// The node's loop closed over the realistic model (latency, motor lag, wheel noise), over seeded runs. Every
// run ends (arrived, or no_progress after progress_timeout) and the unpadded footprint never touches a wall.
// It need not arrive: the tracking error can carry the robot into its 5 cm of padding, where the padded
// footprint collides at the start of every tentacle, and the session stops and stays blocked (measured: all
// three seeds arrive, after 46.8-47.2 s, the footprint at least 0.059 m from a wall).
TEST(RosSession, NeverTouchesAWallOnTheRealisticModel) {
  const auto map = corridor_map();
  const t::Planner planner(map, padded(t::norma(), 0.05), corridor_settings());
  t::SessionParams settings = corridor_session();
  settings.progress_timeout = 10.0;
  int arrived = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    t::RobotModelParams m;
    m.kind = t::RobotModelKind::realistic;
    m.command_latency = 0.05;
    m.motor_time_constant = 0.1;
    m.wheel_speed_noise = 0.005;
    m.noise_seed = seed;
    SessionDrive d = drive_session(*map, planner, m, nullptr, settings);
    const std::string status(t::to_string(d.final_status));
    EXPECT_TRUE(t::is_final(d.final_status)) << "seed " << seed << ": " << status;
    EXPECT_GT(d.min_clearance, 0.0) << "seed " << seed;
    arrived += d.final_status == t::SessionStatus::arrived;
    std::cout << "realistic model, seed " << seed << ": " << status << " after " << d.time << " s, "
              << d.final_distance << " m from the goal, clearance " << d.min_clearance
              << " m, planning updates: " << d.statuses["driving"] << " driving, " << d.statuses["committed"]
              << " committed, " << d.statuses["blocked"] << " blocked\n";
  }
  std::cout << "realistic model: " << arrived << " of 3 seeded runs arrived\n";
}

int obstacle_verdicts(const t::StepResult& step) {
  int blocked = 0;
  for (const t::CandidateVerdict& v : step.verdicts) blocked += v.eliminated_by == "obstacle";
  return blocked;
}

// A new map under a running session (the node replaces GoalSession::planner): the goal's d_total and
// distance travelled carry over, the next step plans on the new map, and a wall across the way stops the
// robot before its footprint reaches it; with no way on, the goal ends in no_progress after progress_timeout
// of robot time.
TEST(RosSession, ANewMapChangesTheWorldAndNothingElse) {
  const auto map = corridor_map();
  const t::Robot norma = t::norma();
  const t::Robot padded_norma = padded(norma, 0.05);
  const t::Planner planner(map, padded_norma, corridor_settings());
  // The same corridor with a wall across the first leg at x = 4 m.
  t::OccupancyGrid walled = map->grid();
  for (int y = 0; y < walled.height(); ++y)
    for (int x = 0; x < walled.width(); ++x) {
      const double wx = walled.info().origin.x + (x + 0.5) * walled.resolution();
      if (wx >= 4.0 && wx < 4.2) walled.set(x, y, 100);
    }
  const auto wall_map = prepare_map(walled, false);
  const t::Planner wall_planner(wall_map, padded_norma, corridor_settings());

  t::SessionParams settings = corridor_session();
  settings.progress_timeout = 5.0;
  const t::MotionState start{{1.0, 2.0, 0.0}, 0.0};
  GoalSession goal(planner, {9.0, 7.0}, start, settings);
  t::PlanningSession& session = goal.session;
  t::DifferentialDriveSimulator robot(t::norma(), t::RobotModelParams{});
  robot.reset(start, 0.0);
  const auto tick = [&](bool plan) {
    const t::SessionUpdate u = session.update(measured(robot.state(), plan));
    const bool drive = u.status == t::SessionStatus::driving || u.status == t::SessionStatus::committed;
    robot.command(drive ? u.command : t::VelocityCommand{});
    robot.advance(0.1);
    return u;
  };
  while (robot.state().pose.x < 2.0) ASSERT_EQ(tick(true).status, t::SessionStatus::driving);
  const double total = session.total_distance(), travelled = session.travelled();
  const int steps = session.steps();
  goal.planner = wall_planner;
  EXPECT_EQ(&session.planner(), &goal.planner);
  EXPECT_EQ(session.total_distance(), total);
  EXPECT_EQ(session.travelled(), travelled);
  EXPECT_EQ(session.steps(), steps);
  // The next step sees the wall: some tentacles that were free are blocked by an obstacle now.
  const t::RobotState s = robot.state();
  const t::StepResult before = planner.step({s.pose, s.yaw_rate}, {9.0, 7.0}, 1.0, 0.0);
  t::SessionUpdate u = tick(true);
  ASSERT_TRUE(u.step);
  EXPECT_GT(obstacle_verdicts(*u.step), obstacle_verdicts(before));
  double nearest = INFINITY;
  std::map<std::string, int> seen;
  for (int i = 0; i < 200 && !t::is_final(u.status); ++i) {
    u = tick(true);
    ++seen[std::string(t::to_string(u.status))];
    nearest = std::min(nearest, clearance(*wall_map, norma, robot.state().pose, 1.0));
  }
  EXPECT_EQ(u.status, t::SessionStatus::no_progress) << u.message;
  EXPECT_GT(seen["blocked"], 0);
  EXPECT_GT(nearest, 0.0);
  EXPECT_LT(robot.state().pose.x, 4.0);
}

TEST(RosSession, BadSettingsAreOneLineErrorsThatNameTheField) {
  t::SessionParams s = corridor_session();
  s.progress_timeout = -1.0;
  try {
    t::validate(s);
    ADD_FAILURE() << "no error";
  } catch (const t::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("progress_timeout = -1"), std::string::npos) << e.what();
  }
  s = corridor_session();
  s.commitment_tolerance = 11.0;
  EXPECT_THROW(t::validate(s), t::InvalidArgument);
  const t::Planner planner(corridor_map(), t::norma(), corridor_settings());
  EXPECT_THROW(GoalSession(planner, {9.0, 7.0}, {{1.0, 2.0, 0.0}, 99.0}, corridor_session()),
               t::InvalidArgument);
  EXPECT_EQ(GoalSession(planner, {4.0, 6.0}, {{1.0, 2.0, 0.0}, 0.0}, corridor_session()).session.status(),
            t::SessionStatus::destination_invalid);
  GoalSession goal(planner, {9.0, 7.0}, {{1.0, 2.0, 0.0}, 0.0}, corridor_session());
  t::SessionInput input;
  input.time = 5.0;
  input.measured = {{1.0, 2.0, 0.0}, 0.0};
  goal.session.update(input);
  input.time = 4.0;
  EXPECT_THROW(goal.session.update(input), t::InvalidArgument);  // time back
}

struct Drive {
  double planned_duration = 0.0;
  double min_clearance = INFINITY;
  bool arrived = false;
  double max_path_error = 0.0;
  double final_distance = INFINITY;
  double time = 0.0;
};

// The corridor's plan driven with the follower in the loop at 30 Hz, as the thesis mode does; optionally
// standing still for a while in the middle (what a stop for stale odometry does to it).
Drive drive_corridor(const t::RobotModelParams& model, double pause_at, double pause_for,
                     double padding = 0.0) {
  t::PlannerConfig settings = corridor_settings();
  settings.control_period = 1.0 / 30.0;
  const auto map = corridor_map();
  const t::Robot norma = t::norma();
  const t::Planner planner(map, padded(norma, padding), settings);
  const t::MotionState start{{1.0, 2.0, 0.0}, 0.0};
  const t::Vec2 goal{9.0, 7.0};  // scenarios/corridor.yaml's destination
  const t::PlanResult plan = planner.plan(start, goal);
  EXPECT_EQ(plan.status, t::PlanStatus::arrived) << plan.message;
  EXPECT_GT(plan.segments.size(), 3u);
  EXPECT_EQ(plan.steps.at(static_cast<std::size_t>(plan.segments.at(0).step)).tentacles.size(), 81u);
  // path_points: the start, then every 0.05 m of each segment and its end.
  const double points = static_cast<double>(t::path_points(plan, start, 0.05).size());
  EXPECT_GE(points, 1.0 + plan.length() / 0.05);
  EXPECT_LE(points, 1.0 + plan.length() / 0.05 + static_cast<double>(plan.segments.size()));
  t::PlanFollower follower(plan, start, t::FollowerGains{});
  t::DifferentialDriveSimulator robot(t::norma(), model);
  robot.reset(start, 0.0);
  Drive d;
  d.planned_duration = plan.duration();
  const double dt = 1.0 / 30.0;
  for (int tick = 0; tick < 30 * 200; ++tick) {
    const t::Pose pose = robot.state().pose;
    d.time = tick * dt;
    d.final_distance = std::hypot(goal.x - pose.x, goal.y - pose.y);
    if (d.final_distance <= settings.arrival_tolerance) {
      d.arrived = true;
      break;
    }
    const t::PlanFollower::Output out = follower.update(pose, dt);
    d.max_path_error = std::max(d.max_path_error, out.path_error);
    d.min_clearance = std::min(d.min_clearance, clearance(*map, norma, pose, 1.0));
    if (out.off_path || out.progress > plan.length() + 0.25) break;
    const bool paused = d.time >= pause_at && d.time < pause_at + pause_for;
    robot.command(paused ? t::VelocityCommand{} : out.command);
    robot.advance(dt);
  }
  return d;
}

TEST(RosFollower, DrivesTheThesisModelAlongThePlan) {
  const Drive d = drive_corridor(t::RobotModelParams{}, INFINITY, 0.0);
  EXPECT_TRUE(d.arrived) << d.final_distance;
  EXPECT_LT(d.max_path_error, 0.01);              // feedforward switched on ticks: the robot drives the plan
  EXPECT_NEAR(d.time, d.planned_duration, 0.05);  // on time
  EXPECT_GE(d.min_clearance, 0.0);
  // Padded by 5 cm, the plan keeps that much clear, less the tracking error.
  const Drive padded_drive = drive_corridor(t::RobotModelParams{}, INFINITY, 0.0, 0.05);
  EXPECT_TRUE(padded_drive.arrived) << padded_drive.final_distance;
  EXPECT_GT(padded_drive.min_clearance, 0.05 - 0.01);
  std::cout << "thesis model: clearance " << d.min_clearance << " m unpadded, " << padded_drive.min_clearance
            << " m padded by 0.05 m\n";
}

TEST(RosFollower, ResumesAfterAStop) {
  const Drive d = drive_corridor(t::RobotModelParams{}, 20.0, 2.0);
  EXPECT_TRUE(d.arrived) << d.final_distance;
  EXPECT_LT(d.max_path_error, 0.15);
  EXPECT_GT(d.time, d.planned_duration + 1.5);  // it waited
}

t::RobotModelParams realistic(double wheel_accel, double wheel_noise, std::uint64_t seed) {
  t::RobotModelParams m;
  m.kind = t::RobotModelKind::realistic;
  m.command_latency = 0.05;
  m.motor_time_constant = 0.1;
  m.wheel_acceleration_limit = wheel_accel;
  m.wheel_speed_noise = wheel_noise;
  m.noise_seed = seed;
  return m;
}

TEST(RosFollower, CorrectsARealisticRobot) {
  const Drive d = drive_corridor(realistic(1.0, 0.005, 7), INFINITY, 0.0);
  EXPECT_TRUE(d.arrived) << d.final_distance;
  EXPECT_LT(d.max_path_error, 0.15);
}

TEST(RosFollower, WithoutCorrectionTheRealisticRobotDriftsMore) {
  // The gains matter: the same robot open loop (gains 0) strays farther. Checks the correction has an effect.
  t::PlannerConfig settings = corridor_settings();
  settings.control_period = 1.0 / 30.0;
  const t::Planner planner(corridor_map(), t::norma(), settings);
  const t::MotionState start{{1.0, 2.0, 0.0}, 0.0};
  const t::PlanResult plan = planner.plan(start, {9.0, 7.0});
  ASSERT_EQ(plan.status, t::PlanStatus::arrived) << plan.message;
  double worst[2] = {0.0, 0.0};
  for (int gains = 0; gains < 2; ++gains) {
    t::FollowerGains g;
    if (gains == 0) g.lateral = g.heading = 0.0;
    g.max_path_error = 10.0;
    t::PlanFollower follower(plan, start, g);
    t::DifferentialDriveSimulator robot(t::norma(), realistic(0.0, 0.01, 3));
    robot.reset(start, 0.0);
    for (int tick = 0; tick < 30 * 60; ++tick) {
      const t::PlanFollower::Output out = follower.update(robot.state().pose, 1.0 / 30.0);
      worst[gains] = std::max(worst[gains], out.path_error);
      if (out.finished) break;
      robot.command(out.command);
      robot.advance(1.0 / 30.0);
    }
  }
  EXPECT_LT(worst[1], worst[0]);
}

TEST(RosFollower, AnEmptyPlanIsRefused) {
  EXPECT_THROW(tentacles::PlanFollower(tentacles::PlanResult{}, tentacles::MotionState{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace tentacles_ros
