#pragma once

// The tool's bounds on the sizes that its options imply (docs/limits.md, "The command line"). Each is checked
// before any work, with one error that names the option and the value that would work.

#include <CLI/CLI.hpp>
#include <string_view>

#include "tentacles/execution.hpp"
#include "tentacles/params.hpp"
#include "tentacles/planner.hpp"

namespace tentacles::cli {

// Worst cases, for as many tentacles as max_iterations allows, each as long as its set's longest: real runs
// stay far below them (the 49 m fig6_2 plan drives 5,900 ticks at 30 Hz), while an absurd option is refused
// at once.
inline constexpr double kMaxOutputPoints = 4e6;   // points of one output's curves: a pattern, a plan
inline constexpr double kMaxTicks = 1e7;          // control ticks of one driven run (rows of run.json)
inline constexpr double kMaxRecordedPoses = 4e7;  // poses one driven run records: ticks x (1 + substeps)
inline constexpr double kMaxSubsteps = 1000;      // poses recorded per control tick
inline constexpr double kMaxSweepRuns = 1e6;      // maps x speed sets x 2 methods
inline constexpr int kMaxJobs = 64;               // worker threads of sweep and safety

/// Registers --jobs, -j (0..kMaxJobs); worker_threads() turns its value into threads: 0 is one per core, at
/// most kMaxJobs.
CLI::Option* add_jobs_option(CLI::App& command, int& jobs);
int worker_threads(int jobs);

/// The points of a pattern's JSON or CSV: one per `spacing` along each tentacle and its end. Throws
/// UsageError naming --spacing when they are more than kMaxOutputPoints.
void check_pattern_points(const PatternParams& params, int speed_set, double spacing);

/// The points of plan.json at `spacing` (the path, and each segment's own points), for as many tentacles as
/// the planner may chain. Throws UsageError naming `option` (which set the spacing; empty for a spacing that
/// the tool fixes, when max_iterations is named instead) when they can be more than kMaxOutputPoints.
void check_plan_points(const PlannerConfig& config, double spacing, std::string_view option);

/// Poses recorded per tick, so that the true path's collision check cannot step over a cell: the distance
/// driven per tick over half a cell. Throws UsageError, naming `source` (where the resolution came from),
/// beyond kMaxSubsteps.
int recorded_substeps(double max_speed, double control_rate, double resolution, std::string_view source);

/// The ticks and poses that driving a plan of this configuration records. Throws UsageError naming
/// --control-rate when they can be more than kMaxTicks ticks or kMaxRecordedPoses poses.
void check_run_size(const PlannerConfig& config, const ExecutionParams& execution);

}  // namespace tentacles::cli
