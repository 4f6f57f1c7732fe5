#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tentacles/state.hpp"
#include "tentacles/step_result.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles {

enum class PlanStatus { arrived, destination_invalid, all_blocked, iteration_limit, no_progress };
std::string_view to_string(PlanStatus status);

/// A chosen tentacle as it was driven: from its start state for `length` metres.
struct Segment {
  Tentacle tentacle;
  double length = 0.0;  // [m], at most the tentacle's length
  double zoom = 1.0;
  int step = 0;  // index into PlanResult::steps
};

struct PlanResult {
  PlanStatus status = PlanStatus::iteration_limit;
  std::string message;
  std::vector<Segment> segments;
  std::vector<StepResult> steps;  // every step's candidates, for pictures and markers
  double length() const;          // [m]
  double duration() const;        // [s]
  MotionState end_state() const;
};

/// The planned path as rows (x, y, theta, t), every `spacing` metres along each segment and at each segment's
/// end. Throws InvalidArgument when that is more than kMaxPathPoints (1e7), naming the least spacing.
struct PathPoint {
  double x, y, theta, t;
};
std::vector<PathPoint> path_points(const PlanResult& plan, const MotionState& start, double spacing = 0.1);

}  // namespace tentacles
