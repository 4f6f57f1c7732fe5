#pragma once

#include <nlohmann/json.hpp>

#include "tentacles/planner.hpp"

namespace tentacles::io {

/// The `plan` command's plan.json: status, message, method, speed_set, speed, destination, arrival_tolerance,
/// segments (index, start, length, zoom, points, feasible, eliminated per reason) and path rows [x, y, theta,
/// t].
nlohmann::json plan_to_json(const PlanResult& plan, const Planner& planner, const MotionState& start,
                            Vec2 destination, double spacing);

/// Per-reason counts as an object {obstacle, boundary, off_map}.
nlohmann::json eliminated_to_json(const EliminationCounts& counts);

}  // namespace tentacles::io
