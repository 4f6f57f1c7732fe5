#include "tentacles/plan_result.hpp"

#include "check.hpp"

namespace tentacles {

std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::arrived:
      return "arrived";
    case PlanStatus::destination_invalid:
      return "destination_invalid";
    case PlanStatus::all_blocked:
      return "all_blocked";
    case PlanStatus::iteration_limit:
      return "iteration_limit";
    case PlanStatus::no_progress:
      return "no_progress";
  }
  return "unknown";
}

double PlanResult::length() const {
  double total = 0.0;
  for (const auto& segment : segments) total += segment.length;
  return total;
}

double PlanResult::duration() const {
  double total = 0.0;
  for (const auto& segment : segments) total += segment.length / segment.tentacle.speed();
  return total;
}

MotionState PlanResult::end_state() const {
  if (segments.empty()) return {};
  return segments.back().tentacle.state_at(segments.back().length);
}

std::vector<PathPoint> path_points(const PlanResult& plan, const MotionState& start, double spacing) {
  detail::require_positive("spacing", spacing);
  double count = 1.0, length = 0.0;
  for (const auto& segment : plan.segments) {
    count += detail::sample_steps(segment.length, spacing);
    length += segment.length;
  }
  detail::require_points(spacing, count, length, static_cast<double>(plan.segments.size()), kMaxPathPoints,
                         "path");
  std::vector<PathPoint> points;
  points.reserve(static_cast<std::size_t>(count));
  points.push_back({start.pose.x, start.pose.y, start.pose.theta, 0.0});
  double t0 = 0.0;
  for (const auto& segment : plan.segments) {
    const Tentacle& t = segment.tentacle;
    const std::vector<TentacleSample> samples = t.sample(spacing, segment.length);
    // The first is the previous segment's end, already in.
    for (std::size_t n = 1; n < samples.size(); ++n) {
      const MotionState& s = samples[n].state;
      points.push_back({s.pose.x, s.pose.y, s.pose.theta, t0 + samples[n].time});
    }
    t0 += segment.length / t.speed();
  }
  return points;
}

}  // namespace tentacles
