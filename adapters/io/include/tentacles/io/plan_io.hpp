#pragma once

#include <nlohmann/json.hpp>

#include "tentacles/planner.hpp"

namespace tentacles::io {

/// The `plan` command's plan.json: status, message, method, speed_set, speed, destination, arrival_tolerance,
/// segments (index, start, length, zoom, points, feasible, eliminated per reason) and path rows [x, y, theta,
/// t].
nlohmann::json plan_to_json(const PlanResult& plan, const Planner& planner, const MotionState& start,
                            Vec2 destination, double spacing);

/// The prerequisite selection's counts per reason as an object keyed by the reasons' names: {obstacle,
/// boundary, off_map} and any custom prerequisite's. Feasible candidates that a look-ahead passes over
/// (dead ends) count in `feasible`, not here.
nlohmann::json eliminated_to_json(const SelectionTally& tally);

}  // namespace tentacles::io
