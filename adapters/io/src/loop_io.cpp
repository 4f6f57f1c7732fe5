#include "tentacles/io/loop_io.hpp"

#include <fmt/format.h>

#include "tentacles/io/pattern_io.hpp"
#include "tentacles/io/plan_io.hpp"
#include "tentacles/io/run_io.hpp"

namespace tentacles::io {

nlohmann::json loop_params_to_json(const LoopParams& p) {
  nlohmann::json json = {{"mode", std::string(to_string(p.mode))},
                         {"control_rate", p.closed_loop.control_rate}};
  if (p.mode == LoopMode::receding)
    json["replan_rate"] = p.closed_loop.control_rate / p.closed_loop.ticks_per_replan;
  if (p.mode == LoopMode::replan_on_deviation) json["replan_deviation"] = p.replan_deviation;
  if (const auto& c = p.closed_loop.crowd) {  // issue 14 point 2
    nlohmann::json people = nlohmann::json::array(), unmapped = nlohmann::json::array();
    const bool react = c->crowd.reaction == PedestrianReaction::social_force;
    for (const Pedestrian& person : c->crowd.people) {
      people.push_back({{"from", {person.from.x, person.from.y}},
                        {"to", {person.to.x, person.to.y}},
                        {"speed", person.speed},
                        {"phase", person.phase},
                        {"radius", person.radius},
                        {"pause", person.pause},
                        {"crosses_route", person.crosses_route}});
      if (react) people.back()["reaction_time"] = person.reaction_time;
    }
    for (const Shape& shape : c->crowd.unmapped) {
      if (const auto* circle = std::get_if<Circle>(&shape))
        unmapped.push_back(
            {{"circle", {{"x", circle->centre.x}, {"y", circle->centre.y}, {"radius", circle->radius}}}});
      else {
        const auto& r = std::get<Rectangle>(shape);
        unmapped.push_back({{"rectangle",
                             {{"x", r.centre.x},
                              {"y", r.centre.y},
                              {"length", r.length},
                              {"width", r.width},
                              {"yaw", r.yaw}}}});
      }
    }
    json["crowd"] = {{"people", std::move(people)},
                     {"unmapped", std::move(unmapped)},
                     {"moving_speed", c->moving_speed},
                     {"slow_distance", c->slow_distance},
                     {"lidar",
                      {{"beams", c->lidar.beams},
                       {"field_of_view", c->lidar.field_of_view},
                       {"range_min", c->lidar.range_min},
                       {"range_max", c->lidar.range_max},
                       {"range_noise", c->lidar.range_noise},
                       {"seed", c->lidar.seed}}}};
    // Only when on, so that the runs without them stay as they were.
    if (react) json["crowd"]["reaction"] = "social_force";
    if (c->turn_seen_within > 0.0) json["crowd"]["turn_seen_within"] = c->turn_seen_within;
  }
  return json;
}

nlohmann::json loop_metrics_to_json(const LoopRun& run) {
  nlohmann::json metrics = {
      {"outcome", std::string(to_string(run.outcome))},
      {"message", run.message},
      {"time", run.time},
      {"driven_length", run.driven_length},
      {"replans", run.replans.size()},
      {"deviation_replans", run.replans_for(ReplanReason::deviation)},
      {"chain_end_replans", run.replans_for(ReplanReason::chain_end)},
      {"replans_per_100m", run.replans_per_100m()},
      {"deviation_replans_per_100m", run.replans_per_100m(ReplanReason::deviation)},
      {"max_deviation", run.max_deviation ? nlohmann::json(*run.max_deviation) : nlohmann::json(nullptr)},
      {"closest", run.closest},
      {"collided", run.collision.has_value()}};
  if (run.collision)
    metrics["collision"] = {{"reason", std::string(to_string(run.collision->reason))},
                            {"time", run.collision->time},
                            {"pose", to_json(run.collision->pose)}};
  // Issue 14 point 2: among people, a collision is a contact while the chair moved; one at rest apart.
  if (run.crowd) {
    metrics["collisions_counted"] = "while moving";
    metrics["moving_collisions"] = run.collision ? 1 : 0;
    metrics["rest_contacts"] = run.rest_contact ? 1 : 0;
    metrics["scans"] = run.scans;
    if (run.rest_contact)
      metrics["rest_contact"] = {{"reason", std::string(to_string(run.rest_contact->reason))},
                                 {"time", run.rest_contact->time},
                                 {"pose", to_json(run.rest_contact->pose)}};
  }
  return metrics;
}

nlohmann::json loop_run_to_json(const LoopRun& run, const Planner& planner, const MotionState& start,
                                Vec2 destination, const RobotModelParams& model, const LoopParams& params) {
  nlohmann::json replans = nlohmann::json::array(), plans = nlohmann::json::array(),
                 driven = nlohmann::json::array();
  for (const Replan& r : run.replans)
    replans.push_back({{"time", r.time},
                       {"reason", std::string(to_string(r.reason))},
                       {"deviation", r.deviation},
                       {"state",
                        {{"x", r.measured.pose.x},
                         {"y", r.measured.pose.y},
                         {"theta", r.measured.pose.theta},
                         {"speed", r.measured.speed},
                         {"yaw_rate", r.measured.yaw_rate}}}});
  for (const LoopPlan& p : run.plans)
    plans.push_back({{"time", p.time},
                     {"start", to_json(p.start)},
                     {"plan", plan_to_json(p.plan, planner, p.start, destination, 0.1)}});
  for (const TrajectoryPoint& p : run.trace)
    driven.push_back({p.time, p.pose.x, p.pose.y, p.pose.theta, p.speed, p.yaw_rate});
  return {{"status", std::string(to_string(run.outcome))},
          {"message", run.message},
          {"loop", loop_params_to_json(params)},
          {"method", std::string(to_string(planner.config().method))},
          {"speed_set", planner.config().speed_set},
          {"speed", planner.speed_set().speed()},
          {"start", to_json(start)},
          {"robot_model", robot_model_to_json(planner.checker().robot(), model)},
          {"control_rate", params.closed_loop.control_rate},
          {"metrics", loop_metrics_to_json(run)},
          {"replans", std::move(replans)},
          {"plans", std::move(plans)},
          {"true_path", std::move(driven)}};
}

std::string loop_sweep_to_csv(const std::vector<SweepRow>& rows) {
  std::string out =
      "map,map_seed,speed_set,method,loop,outcome,replans,deviation_replans,driven_length,"
      "replans_per_100m,deviation_replans_per_100m,time,max_path_error,collided\n";
  for (const SweepRow& r : rows) {
    const double per_100m = r.driven_length > 0.0 ? 100.0 / r.driven_length : 0.0;
    out +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.map, r.map_seed, r.speed_set,
                    to_string(r.method), to_string(r.loop), to_string(r.outcome), r.replans,
                    r.deviation_replans, r.driven_length, r.replans * per_100m,
                    r.deviation_replans * per_100m, r.time, r.max_path_error, r.footprint_collided ? 1 : 0);
  }
  return out;
}

