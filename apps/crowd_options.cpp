#include "crowd_options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "cli_common.hpp"
#include "tentacles/error.hpp"
#include "tentacles/nav_metrics.hpp"
#include "tentacles/route.hpp"

namespace tentacles::cli {

namespace {
constexpr double kPassageSpare = 0.15;  // [m] a side, beyond the footprint's half width
}  // namespace

std::vector<Vec2> crowd_route(const std::shared_ptr<const CollisionMap>& map, const Robot& robot, Vec2 start,
                              Vec2 goal) {
  RouteParams params;
  params.inscribed_radius = inscribed_radius(robot.footprint);
  const RouteField route(map, goal, params);
  const std::vector<Vec2> path = route_path(route, start);
  if (path.size() < 2) return {start, goal};
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < path.size(); i += 10) points.push_back(path[i]);
  if (points.size() < 2 || points.back().x != goal.x || points.back().y != goal.y) points.push_back(goal);
  return points;
}

void add_crowd_options(CLI::App& command, CrowdOptions& o) {
  command
      .add_option("--people", o.people,
                  "Pedestrians walking back and forth on the map's free space, some across the route, seen "
                  "by a simulated laser (closed loop; --seed seeds them) (0..1000)")
      ->transform(whole_number_in("--people", 0, kMaxCrowd));
  command
      .add_option("--unmapped", o.unmapped,
                  "Static obstacles on or near the route that the map does not hold, seen by the laser "
                  "(0..1000)")
      ->transform(whole_number_in("--unmapped", 0, kMaxCrowd));
  command
      .add_option("--slow-distance", o.slow_distance,
                  "With --people or --unmapped: plan at the planner's slower_speed_set while the laser's "
                  "live marks lie ahead within this distance [m] (default 0: never)")
      ->transform(number_in("--slow-distance", Range{0.0, kMaxCrowdObstacleSize, false, false, "m"}));
  command
      .add_option("--yield-distance", o.yield_distance,
                  "With --people or --unmapped: stand still while a live mark that moved lies within this "
                  "distance, and 1 s after [m] (default 0: never)")
      ->transform(number_in("--yield-distance", Range{0.0, kMaxCrowdObstacleSize, false, false, "m"}));
  command.add_flag("--predict", o.predict,
                   "With --people or --unmapped: track what moves in the laser's returns and keep the "
                   "candidates clear of where it will be (predicted_contact)");
  command.add_flag("--people-react", o.react,
                   "With --people: the pedestrians avoid the chair, each other and the walls (Helbing & "
                   "Molnar's social force model), noticing the chair only in front of them and 0.5-1.5 s "
                   "late (default: they walk blind)");
  command
      .add_option("--turn-seen-within", o.turn_seen_within,
                  "With --people or --unmapped: a turn on the spot may sweep only cells that the laser saw "
                  "free within this time, or that the chair covers [s] (default: off)")
      ->transform(number_in("--turn-seen-within", Range{0.0, kMaxPause, true, false, "s"}));
}

const char* CrowdOptions::needs_crowd() const {
  if (wanted()) return nullptr;
  if (slow_distance) return "--slow-distance";
  if (yield_distance) return "--yield-distance";
  if (predict) return "--predict";
  if (react) return "--people-react";
  if (turn_seen_within) return "--turn-seen-within";
  return nullptr;
}

void require_crowd_for_options(const CrowdOptions& o) {
  if (const char* option = o.needs_crowd())
    throw UsageError(std::string(option) + " needs --people or --unmapped");
}

CrowdLoopParams crowd_loop_params(const CrowdOptions& o, const CollisionMap& map,
                                  const std::vector<Vec2>& route, std::uint64_t seed, const Robot& robot) {
  CrowdParams params;
  params.people = o.people.value_or(0);
  params.unmapped = o.unmapped.value_or(0);
  params.seed = seed;
  params.min_path_length = 1.0;  // a crossing of a 2 m hallway fits
  // People stop now and then: 0-10 s at each end of their paths. Pacing without rest across a 2 m hallway,
  // a pedestrian would be a moving wall that no chair passes.
  params.max_pause = 10.0;
  // A passage 0.15 m a side wider than the footprint (0.94 m for Norma, a doorway's width), so that the
  // chair, padded for its tracking error, can pass by the obstacles: with the bare half width the passage
  // was the chair's own width, and in the corridor no run with 3 unmapped obstacles got past them (20 of 20
  // no_progress, against 10 of 20 with this).
  double half_width = 0.0;
  for (const Vec2& v : robot.footprint.vertices) half_width = std::max(half_width, std::abs(v.y));
  params.keep_passable = half_width + kPassageSpare;
  if (o.react) params.reaction = PedestrianReaction::social_force;
  CrowdLoopParams loop;
  try {
    loop.crowd = make_crowd(params, map, route);
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    const bool named = what.rfind("people", 0) == 0 || what.rfind("unmapped", 0) == 0;
    throw UsageError((named ? "--" : "") + what);
  }
  loop.lidar.seed = seed;
  if (o.slow_distance) loop.slow_distance = *o.slow_distance;
  if (o.yield_distance) loop.yield_distance = *o.yield_distance;
  loop.predict = o.predict;
  if (o.turn_seen_within) loop.turn_seen_within = *o.turn_seen_within;
  return loop;
}

}  // namespace tentacles::cli
