#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tentacles/experiment.hpp"
#include "tentacles/replanning.hpp"

namespace tentacles::io {

/// The loop mode's settings: mode, control_rate, and replan_rate (receding) or replan_deviation.
nlohmann::json loop_params_to_json(const LoopParams& params);

/// The metrics of a loop run: outcome, message, time, driven_length, replans, deviation_replans,
/// chain_end_replans, replans_per_100m, deviation_replans_per_100m, max_deviation (the path error; null for
/// receding), closest, collided and where the footprint first collided.
nlohmann::json loop_metrics_to_json(const LoopRun& run);

/// `simulate`'s run.json in a loop mode: as run_to_json, with the loop's settings, each re-plan {time,
/// reason, deviation, state {x, y, theta, speed, yaw_rate}}, each chain planned {time, start, plan} (as
/// plan.json has it) and the true path as rows [t, x, y, theta, v, yaw_rate].
nlohmann::json loop_run_to_json(const LoopRun& run, const Planner& planner, const MotionState& start,
                                Vec2 destination, const RobotModelParams& model, const LoopParams& params);

/// Sweep rows of a loop mode as CSV with a header line.
std::string loop_sweep_to_csv(const std::vector<SweepRow>& rows);

/// Per method and speed set, over the runs of a loop mode: the shares that arrived, ended blocked, without
/// progress or at the time limit, and whose footprint collided; the re-plans per 100 m driven (all of them
/// over all the metres); and the spread of each run's biggest path error.
struct LoopSweepSummary {
  int speed_set = 0;
  Method method = Method::modified;
  int runs = 0;
  double arrived = 0.0, blocked = 0.0, no_progress = 0.0, time_limit = 0.0, collided = 0.0;  // in [0, 1]
  double driven_length = 0.0;  // summed over the runs [m]
  double replans_per_100m = 0.0, deviation_replans_per_100m = 0.0;
  Spread path_error;  // of max_path_error [m]
};
std::vector<LoopSweepSummary> summarize_loop(const std::vector<SweepRow>& rows,
                                             const std::vector<int>& speed_sets);
nlohmann::json loop_summary_to_json(const std::vector<LoopSweepSummary>& summary);
std::string loop_summary_to_markdown(const std::vector<LoopSweepSummary>& summary, LoopMode mode);

}  // namespace tentacles::io