nlohmann::json loop_summary_to_json(const std::vector<LoopSweepSummary>& summary) {
  nlohmann::json rows = nlohmann::json::array();
  for (const LoopSweepSummary& s : summary)
    rows.push_back({{"speed_set", s.speed_set},
                    {"method", std::string(to_string(s.method))},
                    {"runs", s.runs},
                    {"arrived", s.arrived},
                    {"blocked", s.blocked},
                    {"no_progress", s.no_progress},
                    {"time_limit", s.time_limit},
                    {"collided", s.collided},
                    {"driven_length", s.driven_length},
                    {"replans_per_100m", s.replans_per_100m},
                    {"deviation_replans_per_100m", s.deviation_replans_per_100m},
                    {"path_error_median", s.path_error.median},
                    {"path_error_p95", s.path_error.p95},
                    {"path_error_max", s.path_error.max}});
  return rows;
}

std::string loop_summary_to_markdown(const std::vector<LoopSweepSummary>& summary, LoopMode mode) {
  const bool deviation = mode == LoopMode::replan_on_deviation;
  std::string out =
      deviation
          ? "| set | method | runs | arrived | footprint collided | re-plans for deviation per 100 m | all "
            "re-plans per 100 m | biggest path error median [m] | p95 [m] | max [m] | blocked | no "
            "progress | time limit |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
          : "| set | method | runs | arrived | footprint collided | planning steps per 100 m | blocked | "
            "no progress | time limit |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const LoopSweepSummary& s : summary) {
    out += fmt::format("| {} | {} | {} | {:.1f}% | {:.1f}% |", s.speed_set, to_string(s.method), s.runs,
                       100.0 * s.arrived, 100.0 * s.collided);
    if (deviation)
      out += fmt::format(" {:.3g} | {:.3g} | {:.3g} | {:.3g} | {:.3g} |", s.deviation_replans_per_100m,
                         s.replans_per_100m, s.path_error.median, s.path_error.p95, s.path_error.max);
    else
      out += fmt::format(" {:.3g} |", s.replans_per_100m);
    out += fmt::format(" {:.1f}% | {:.1f}% | {:.1f}% |\n", 100.0 * s.blocked, 100.0 * s.no_progress,
                       100.0 * s.time_limit);
  }
  return out;
}

}  // namespace tentacles::io
