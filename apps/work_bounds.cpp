#include "work_bounds.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "cli_common.hpp"
#include "tentacles/experiment.hpp"
#include "tentacles/speed_set.hpp"

namespace tentacles::cli {

namespace {

// `value` rounded up to three significant digits, so that a suggested bound still holds once printed.
double round_up(double value) {
  if (!(value > 0.0) || !std::isfinite(value)) return value;
  const double unit = std::pow(10.0, std::floor(std::log10(value)) - 2.0);
  return std::ceil(value / unit) * unit;
}

}  // namespace

CLI::Option* add_jobs_option(CLI::App& command, int& jobs) {
  return command.add_option("--jobs,-j", jobs, "Worker threads (0: one per core)")
      ->transform(whole_number_in("--jobs", 0, kMaxJobs))
      ->capture_default_str();
}

int worker_threads(int jobs) {
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  return jobs == 0 ? static_cast<int>(std::min<unsigned>(hardware, kMaxJobs)) : jobs;
}

void check_pattern_points(const PatternParams& params, int speed_set, double spacing) {
  const SpeedSet set(params, speed_set);
  double points = 0.0, total_length = 0.0;
  for (int j = 0; j < set.tentacle_count(); ++j) {
    points += std::ceil(set.length(j) / spacing - 1e-9) + 1.0;
    total_length += set.length(j);
  }
  if (points <= kMaxOutputPoints) return;
  // ceil(l / s) + 1 <= l / s + 2 for each tentacle.
  const double smallest = round_up(total_length / (kMaxOutputPoints - 2.0 * set.tentacle_count()));
  throw UsageError(fmt::format(
      "--spacing = {}: must be >= {:.3g} m for speed set {} ({} tentacles, {:.4g} m in all, would make "
      "{:.3g} points; "
      "one output holds at most {})",
      spacing, smallest, speed_set, set.tentacle_count(), total_length, points, kMaxOutputPoints));
}

void check_plan_points(const PlannerConfig& config, double spacing, std::string_view option) {
  const double tentacles = config.max_iterations, longest = longest_tentacle(config);
  // Each chosen tentacle adds ceil(l / s) + 1 points to the path and as many to its segment.
  const double points = 2.0 * tentacles * (std::ceil(longest / spacing) + 1.0);
  if (points <= kMaxOutputPoints) return;
  const double room = kMaxOutputPoints - 4.0 * tentacles;
  if (room <= 0.0 || option.empty())
    throw UsageError(fmt::format(
        "max_iterations = {}: too many for the plan's output: up to {} tentacles of up to {:.3g} m make "
        "{:.3g} "
        "points at {} m spacing, and one output holds at most {}",
        config.max_iterations, config.max_iterations, longest, points, spacing, kMaxOutputPoints));
  throw UsageError(
      fmt::format("{} = {}: must be >= {:.3g} m for this plan (up to {} tentacles of up to {:.3g} m, {:.3g} "
                  "points; one output "
                  "holds at most {}): use a larger spacing or fewer max_iterations",
                  option, spacing, round_up(2.0 * tentacles * longest / room), config.max_iterations, longest,
                  points, kMaxOutputPoints));
}

int recorded_substeps(double max_speed, double control_rate, double resolution, std::string_view source) {
  const double substeps = cell_substeps(max_speed, control_rate, resolution);
  if (!(substeps <= kMaxSubsteps))
    throw UsageError(
        fmt::format("{} = {} m/cell: too fine for --control-rate {} Hz at {:.4g} m/s: checking the true path "
                    "cell by cell "
                    "would record {:.3g} poses per tick, more than {}",
                    source, resolution, control_rate, max_speed, substeps, kMaxSubsteps));
  return static_cast<int>(substeps);
}

void check_run_size(const PlannerConfig& config, const ExecutionParams& execution) {
  const SpeedSet set(config.pattern, config.speed_set);
  const double longest_time = longest_tentacle(config) / set.speed();
  // Each tentacle is driven for round(duration * rate) ticks, at least one.
  const double ticks = config.max_iterations * (longest_time * execution.control_rate + 1.5);
  const double poses = ticks * (1.0 + execution.substeps);
  if (ticks <= kMaxTicks && poses <= kMaxRecordedPoses) return;
  throw UsageError(fmt::format(
      "--control-rate = {}: too high for this plan: up to {} tentacles of up to {:.3g} s make {:.3g} ticks "
      "and "
      "{:.3g} recorded poses ({} per tick), more than {} ticks or {} poses: lower the rate or "
      "max_iterations, or use "
      "a coarser map",
      execution.control_rate, config.max_iterations, longest_time, ticks, poses, 1 + execution.substeps,
      kMaxTicks, kMaxRecordedPoses));
}

}  // namespace tentacles::cli
