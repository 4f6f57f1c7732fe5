#include "tentacles/io/plan_io.hpp"

#include "tentacles/io/pattern_io.hpp"

namespace tentacles::io {

nlohmann::json eliminated_to_json(const EliminationCounts& counts) {
  return {{"obstacle", counts[static_cast<std::size_t>(Elimination::obstacle)]},
          {"boundary", counts[static_cast<std::size_t>(Elimination::boundary)]},
          {"off_map", counts[static_cast<std::size_t>(Elimination::off_map)]}};
}

nlohmann::json plan_to_json(const PlanResult& plan, const Planner& planner, const MotionState& start,
                            Vec2 destination, double spacing) {
  nlohmann::json segments = nlohmann::json::array();
  for (const Segment& segment : plan.segments) {
    const StepResult& step = plan.steps[segment.step];
    nlohmann::json points = nlohmann::json::array();
    const Tentacle& t = segment.tentacle;
    TentacleSample cursor{0.0, 0.0, t.start()};
    const auto steps = static_cast<long>(std::ceil(segment.length / spacing - 1e-9));
    for (long n = 0; n <= steps; ++n) {
      cursor = t.step(cursor, n == steps ? segment.length : static_cast<double>(n) * spacing);
      points.push_back({cursor.state.pose.x, cursor.state.pose.y});
    }
    segments.push_back({{"index", t.index()},
                        {"start", to_json(t.start())},
                        {"length", segment.length},
                        {"tentacle_length", t.length()},
                        {"zoom", segment.zoom},
                        {"yaw_rate", t.yaw_rate()},
                        {"end", to_json(t.state_at(segment.length))},
                        {"feasible", step.feasible()},
                        {"eliminated", eliminated_to_json(step.counts)},
                        {"unchecked", step.unchecked},
                        {"points", std::move(points)}});
  }
  nlohmann::json path = nlohmann::json::array();
  for (const PathPoint& p : path_points(plan, start, spacing)) path.push_back({p.x, p.y, p.theta, p.t});

  nlohmann::json json = {
      {"status", std::string(to_string(plan.status))},
      {"message", plan.message},
      {"method", std::string(to_string(planner.config().method))},
      {"speed_set", planner.config().speed_set},
      {"speed", planner.speed_set().speed()},
      {"start", to_json(start)},
      {"destination", {{"x", destination.x}, {"y", destination.y}}},
      {"arrival_tolerance", planner.config().arrival_tolerance},
      {"rotational_acceleration", planner.checker().robot().rotational_acceleration},
      {"robot", planner.checker().robot().name},
      {"length", plan.length()},
      {"duration", plan.duration()},
      {"segments", std::move(segments)},
      {"path", std::move(path)},
  };
  if (!plan.steps.empty() && plan.status == PlanStatus::all_blocked)
    json["blocked"] = {{"state", to_json(plan.steps.back().state)},
                       {"eliminated", eliminated_to_json(plan.steps.back().counts)}};
  return json;
}

}  // namespace tentacles::io
