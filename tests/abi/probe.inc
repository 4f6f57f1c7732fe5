// The body of probe_cxx17.cpp and probe_cxx20.cpp: the same code, compiled as two standards. TENTACLES_PROBE
// names the function. Only the library's public headers, so that a C++17 unit (a ROS node) could hold it.

#include <cstdio>
#include <memory>
#include <string_view>

#include "tentacles/collision.hpp"
#include "tentacles/follower.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/session.hpp"
#include "tentacles/simulator.hpp"
#include "tentacles/world.hpp"

namespace tentacles_abi {

namespace {

namespace t = tentacles;

template <class T, class M>
std::size_t offset(const T& object, const M& member) {
  return static_cast<std::size_t>(reinterpret_cast<const char*>(&member) -
                                  reinterpret_cast<const char*>(&object));
}

// Appends piece by piece: GCC 12 warns falsely (-Wrestrict, its bug 105329) on "literal" + std::string.
void text(std::string& out, std::string_view piece) {
  out.append(piece.data(), piece.size());
}

void whole(std::string& out, long value) {
  text(out, " ");
  text(out, std::to_string(value));
}

void number(std::string& out, double value) {
  char text[40];
  std::snprintf(text, sizeof text, " %.17g", value);
  out += text;
}

}  // namespace

Probe TENTACLES_PROBE() {
  Probe probe;
  probe.standard = static_cast<long>(__cplusplus);
  auto& layout = probe.layout;
#define TENTACLES_SIZE(T)                                           \
  layout.push_back({"sizeof(" #T ")", sizeof(T)});                  \
  layout.push_back({"alignof(" #T ")", alignof(T)});
  // Every public type a caller may build, hold or receive from the library.
  TENTACLES_SIZE(t::Vec2)
  TENTACLES_SIZE(t::Pose)
  TENTACLES_SIZE(t::MotionState)
  TENTACLES_SIZE(t::TentacleSample)
  TENTACLES_SIZE(t::Boundary)
  TENTACLES_SIZE(t::Shape)
  TENTACLES_SIZE(t::Footprint)
  TENTACLES_SIZE(t::Robot)
  TENTACLES_SIZE(t::GridInfo)
  TENTACLES_SIZE(t::OccupancyGrid)
  TENTACLES_SIZE(t::World)
  TENTACLES_SIZE(t::CollisionMap)
  TENTACLES_SIZE(t::CollisionChecker)
  TENTACLES_SIZE(t::SweepResult)
  TENTACLES_SIZE(t::PatternParams)
  TENTACLES_SIZE(t::SpeedSet)
  TENTACLES_SIZE(t::Tentacle)
  TENTACLES_SIZE(t::PlannerConfig)
  TENTACLES_SIZE(t::CandidateVerdict)
  TENTACLES_SIZE(t::StepResult)
  TENTACLES_SIZE(t::Segment)
  TENTACLES_SIZE(t::PlanResult)
  TENTACLES_SIZE(t::PathPoint)
  TENTACLES_SIZE(t::Planner)
  TENTACLES_SIZE(t::SessionParams)
  TENTACLES_SIZE(t::SessionInput)
  TENTACLES_SIZE(t::SessionUpdate)
  TENTACLES_SIZE(t::PlanningSession)
  TENTACLES_SIZE(t::PlanningSession::Admissible)
  TENTACLES_SIZE(t::VelocityCommand)
  TENTACLES_SIZE(t::RobotModelParams)
  TENTACLES_SIZE(t::RobotState)
  TENTACLES_SIZE(t::DifferentialDriveSimulator)
  TENTACLES_SIZE(t::FollowerGains)
  TENTACLES_SIZE(t::PlanFollower)
  TENTACLES_SIZE(t::PlanFollower::Output)
#undef TENTACLES_SIZE
#define TENTACLES_OFFSET(object, member) layout.push_back({"offsetof(" #object ", " #member ")", offset(object, object.member)});
  // The members of the types a node fills in itself, member by member.
  const t::Pose pose;
  TENTACLES_OFFSET(pose, x)
  TENTACLES_OFFSET(pose, y)
  TENTACLES_OFFSET(pose, theta)
  const t::MotionState state;
  TENTACLES_OFFSET(state, pose)
  TENTACLES_OFFSET(state, yaw_rate)
  const t::GridInfo info;
  TENTACLES_OFFSET(info, width)
  TENTACLES_OFFSET(info, height)
  TENTACLES_OFFSET(info, resolution)
  TENTACLES_OFFSET(info, origin)
  const t::World world;
  TENTACLES_OFFSET(world, grid)
  TENTACLES_OFFSET(world, obstacles)
  TENTACLES_OFFSET(world, boundaries)
  TENTACLES_OFFSET(world, unknown_is_free)
  const t::SessionParams session_params;
  TENTACLES_OFFSET(session_params, progress_timeout)
  TENTACLES_OFFSET(session_params, commitment_tolerance)
  TENTACLES_OFFSET(session_params, min_commitment_length)
  const t::SessionInput input;
  TENTACLES_OFFSET(input, time)
  TENTACLES_OFFSET(input, measured)
  TENTACLES_OFFSET(input, plan_from)
  TENTACLES_OFFSET(input, ahead_length)
  TENTACLES_OFFSET(input, measured_speed)
  TENTACLES_OFFSET(input, driven)
  TENTACLES_OFFSET(input, plan)
  const t::SessionUpdate update;
  TENTACLES_OFFSET(update, status)
  TENTACLES_OFFSET(update, command)
  TENTACLES_OFFSET(update, tentacle)
  TENTACLES_OFFSET(update, checked_length)
  TENTACLES_OFFSET(update, step)
  TENTACLES_OFFSET(update, zoom)
  TENTACLES_OFFSET(update, message)
  const t::PlannerConfig config;
  TENTACLES_OFFSET(config, method)
  TENTACLES_OFFSET(config, speed_set)
  TENTACLES_OFFSET(config, pattern)
  TENTACLES_OFFSET(config, sigma)
  TENTACLES_OFFSET(config, arrival_tolerance)
  TENTACLES_OFFSET(config, check_mode)
  TENTACLES_OFFSET(config, candidate_checks)
#undef TENTACLES_OFFSET
  // The control: a struct whose layout does depend on the standard, as a library type would if it held an
  // `#if __cplusplus` member; the test requires the two units to disagree on it, so that it can fail.
  struct Control {
    int always = 0;
#if __cplusplus > 201703L
    int only_in_cxx20 = 0;
#endif
  };
  layout.push_back({"sizeof(Control)", sizeof(Control)});

  // The library (C++20) at work on this unit's objects: a room with a wall reaching into the way, a plan, and
  // a receding-horizon session driven by a simulator, as the ROS node and tentacles_sim do.
  auto map_world = std::make_shared<t::World>(t::empty_world(12.0, 6.0, 0.05));
  for (int y = 0; y < 22; ++y)
    for (int x = 100; x < 104; ++x) map_world->grid.set(x, y, t::OccupancyGrid::kOccupied);
  const auto map = std::make_shared<const t::CollisionMap>(map_world);
  t::PlannerConfig planner_config;  // the ROS corridor's
  planner_config.pattern.length_scale = 0.1;
  planner_config.time_weight = 0.25;
  planner_config.arrival_tolerance = 0.5;
  planner_config.max_iterations = 300;
  const t::Planner planner(map, t::norma(), planner_config);
  const t::MotionState start{{1.0, 1.5, 0.0}, 0.0};
  const t::Vec2 goal{10.5, 1.5};
  std::string& out = probe.answers;
  const t::PlanResult plan = planner.plan(start, goal);
  text(out, "plan ");
  text(out, t::to_string(plan.status));
  text(out, " ");
  text(out, plan.message);
  for (const t::Segment& s : plan.segments) whole(out, s.tentacle.index());
  number(out, plan.length());
  number(out, plan.duration());

  t::SessionParams params;
  params.progress_timeout = 30.0;
  t::PlanningSession session(planner, goal, start, params);
  t::DifferentialDriveSimulator simulator(t::norma(), t::RobotModelParams{});
  simulator.reset(start, 0.0);
  for (int tick = 0; tick < 40; ++tick) {
    t::SessionInput in;
    in.time = simulator.state().time;
    in.measured = {simulator.state().pose, simulator.state().yaw_rate};
    in.measured_speed = simulator.state().speed;
    in.plan = tick % 3 == 0;
    const t::SessionUpdate u = session.update(in);
    text(out, "\n");
    text(out, t::to_string(u.status));
    number(out, u.command.speed);
    number(out, u.command.yaw_rate);
    if (u.tentacle) {
      text(out, " tentacle");
      whole(out, u.tentacle->index());
    }
    if (u.step) {
      text(out, " candidates");
      whole(out, static_cast<long>(u.step->tentacles.size()));
    }
    simulator.command(u.command);
    simulator.advance(1.0 / 30.0);
    number(out, simulator.state().pose.x);
    number(out, simulator.state().pose.y);
    number(out, simulator.state().pose.theta);
  }
  return probe;
}

}  // namespace tentacles_abi
