// The nodes' boundary to the library (core.hpp) and the thesis mode's follower, against the library itself
// (C++20, no ROS): the corridor map files, maps and clearances, planning through core, the receding horizon's
// session against the library's, and the follower driving the library's simulator.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <random>

#include "corridor_settings.hpp"
#include "tentacles/collision.hpp"
#include "tentacles/follower.hpp"
#include "tentacles/io/map_server.hpp"
#include "tentacles/io/scenario.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/session.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles_ros/core.hpp"

namespace tentacles_ros {
namespace {

const std::string kSource = TENTACLES_SOURCE_DIR;
const std::string kCorridorMap = kSource + "/ros/maps/corridor.yaml";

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

TEST(RosCore, DefaultsAreTheLibrarys) {
  const tentacles::PlannerConfig c;
  const core::PlannerSettings s = core::default_planner_settings();
  EXPECT_EQ(s.method, "modified");
  EXPECT_EQ(s.speed_set, c.speed_set);
  EXPECT_EQ(s.rotational_acceleration, tentacles::Robot{}.rotational_acceleration);
  EXPECT_EQ(s.arrival_tolerance, c.arrival_tolerance);
  EXPECT_EQ(s.time_weight, c.time_weight);
  EXPECT_EQ(s.clearance_weight, c.clearance_weight);
  EXPECT_EQ(s.wanted_clearance, c.wanted_clearance);
  EXPECT_EQ(s.length_scale, c.pattern.length_scale);
  EXPECT_EQ(s.max_iterations, c.max_iterations);
  EXPECT_EQ(s.check, "fast");
  EXPECT_NO_THROW(core::validate(s));
  EXPECT_DOUBLE_EQ(core::set_speed(s), 0.25);
  const core::Robot norma = core::named_robot("norma");
  EXPECT_EQ(norma.footprint.size(), 4u);
  EXPECT_DOUBLE_EQ(norma.track_width, tentacles::norma().track_width);
  EXPECT_TRUE(core::named_robot("point").footprint.empty());
  EXPECT_EQ(core::default_model_settings().kind, "thesis");
}

TEST(RosCore, BadSettingsAreOneLineErrorsThatNameTheField) {
  core::PlannerSettings s = core::default_planner_settings();
  s.speed_set = 16;
  try {
    core::validate(s);
    FAIL() << "no exception";
  } catch (const core::Error& e) {
    EXPECT_STREQ(e.what(), "speed_set = 16: must be in 0..15");
  }
  s = core::default_planner_settings();
  s.method = "fancy";
  EXPECT_THROW(core::validate(s), core::Error);
  s = core::default_planner_settings();
  s.check = "sometimes";
  EXPECT_THROW(core::validate(s), core::Error);
  EXPECT_THROW(core::named_robot("wheelchair"), core::Error);
  core::Robot clockwise = core::named_robot("norma");
  std::reverse(clockwise.footprint.begin(), clockwise.footprint.end());
  EXPECT_THROW(core::validate(clockwise), core::Error);
  core::ModelSettings m = core::default_model_settings();
  m.latency = 0.1;  // only the realistic model has latency
  EXPECT_THROW(core::validate(m), core::Error);
  m.kind = "realistic";
  EXPECT_NO_THROW(core::validate(m));
  EXPECT_THROW(core::Map::load(kSource + "/ros/maps/missing.yaml", false), core::Error);
}

TEST(RosCore, GridsAreCheckedAndUnknownCellsBlockUnlessFree) {
  core::Grid g;
  g.width = 3;
  g.height = 2;
  g.resolution = 0.5;
  g.origin = {1.0, -2.0, std::numbers::pi / 2};
  g.data = {0, 100, -1, 0, 0, 50};
  const core::Map blocked = core::Map::from_grid(g, false);
  EXPECT_TRUE(blocked.obstacle(1, 0));
  EXPECT_TRUE(blocked.obstacle(2, 0));  // unknown
  EXPECT_TRUE(blocked.obstacle(2, 1));  // 50: at the threshold
  EXPECT_FALSE(blocked.obstacle(0, 0));
  EXPECT_FALSE(blocked.obstacle(5, 5));  // off the grid
  EXPECT_FALSE(core::Map::from_grid(g, true).obstacle(2, 0));
  const core::Grid back = blocked.grid();
  EXPECT_EQ(back.data, g.data);
  EXPECT_DOUBLE_EQ(back.origin.theta, std::numbers::pi / 2);
  core::Grid bad = g;
  bad.data.pop_back();
  try {
    core::Map::from_grid(bad, false);
    FAIL() << "no exception";
  } catch (const core::Error& e) {
    EXPECT_STREQ(e.what(), "map data has 5 cells, width x height = 3 x 2");
  }
  bad = g;
  bad.resolution = 0.0;
  EXPECT_THROW(core::Map::from_grid(bad, false), core::Error);
  bad = g;
  bad.width = 0;
  EXPECT_THROW(core::Map::from_grid(bad, false), core::Error);
}

TEST(RosCore, ClearanceIsTheGapToTheNearestWall) {
  const core::Map map = core::Map::load(kCorridorMap, false);
  const core::Robot norma = core::named_robot("norma");
  // Centred in the 2 m hallway, heading along it: 1 - 0.635 / 2 to either wall.
  EXPECT_NEAR(map.clearance(norma, {5.0, 2.0, 0.0}, 1.0), 1.0 - 0.3175, 1e-9);
  EXPECT_NEAR(map.clearance(norma, {5.0, 1.5, 0.0}, 1.0), 0.5 - 0.3175, 1e-9);
  EXPECT_NEAR(map.clearance(norma, {5.0, 2.0, 0.0}, 0.3), 0.3, 1e-12);  // capped at the limit
  EXPECT_EQ(map.clearance(norma, {5.0, 1.2, 0.0}, 1.0), 0.0);           // overlaps the wall
  // Turned across the hallway: the half-length 0.4575 counts instead.
  EXPECT_NEAR(map.clearance(norma, {5.0, 2.0, std::numbers::pi / 2}, 1.0), 1.0 - 0.4575, 1e-9);
  // A point robot: the distance of the point. In the corner the nearest wall is diagonal.
  EXPECT_NEAR(map.clearance(core::named_robot("point"), {5.0, 2.25, 0.0}, 1.0), 0.75, 1e-9);
  EXPECT_NEAR(map.clearance(core::named_robot("point"), {8.3, 2.6, 0.0}, 1.0), std::hypot(0.3, 0.4), 1e-9);
  EXPECT_EQ(map.collision(norma, {5.0, 2.0, 0.0}), "");
  EXPECT_EQ(map.collision(norma, {5.0, 1.2, 0.0}), "obstacle");
  EXPECT_EQ(map.collision(norma, {0.2, 2.0, 0.0}), "off_map");
}

TEST(RosCore, PaddingGrowsTheFootprintOnEverySide) {
  const core::Robot norma = core::named_robot("norma");
  const core::Robot grown = core::padded(norma, 0.05);
  ASSERT_EQ(grown.footprint.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::abs(grown.footprint[i].x), 0.4575 + 0.05, 1e-12) << i;
    EXPECT_NEAR(std::abs(grown.footprint[i].y), 0.3175 + 0.05, 1e-12) << i;
    EXPECT_EQ(std::signbit(grown.footprint[i].x), std::signbit(norma.footprint[i].x));
  }
  EXPECT_NO_THROW(core::validate(grown));
  const core::Map map = core::Map::load(kCorridorMap, false);
  EXPECT_NEAR(map.clearance(grown, {5.0, 1.8, 0.0}, 1.0) + 0.05, map.clearance(norma, {5.0, 1.8, 0.0}, 1.0),
              1e-9);
  // A triangle: every vertex moves out so that each edge lies `padding` farther from the old one.
  core::Robot triangle{"t", {{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}}, 0.5};
  const core::Robot t2 = core::padded(triangle, 0.1);
  EXPECT_NEAR(t2.footprint[0].x, -0.1, 1e-12);
  EXPECT_NEAR(t2.footprint[0].y, -0.1, 1e-12);
  EXPECT_NEAR(t2.footprint[1].y, -0.1, 1e-12);
  EXPECT_NEAR((t2.footprint[1].x + t2.footprint[1].y - 1.0) / std::sqrt(2.0), 0.1, 1e-12);
  EXPECT_EQ(core::padded(core::named_robot("point"), 0.1).footprint.size(), 4u);
  EXPECT_EQ(core::padded(norma, 0.0).footprint[2].x, norma.footprint[2].x);
  EXPECT_THROW(core::padded(norma, -0.1), core::Error);
}

TEST(RosCore, StepIsThePlannersStep) {
  const core::Map map = core::Map::load(kCorridorMap, false);
  const core::Robot norma = core::named_robot("norma");
  const core::Planner planner(map, norma, corridor_settings());
  const core::State state{{7.0, 2.0, 0.6}, 0.05};  // heading for the corner: some are blocked
  const core::Step step = planner.step(state, {9.0, 8.0}, 0.9, 3.0, 40, 0.05);

  // The library's own step on the same map, every candidate checked as the node does for its markers.
  auto scenario = tentacles::io::read_scenario(kSource + "/scenarios/corridor_map.yaml");
  scenario.planner.candidate_checks = tentacles::CandidateChecks::all;
  const tentacles::Planner reference(
      std::make_shared<const tentacles::CollisionMap>(tentacles::io::build_world(scenario)),
      tentacles::norma(), scenario.planner);
  const tentacles::StepResult expected = reference.step({{7.0, 2.0, 0.6}, 0.05}, {9.0, 8.0}, 0.9, 3.0);
  ASSERT_TRUE(expected.chosen);
  ASSERT_EQ(step.chosen, expected.chosen);
  ASSERT_EQ(step.candidates.size(), expected.tentacles.size());
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(step.counts[i], expected.counts[i]) << i;
  EXPECT_GT(step.counts[1], 0);
  const tentacles::Tentacle& chosen = expected.tentacles[*expected.chosen];
  EXPECT_DOUBLE_EQ(step.command.speed, chosen.speed());
  EXPECT_DOUBLE_EQ(step.command.yaw_rate, chosen.yaw_rate());
  EXPECT_TRUE(step.candidates[*step.chosen].chosen);
  EXPECT_EQ(step.candidates[*step.chosen].points.size(), 40u);
  const auto end = chosen.state_at(expected.verdicts[*expected.chosen].checked_length);
  EXPECT_NEAR(step.chosen_path.back().x, end.pose.x, 1e-9);
  EXPECT_NEAR(step.chosen_path.back().y, end.pose.y, 1e-9);
  EXPECT_NEAR(step.chosen_path.front().x, 7.0, 1e-12);
  EXPECT_TRUE(step.message.empty());
  EXPECT_TRUE(planner.step(state, {9.0, 8.0}, 0.9, 3.0, 0, 0.05).candidates[0].points.empty());
  EXPECT_DOUBLE_EQ(planner.zoom(3.0, 6.0), tentacles::zoom_in_rate(3.0, 6.0, 0.4));
}

// The node refuses to publish a yaw rate beyond max_step_yaw_rate: it must be the largest a step can choose.
// Brute force: every tentacle of the pattern at the smallest zoom, and every command of seeded random steps.
TEST(RosCore, NoStepCommandsMoreThanMaxStepYawRate) {
  const core::PlannerSettings settings = corridor_settings();
  const double bound = core::max_step_yaw_rate(settings);
  tentacles::PatternParams params;
  params.length_scale = settings.length_scale;
  double fastest = 0.0;
  for (const auto& t :
       tentacles::make_pattern(params, settings.rotational_acceleration, tentacles::Method::modified, {},
                               settings.speed_set, settings.sigma))
    fastest = std::max(fastest, std::abs(t.yaw_rate()));
  EXPECT_NEAR(bound, fastest, 1e-12 * fastest);
  EXPECT_NEAR(bound, 0.25 / 0.42 / 0.4, 0.02);  // the README's tightest radius, 0.42 m, at sigma 0.4

  const core::Map map = core::Map::load(kCorridorMap, false);
  const core::Planner planner(map, core::named_robot("norma"), settings);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int chosen = 0;
  for (int i = 0; i < 300; ++i) {
    const core::State state{{1.0 + 8.5 * unit(random), 1.5 + unit(random), 6.3 * unit(random) - 3.15},
                            0.4 * unit(random) - 0.2};
    const double zoom = settings.sigma + (1.0 - settings.sigma) * unit(random);
    const core::Step step = planner.step(state, {9.0, 7.0}, zoom, 0.0, 0, 0.05);
    if (!step.chosen) continue;
    ++chosen;
    EXPECT_LE(std::abs(step.command.yaw_rate), bound) << i;
  }
  EXPECT_GT(chosen, 100);
}

// The soak's collision: a robot still turning after a stop (the thesis model slews its yaw rate down at alpha
// with the speed at zero) is given a tentacle whose transient starts at the measured yaw rate. Commands
// ramped from the measured yaw rate drive that tentacle; ramped from zero, as the node did, the robot first
// slows its turn and drives wide of it, by more than the corridor's 5 cm of padding.
TEST(RosCore, AfterAStopTheRampStartsFromTheMeasuredYawRate) {
  const core::PlannerSettings settings = corridor_settings();
  tentacles::PatternParams params;
  params.length_scale = settings.length_scale;
  const tentacles::MotionState start{{2.0, 2.0, 0.3}, 0.4};  // turning left at 0.4 rad/s
  const auto pattern = tentacles::make_pattern(params, settings.rotational_acceleration,
                                               tentacles::Method::modified, start, settings.speed_set, 1.0);
  const tentacles::Tentacle& tightest = pattern.front();
  ASSERT_GT(std::abs(tightest.yaw_rate()), 0.5);
  const double rate = 30.0, step = settings.rotational_acceleration / rate, length = 0.8;
  const auto drive = [&](bool from_measured) {
    tentacles::Robot chair;
    chair.rotational_acceleration = settings.rotational_acceleration;
    tentacles::DifferentialDriveSimulator robot(chair, tentacles::RobotModelParams{});
    // Already at the tentacle's speed, as the modified tentacle assumes: from rest the thesis model now sets
    // off through its limits (issue 11), which no tentacle plans for.
    robot.reset(start, tightest.speed());
    std::optional<double> last;
    if (!from_measured) last = 0.0;  // what the node's ramp held after a stop
    double worst = 0.0;
    for (double travelled = 0.0; travelled < length;) {
      const double w = core::ramp_yaw_rate(tightest.yaw_rate(), last, robot.state().yaw_rate, step);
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

TEST(RosCore, EveryTentacleBlockedIsCountedAsTheLibraryWordsIt) {
  const core::Map map = core::Map::load(kCorridorMap, false);
  const core::Planner planner(map, core::named_robot("norma"), corridor_settings());
  // Facing the wall at the hallway's far end, 0.12 m from it: nothing is drivable.
  const core::Step step =
      planner.step({{9.0, 8.4, std::numbers::pi / 2}, 0.0}, {1.0, 2.0}, 1.0, 0.0, 0, 0.05);
  ASSERT_FALSE(step.chosen);
  EXPECT_EQ(step.counts[0], 0);
  EXPECT_EQ(step.message,
            "every one of the 81 tentacles is blocked (81 by obstacles, 0 by boundaries, 0 off the "
            "map): stopping");
}

TEST(RosCore, DestinationsAreChecked) {
  const core::Map map = core::Map::load(kCorridorMap, false);
  const core::Planner planner(map, core::named_robot("norma"), corridor_settings());
  EXPECT_FALSE(planner.check_destination({9.0, 8.0}));
  const auto inside = planner.check_destination({4.0, 6.0});
  ASSERT_TRUE(inside);
  EXPECT_NE(inside->find("inside an obstacle"), std::string::npos) << *inside;
  EXPECT_TRUE(planner.check_destination({20.0, 2.0}));  // off the map
}

// --- the receding horizon's session through core.hpp -----------------------------------------------------

// The node's session settings for the corridor (ros/config/norma_corridor.yaml: padding 0.05 m, 10 Hz).
core::SessionSettings corridor_session() {
  core::SessionSettings s;
  s.progress_timeout = 30.0;
  s.commitment_tolerance = 0.025;         // half the padding
  s.min_commitment_length = 0.25 / 10.0;  // v_k / replan_rate
  return s;
}

struct SessionDrive {
  std::map<std::string, int> statuses;  // of the planning updates
  core::SessionStatus final_status = core::SessionStatus::blocked;
  double final_distance = INFINITY;
  double min_clearance = INFINITY;  // of the unpadded footprint [m]
  double time = 0.0;                // [s]
  int planning_updates = 0;
};

// The node's receding-horizon loop without ROS: a planning update at 10 Hz, arrival at the 30 Hz control rate
// in between, the yaw rate ramped at alpha, the robot the library's simulator. With `reference`, the
// library's own PlanningSession is given the same inputs at every update and must decide the same.
SessionDrive drive_session(const core::Map& map, const core::Planner& planner,
                           const core::ModelSettings& model, tentacles::PlanningSession* reference,
                           const core::SessionSettings& session_settings = corridor_session()) {
  const core::PlannerSettings settings = corridor_settings();
  const core::Robot norma = core::named_robot("norma");
  const core::State start{{1.0, 2.0, 0.0}, 0.0};
  const core::Point goal{9.0, 7.0};
  core::Session session(planner, goal, start, session_settings);
  EXPECT_NEAR(session.total_distance(), std::hypot(8.0, 5.0), 1e-12);
  core::Simulator robot(model);
  robot.reset(start, 0.0);
  const double rate = 30.0, dt = 1.0 / rate;
  std::optional<double> last_yaw_rate;
  SessionDrive d;
  for (int tick = 0; tick < 30 * 200; ++tick) {  // no_progress ends a run long before 200 s
    const core::SimState sim = robot.state();
    const core::State measured{sim.pose, sim.yaw_rate};
    const bool plan = tick % 3 == 0;
    const core::SessionUpdate u = session.update(measured, sim.speed, sim.time, plan, 10, 0.05);
    if (reference) {
      tentacles::SessionInput input;
      input.time = sim.time;
      input.measured = {{sim.pose.x, sim.pose.y, sim.pose.theta}, sim.yaw_rate};
      input.measured_speed = sim.speed;
      input.plan = plan;
      const tentacles::SessionUpdate r = reference->update(input);
      EXPECT_EQ(core::to_string(u.status), tentacles::to_string(r.status)) << tick;
      EXPECT_EQ(u.command.speed, r.command.speed) << tick;
      EXPECT_EQ(u.command.yaw_rate, r.command.yaw_rate) << tick;
      EXPECT_EQ(u.message, r.message) << tick;
      EXPECT_EQ(u.planned, r.step.has_value()) << tick;
      EXPECT_EQ(u.tentacle.has_value(), r.tentacle.has_value()) << tick;
      if (u.tentacle && r.tentacle) {
        EXPECT_EQ(*u.tentacle, r.tentacle->index()) << tick;
        if (u.planned) {  // the path is the tentacle's part that counts
          const tentacles::MotionState end = r.tentacle->state_at(r.checked_length);
          EXPECT_NEAR(u.path.back().x, end.pose.x, 1e-9) << tick;
          EXPECT_NEAR(u.path.back().y, end.pose.y, 1e-9) << tick;
          EXPECT_NEAR(u.path.front().x, r.tentacle->start().pose.x, 1e-12) << tick;
        }
      }
      if (r.step) {
        EXPECT_EQ(u.candidates.size(), r.step->tentacles.size()) << tick;
      }
      EXPECT_EQ(session.travelled(), reference->travelled()) << tick;
      EXPECT_EQ(session.steps(), reference->steps()) << tick;
    }
    if (plan) {
      ++d.planning_updates;
      ++d.statuses[core::to_string(u.status)];
    }
    d.time = sim.time;
    d.final_status = u.status;
    d.final_distance = u.distance;
    EXPECT_NEAR(u.distance, std::hypot(goal.x - sim.pose.x, goal.y - sim.pose.y), 1e-12);
    d.min_clearance = std::min(d.min_clearance, map.clearance(norma, sim.pose, 0.2));  // up to 0.2 m
    if (core::is_final(u.status)) break;
    core::Command command;
    if (u.status == core::SessionStatus::driving || u.status == core::SessionStatus::committed) {
      command = u.command;
      command.yaw_rate = core::ramp_yaw_rate(command.yaw_rate, last_yaw_rate, sim.yaw_rate,
                                             settings.rotational_acceleration / rate);
      last_yaw_rate = command.yaw_rate;
    } else {
      last_yaw_rate.reset();
    }
    robot.command(command);
    robot.advance(dt);
  }
  return d;
}

// The facade passes the library's session through: every decision of a drive down the corridor is the one
// that tentacles::PlanningSession makes from the same inputs. The thesis model integrates the planner's own
// equations: this is a consistency check of the node's loop, not evidence about driving.
TEST(RosSession, IsTheLibrarysSession) {
  const core::Map map = core::Map::load(kCorridorMap, false);
  const core::Robot norma = core::named_robot("norma");
  const core::Planner planner(map, core::padded(norma, 0.05), corridor_settings());
  auto scenario = tentacles::io::read_scenario(kSource + "/scenarios/corridor_map.yaml");
  scenario.planner.candidate_checks = tentacles::CandidateChecks::all;  // as core.cpp configures it
  tentacles::Robot padded = tentacles::norma();
  padded.footprint = tentacles::inflate(padded.footprint, 0.05);
  const tentacles::Planner library(
      std::make_shared<const tentacles::CollisionMap>(tentacles::io::build_world(scenario)), padded,
      scenario.planner);
  tentacles::SessionParams params;
  params.progress_timeout = 30.0;
  params.commitment_tolerance = 0.025;
  params.min_commitment_length = 0.025;
  tentacles::PlanningSession reference(library, {9.0, 7.0}, {{1.0, 2.0, 0.0}, 0.0}, params);

  const SessionDrive d = drive_session(map, planner, core::default_model_settings(), &reference);
  EXPECT_EQ(d.final_status, core::SessionStatus::arrived);
  EXPECT_LE(d.final_distance, 0.5);
  EXPECT_GT(d.min_clearance, 0.0);
  EXPECT_GT(d.planning_updates, 100);
  std::cout << "thesis model: arrived after " << d.time << " s, " << d.planning_updates
            << " planning updates, clearance " << d.min_clearance << " m\n";
}

// The node's loop closed over the realistic model (latency, motor lag, wheel noise), over seeded runs. Every
// run ends (arrived, or no_progress after progress_timeout) and the unpadded footprint never touches a wall.
// It does not always arrive: the tracking error can carry the robot into its 5 cm of padding, where the
// padded footprint collides at the start of every tentacle, and the session stops and stays blocked
// (measured: seeds 2 and 3 arrive, 1 ends in no_progress 0.92 m from the goal and 0.040 m from the wall).
TEST(RosSession, NeverTouchesAWallOnTheRealisticModel) {
  const core::Map map = core::Map::load(kCorridorMap, false);
  const core::Planner planner(map, core::padded(core::named_robot("norma"), 0.05), corridor_settings());
  core::SessionSettings settings = corridor_session();
  settings.progress_timeout = 10.0;
  int arrived = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    core::ModelSettings m = core::default_model_settings();
    m.kind = "realistic";
    m.latency = 0.05;
    m.motor_lag = 0.1;
    m.wheel_noise = 0.005;
    m.seed = seed;
    SessionDrive d = drive_session(map, planner, m, nullptr, settings);
    EXPECT_TRUE(core::is_final(d.final_status)) << "seed " << seed << ": " << core::to_string(d.final_status);
    EXPECT_GT(d.min_clearance, 0.0) << "seed " << seed;
    arrived += d.final_status == core::SessionStatus::arrived;
    std::cout << "realistic model, seed " << seed << ": " << core::to_string(d.final_status) << " after "
              << d.time << " s, " << d.final_distance << " m from the goal, clearance " << d.min_clearance
              << " m, planning updates: " << d.statuses["driving"] << " driving, " << d.statuses["committed"]
              << " committed, " << d.statuses["blocked"] << " blocked\n";
  }
  std::cout << "realistic model: " << arrived << " of 3 seeded runs arrived\n";
}

// A new map under a running session (Session::use): the goal's d_total and distance travelled carry over,
// the next step plans on the new map, and a wall across the way stops the robot before its footprint
// reaches it; with no way on, the goal ends in no_progress after progress_timeout of robot time.
TEST(RosSession, ANewMapChangesTheWorldAndNothingElse) {
  const core::Map map = core::Map::load(kCorridorMap, false);
  const core::Robot norma = core::named_robot("norma");
  const core::Robot padded = core::padded(norma, 0.05);
  const core::Planner planner(map, padded, corridor_settings());
  // The same corridor with a wall across the first leg at x = 4 m.
  core::Grid walled = map.grid();
  for (int y = 0; y < walled.height; ++y)
    for (int x = 0; x < walled.width; ++x) {
      const double wx = walled.origin.x + (x + 0.5) * walled.resolution;
      if (wx >= 4.0 && wx < 4.2) walled.data[static_cast<std::size_t>(y) * walled.width + x] = 100;
    }
  const core::Map wall_map = core::Map::from_grid(walled, false);
  const core::Planner wall_planner(wall_map, padded, corridor_settings());

  core::SessionSettings settings = corridor_session();
  settings.progress_timeout = 5.0;
  const core::State start{{1.0, 2.0, 0.0}, 0.0};
  core::Session session(planner, {9.0, 7.0}, start, settings);
  core::Simulator robot(core::default_model_settings());
  robot.reset(start, 0.0);
  const auto tick = [&](bool plan) {
    const core::SimState s = robot.state();
    const core::SessionUpdate u = session.update({s.pose, s.yaw_rate}, s.speed, s.time, plan, 0, 0.05);
    const bool drive = u.status == core::SessionStatus::driving || u.status == core::SessionStatus::committed;
    robot.command(drive ? u.command : core::Command{});
    robot.advance(0.1);
    return u;
  };
  while (robot.state().pose.x < 2.0) ASSERT_EQ(tick(true).status, core::SessionStatus::driving);
  const double total = session.total_distance(), travelled = session.travelled();
  const int steps = session.steps();
  session.use(wall_planner);
  EXPECT_EQ(session.total_distance(), total);
  EXPECT_EQ(session.travelled(), travelled);
  EXPECT_EQ(session.steps(), steps);
  // The next step sees the wall: some tentacles that were free are blocked by an obstacle now.
  const core::SimState s = robot.state();
  const core::Step before = planner.step({s.pose, s.yaw_rate}, {9.0, 7.0}, 1.0, 0.0, 0, 0.05);
  core::SessionUpdate u = tick(true);
  ASSERT_TRUE(u.planned);
  int blocked = 0;
  for (const core::Candidate& c : u.candidates) blocked += c.verdict == core::Verdict::obstacle;
  EXPECT_GT(blocked, before.counts[1]);
  double nearest = INFINITY;
  std::map<std::string, int> seen;
  for (int i = 0; i < 200 && !core::is_final(u.status); ++i) {
    u = tick(true);
    ++seen[core::to_string(u.status)];
    nearest = std::min(nearest, wall_map.clearance(norma, robot.state().pose, 1.0));
  }
  EXPECT_EQ(u.status, core::SessionStatus::no_progress) << u.message;
  EXPECT_GT(seen["blocked"], 0);
  EXPECT_GT(nearest, 0.0);
  EXPECT_LT(robot.state().pose.x, 4.0);
}

TEST(RosSession, BadSettingsAreOneLineErrorsThatNameTheField) {
  core::SessionSettings s = corridor_session();
  s.progress_timeout = -1.0;
  try {
    core::validate(s);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("progress_timeout = -1"), std::string::npos) << e.what();
  }
  s = corridor_session();
  s.commitment_tolerance = 11.0;
  EXPECT_THROW(core::validate(s), core::Error);
  const core::Planner planner(core::Map::load(kCorridorMap, false), core::named_robot("norma"),
                              corridor_settings());
  EXPECT_THROW(core::Session(planner, {9.0, 7.0}, {{1.0, 2.0, 0.0}, 99.0}, corridor_session()), core::Error);
  EXPECT_EQ(core::Session(planner, {4.0, 6.0}, {{1.0, 2.0, 0.0}, 0.0}, corridor_session()).status(),
            core::SessionStatus::destination_invalid);
  core::Session session(planner, {9.0, 7.0}, {{1.0, 2.0, 0.0}, 0.0}, corridor_session());
  session.update({{1.0, 2.0, 0.0}, 0.0}, 0.0, 5.0, true, 0, 0.05);
  EXPECT_THROW(session.update({{1.0, 2.0, 0.0}, 0.0}, 0.0, 4.0, true, 0, 0.05), core::Error);  // time back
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
Drive drive_corridor(const core::ModelSettings& model, double pause_at, double pause_for,
                     double padding = 0.0) {
  core::PlannerSettings settings = corridor_settings();
  settings.control_period = 1.0 / 30.0;
  const core::Map map = core::Map::load(kCorridorMap, false);
  const core::Robot norma = core::named_robot("norma");
  const core::Planner planner(map, core::padded(norma, padding), settings);
  const core::State start{{1.0, 2.0, 0.0}, 0.0};
  const core::Point goal{9.0, 7.0};  // scenarios/corridor.yaml's destination
  const auto run = planner.plan(start, goal, core::FollowerGains{});
  EXPECT_TRUE(run->arrived()) << run->message();
  EXPECT_EQ(run->status(), "arrived");
  EXPECT_GT(run->segment_count(), 3);
  EXPECT_EQ(run->candidates(0, 10).size(), 81u);
  // path_points: the start, then every 0.05 m of each segment and its end.
  const double points = static_cast<double>(run->path(0.05).size());
  EXPECT_GE(points, 1.0 + run->length() / 0.05);
  EXPECT_LE(points, 1.0 + run->length() / 0.05 + run->segment_count());
  core::Simulator robot(model);
  robot.reset(start, 0.0);
  Drive d;
  d.planned_duration = run->duration();
  const double dt = 1.0 / 30.0;
  for (int tick = 0; tick < 30 * 200; ++tick) {
    const core::Pose pose = robot.state().pose;
    d.time = tick * dt;
    d.final_distance = std::hypot(goal.x - pose.x, goal.y - pose.y);
    if (d.final_distance <= settings.arrival_tolerance) {
      d.arrived = true;
      break;
    }
    const core::FollowOutput out = run->follow(pose, dt);
    d.max_path_error = std::max(d.max_path_error, out.path_error);
    d.min_clearance = std::min(d.min_clearance, map.clearance(norma, pose, 1.0));
    if (out.off_path || out.progress > run->length() + 0.25) break;
    const bool paused = d.time >= pause_at && d.time < pause_at + pause_for;
    robot.command(paused ? core::Command{} : out.command);
    robot.advance(dt);
  }
  return d;
}

TEST(RosFollower, DrivesTheThesisModelAlongThePlan) {
  const Drive d = drive_corridor(core::default_model_settings(), INFINITY, 0.0);
  EXPECT_TRUE(d.arrived) << d.final_distance;
  EXPECT_LT(d.max_path_error, 0.01);              // feedforward switched on ticks: the robot drives the plan
  EXPECT_NEAR(d.time, d.planned_duration, 0.05);  // on time
  EXPECT_GE(d.min_clearance, 0.0);
  // Padded by 5 cm, the plan keeps that much clear, less the tracking error.
  const Drive padded = drive_corridor(core::default_model_settings(), INFINITY, 0.0, 0.05);
  EXPECT_TRUE(padded.arrived) << padded.final_distance;
  EXPECT_GT(padded.min_clearance, 0.05 - 0.01);
  std::cout << "thesis model: clearance " << d.min_clearance << " m unpadded, " << padded.min_clearance
            << " m padded by 0.05 m\n";
}

TEST(RosFollower, ResumesAfterAStop) {
  const Drive d = drive_corridor(core::default_model_settings(), 20.0, 2.0);
  EXPECT_TRUE(d.arrived) << d.final_distance;
  EXPECT_LT(d.max_path_error, 0.15);
  EXPECT_GT(d.time, d.planned_duration + 1.5);  // it waited
}

TEST(RosFollower, CorrectsARealisticRobot) {
  core::ModelSettings m = core::default_model_settings();
  m.kind = "realistic";
  m.latency = 0.05;
  m.motor_lag = 0.1;
  m.wheel_accel = 1.0;
  m.wheel_noise = 0.005;
  m.seed = 7;
  const Drive d = drive_corridor(m, INFINITY, 0.0);
  EXPECT_TRUE(d.arrived) << d.final_distance;
  EXPECT_LT(d.max_path_error, 0.15);
}

TEST(RosFollower, WithoutCorrectionTheRealisticRobotDriftsMore) {
  // The gains matter: the same robot open loop (gains 0) strays farther. Checks the correction has an effect.
  core::PlannerSettings settings = corridor_settings();
  settings.control_period = 1.0 / 30.0;
  const core::Planner planner(core::Map::load(kCorridorMap, false), core::named_robot("norma"), settings);
  core::ModelSettings m = core::default_model_settings();
  m.kind = "realistic";
  m.latency = 0.05;
  m.motor_lag = 0.1;
  m.wheel_noise = 0.01;
  m.seed = 3;
  double worst[2] = {0.0, 0.0};
  for (int gains = 0; gains < 2; ++gains) {
    core::FollowerGains g;
    if (gains == 0) g.lateral = g.heading = 0.0;
    g.max_path_error = 10.0;
    const auto run = planner.plan({{1.0, 2.0, 0.0}, 0.0}, {9.0, 7.0}, g);
    core::Simulator robot(m);
    robot.reset({{1.0, 2.0, 0.0}, 0.0}, 0.0);
    for (int tick = 0; tick < 30 * 60; ++tick) {
      const core::FollowOutput out = run->follow(robot.state().pose, 1.0 / 30.0);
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
