#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tentacles/experiment.hpp"
#include "tentacles/sweep_summary.hpp"

namespace tentacles::io {

/// The model's own figures (RobotModelParams' fields, by name).
nlohmann::json robot_model_to_json(const RobotModelParams& model);
/// The model's figures and the robot's limits that drive it: track_width, rotational_acceleration.
nlohmann::json robot_model_to_json(const Robot& robot, const RobotModelParams& model);

/// The metrics of a run: max_deviation and rms_deviation (time-aligned), max_cross_track, rms_cross_track,
/// collided, and where the true path first collided.
nlohmann::json metrics_to_json(const Run& run);

/// `simulate`'s run.json: the plan (as plan.json has it), the planned and the true path at the control rate
/// as rows [t, x, y, theta] and [t, x, y, theta, v, yaw_rate], the metrics and the status.
nlohmann::json run_to_json(const Run& run, const Planner& planner, const MotionState& start, Vec2 destination,
                           const RobotModelParams& model, const ExecutionParams& execution);

/// Sweep rows as CSV with a header line.
std::string sweep_to_csv(const std::vector<SweepRow>& rows);

nlohmann::json summary_to_json(const std::vector<SweepSummary>& summary);
std::string summary_to_markdown(const std::vector<SweepSummary>& summary);

}  // namespace tentacles::io
