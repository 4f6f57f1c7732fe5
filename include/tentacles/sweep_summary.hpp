#pragma once

#include <vector>

#include "tentacles/experiment.hpp"

namespace tentacles {

/// Per method and speed set: runs, shares arrived / blocked / collided, and the deviation's median, p95 and
/// max.
struct SweepSummary {
  int speed_set = 0;
  Method method = Method::modified;
  int runs = 0;
  double arrived = 0.0, blocked = 0.0, collided = 0.0;  // shares in [0, 1]
  Spread deviation;                                     // of max_deviation [m]
  Spread cross_track;                                   // of max_cross_track [m]
};
std::vector<SweepSummary> summarize(const std::vector<SweepRow>& rows, const std::vector<int>& speed_sets);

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

}  // namespace tentacles
