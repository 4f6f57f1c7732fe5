#include "tentacles/io/plan_io.hpp"

#include "tentacles/io/pattern_io.hpp"

namespace tentacles::io {

nlohmann::json eliminated_to_json(const SelectionTally& tally) {
  nlohmann::json json = nlohmann::json::object();
  for (const ReasonCount& r : tally.reasons)
    if (r.stage == SelectionStage::prerequisite) json[r.reason.name] = r.count;
  return json;
}

nlohmann::json plan_to_json(const PlanResult& plan, const Planner& planner, const MotionState& start,
                            Vec2 destination, double spacing) {
  nlohmann::json segments = nlohmann::json::array();
  for (const Segment& segment : plan.segments) {
    const StepResult& step = plan.steps[segment.step];
    nlohmann::json points = nlohmann::json::array();
    const Tentacle& t = segment.tentacle;
    for (const TentacleSample& sample : t.sample(spacing, segment.length))
      points.push_back({sample.state.pose.x, sample.state.pose.y});
    segments.push_back({{"index", t.index()},
                        {"start", to_json(t.start())},
                        {"length", segment.length},
                        {"tentacle_length", t.length()},
                        {"zoom", segment.zoom},
                        {"yaw_rate", t.yaw_rate()},
                        {"end", to_json(t.state_at(segment.length))},
                        {"feasible", step.tally.feasible},
                        {"eliminated", eliminated_to_json(step.tally)},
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
                       {"eliminated", eliminated_to_json(plan.steps.back().tally)}};
  return json;
}

}  // namespace tentacles::io
