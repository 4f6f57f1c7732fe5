#pragma once

// bench-nav's settings (issue 13, point 6), in one place: the `tentacles bench-nav` command drives with them,
// and the planning-step benchmark (bench/bench_planning.cpp, BM_PlanningStep/barn) plans with them, so that
// it measures the step as BARN's runs take it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "crowd_options.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/footprint_reachability.hpp"
#include "tentacles/io/nav_tasks.hpp"
#include "tentacles/nav_metrics.hpp"
#include "tentacles/planner_config.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles::cli {

struct BenchNavOptions {
  std::string suite;
  std::optional<std::string> benchmarks;
  std::optional<std::string> robot;
  std::string method = "modified";
  std::string heuristic = "route";
  int jobs = 0;
  std::optional<int> limit;
  std::optional<std::string> tasks;
  std::uint64_t seed = 1;
  std::string out;
  std::vector<std::string> planner_settings;  // --set KEY=VALUE, PlannerConfig's fields by name
  CrowdOptions crowd;  // issue 14 point 2: --people, --unmapped, seeded per task as the noise is
  std::optional<bool> reachability;  // issue 13 point 7: --reachability on|off (default: off)
  std::optional<double> reachability_step;   // --reachability-step [m]
  std::optional<int> reachability_headings;  // --reachability-headings
};

// Every setting of a benchmark run, in one place; summary.json writes all of them.
struct NavSettings {
  Robot robot;             // the robot as it is: the footprint checked along the driven path
  Robot planned;           // as its planner checks it: the footprint grown by tracking_margin()
  double padding = 0.0;    // that growth [m]
  PlannerConfig planner;   // indoor: chair_planner_config() at speed set 0, arrival within BARN's 1 m
  ClosedLoopParams loop;   // the ROS node's 30 Hz commands, a planning step at 10 Hz
  RobotModelParams model;  // documented_realistic_model(), its noise seed per task
  NavRules rules;          // BARN's success rule and score, MRPB's safety distance
  // The time limit of a task: BARN's 100 s for BARN; elsewhere (tasks 10-35 m long) the larger of 100 s and
  // kSlackTimes the shortest route driven at the speed set's speed.
  bool barn_time_limit = true;
  static constexpr double kSlackTimes = 4.0;
  // Issue 13 point 7 (MRPB): before a valid task is driven, whether the robot's own footprint can reach the
  // goal at all (footprint_reachability.hpp, within the rules' goal radius); one proven unreachable is not
  // driven and counts apart, as `unreachable`. Off unless asked for (--reachability on).
  bool reachability = false;
  ReachabilityParams reachability_params;
};

/// The settings of a run of `o` on a suite of `layout`: the robot (o.robot, else the Jackal on BARN and Norma
/// elsewhere), the navigation defaults, then o's method, heuristic and --set settings, the planner's padding
/// last. Throws UsageError for a bad --set.
NavSettings nav_settings(const BenchNavOptions& o, io::NavSuiteLayout layout);

}  // namespace tentacles::cli
