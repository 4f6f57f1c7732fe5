#include "tentacles/sweep_summary.hpp"

namespace tentacles {

std::vector<SweepSummary> summarize(const std::vector<SweepRow>& rows, const std::vector<int>& speed_sets) {
  std::vector<SweepSummary> summary;
  for (int k : speed_sets)
    for (Method method : {Method::modified, Method::classic}) {
      SweepSummary s;
      s.speed_set = k;
      s.method = method;
      std::vector<double> deviations, cross;
      int arrived = 0, blocked = 0, collided = 0;
      for (const SweepRow& r : rows) {
        if (r.speed_set != k || r.method != method) continue;
        ++s.runs;
        arrived += r.status == PlanStatus::arrived;
        blocked += r.status == PlanStatus::all_blocked;
        collided += r.collided;
        if (r.segments > 0) {
          deviations.push_back(r.max_deviation);
          cross.push_back(r.max_cross_track);
        }
      }
      if (s.runs > 0) {
        s.arrived = static_cast<double>(arrived) / s.runs;
        s.blocked = static_cast<double>(blocked) / s.runs;
        s.collided = static_cast<double>(collided) / s.runs;
      }
      s.deviation = spread(deviations);
      s.cross_track = spread(cross);
      summary.push_back(s);
    }
  return summary;
}

std::vector<LoopSweepSummary> summarize_loop(const std::vector<SweepRow>& rows,
                                             const std::vector<int>& speed_sets) {
  std::vector<LoopSweepSummary> summary;
  for (int k : speed_sets)
    for (Method method : {Method::modified, Method::classic}) {
      LoopSweepSummary s;
      s.speed_set = k;
      s.method = method;
      std::vector<double> errors;
      int arrived = 0, blocked = 0, no_progress = 0, time_limit = 0, collided = 0;
      long replans = 0, deviation_replans = 0;
      for (const SweepRow& r : rows) {
        if (r.speed_set != k || r.method != method) continue;
        ++s.runs;
        arrived += r.outcome == DriveOutcome::arrived;
        blocked += r.outcome == DriveOutcome::blocked;
        no_progress += r.outcome == DriveOutcome::no_progress;
        time_limit += r.outcome == DriveOutcome::time_limit;
        collided += r.footprint_collided;
        replans += r.replans;
        deviation_replans += r.deviation_replans;
        s.driven_length += r.driven_length;
        errors.push_back(r.max_path_error);
      }
      if (s.runs > 0) {
        const double runs = s.runs;
        s.arrived = arrived / runs, s.blocked = blocked / runs, s.no_progress = no_progress / runs;
        s.time_limit = time_limit / runs, s.collided = collided / runs;
      }
      if (s.driven_length > 0.0) {
        s.replans_per_100m = 100.0 * static_cast<double>(replans) / s.driven_length;
        s.deviation_replans_per_100m = 100.0 * static_cast<double>(deviation_replans) / s.driven_length;
      }
      s.path_error = spread(errors);
      summary.push_back(s);
    }
  return summary;
}

}  // namespace tentacles
