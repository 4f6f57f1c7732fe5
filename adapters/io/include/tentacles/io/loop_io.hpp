#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tentacles/experiment.hpp"
#include "tentacles/replanning.hpp"
#include "tentacles/sweep_summary.hpp"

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

nlohmann::json loop_summary_to_json(const std::vector<LoopSweepSummary>& summary);
std::string loop_summary_to_markdown(const std::vector<LoopSweepSummary>& summary, LoopMode mode);

}  // namespace tentacles::io
