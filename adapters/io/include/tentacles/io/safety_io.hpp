#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tentacles/safety.hpp"

namespace tentacles::io {

/// One CSV row per run (case, method, model, robot) with a header line: the case (seed, speed set, α, start,
/// destination), the outcome, the time, the driven length, the planning steps, and per claim the time spent
/// under it, the least clearance, and where the footprint first collided (empty when it did not); `vetoed`
/// counts chosen tentacles refused because what the robot would drive under them is not free,
/// `unusable_measurements` the planning steps skipped for a measured state out of the core's range.
std::string safety_to_csv(const std::vector<SafetyRow>& rows);

/// The summary per method, model and robot.
nlohmann::json safety_summary_to_json(const std::vector<SafetySummary>& summary);

/// The summary as a Markdown table: runs, arrived, blocked, no progress (or the time limit), runs that
/// collided while claimed safe and while stopping, the closest approach of each, and the share of planning
/// steps whose chosen tentacle was vetoed.
std::string safety_summary_to_markdown(const std::vector<SafetySummary>& summary);

}  // namespace tentacles::io
