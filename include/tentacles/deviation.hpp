#pragma once

#include <vector>

#include "tentacles/execution.hpp"
#include "tentacles/planner.hpp"

namespace tentacles {

/// How far the true path strays from the planned one (spec §9).
struct Deviation {
  std::vector<double> time_aligned;  // |p_planned(t) − p_true(t)| at each tick up to the plan's end [m]
  std::vector<double>
      cross_track;  // distance of each such true point to the nearest point of the planned path [m]
  double max_time_aligned = 0.0;  // the thesis's "biggest deviation" [m]
  double rms_time_aligned = 0.0;
  double max_cross_track = 0.0;
  double rms_cross_track = 0.0;
};

/// Samples the planned path every 2 cm (path_points: at most 1e7 points, so plans up to 200 km) and measures
/// each tick against it, each in at most twice the path's chords of work.
Deviation measure_deviation(const PlanResult& plan, const MotionState& start, const Execution& execution);

}  // namespace tentacles
