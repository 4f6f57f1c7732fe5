#include "tentacles/io/run_io.hpp"

#include <fmt/format.h>

#include "tentacles/io/pattern_io.hpp"
#include "tentacles/io/plan_io.hpp"

namespace tentacles::io {

nlohmann::json robot_model_to_json(const RobotModelParams& m) {
  return {{"kind", std::string(to_string(m.kind))},
          {"max_acceleration", m.max_acceleration},
          {"max_deceleration", m.max_deceleration},
          {"command_latency", m.command_latency},
          {"motor_time_constant", m.motor_time_constant},
          {"wheel_acceleration_limit", m.wheel_acceleration_limit},
          {"wheel_speed_noise", m.wheel_speed_noise},
          {"noise_seed", m.noise_seed}};
}

nlohmann::json robot_model_to_json(const Robot& robot, const RobotModelParams& model) {
  nlohmann::json json = robot_model_to_json(model);
  json["track_width"] = robot.track_width;
  json["rotational_acceleration"] = robot.rotational_acceleration;
  return json;
}

nlohmann::json metrics_to_json(const Run& run) {
  nlohmann::json metrics = {{"max_deviation", run.deviation.max_time_aligned},
                            {"rms_deviation", run.deviation.rms_time_aligned},
                            {"max_cross_track", run.deviation.max_cross_track},
                            {"rms_cross_track", run.deviation.rms_cross_track},
                            {"collided", run.collision.has_value()}};
  if (run.collision)
    metrics["collision"] = {{"reason", std::string(to_string(run.collision->reason))},
                            {"time", run.collision->time},
                            {"pose", to_json(run.collision->pose)}};
  return metrics;
}

nlohmann::json run_to_json(const Run& run, const Planner& planner, const MotionState& start, Vec2 destination,
                           const RobotModelParams& model, const ExecutionParams& execution) {
  nlohmann::json planned = nlohmann::json::array(), driven = nlohmann::json::array();
  const double end = run.plan.duration();
  for (const TrajectoryPoint& p : run.execution.ticks) {
    driven.push_back({p.time, p.pose.x, p.pose.y, p.pose.theta, p.speed, p.yaw_rate});
    if (p.time <= end + 1e-9) {
      const MotionState s = planned_state_at(run.plan, start, p.time);
      planned.push_back({p.time, s.pose.x, s.pose.y, s.pose.theta});
    }
  }
  return {{"status", std::string(to_string(run.plan.status))},
          {"message", run.plan.message},
          {"method", std::string(to_string(planner.config().method))},
          {"speed_set", planner.config().speed_set},
          {"speed", planner.speed_set().speed()},
          {"robot_model", robot_model_to_json(planner.checker().robot(), model)},
          {"control_rate", execution.control_rate},
          {"metrics", metrics_to_json(run)},
          {"plan", plan_to_json(run.plan, planner, start, destination, 0.1)},
          {"planned_path", std::move(planned)},
          {"true_path", std::move(driven)}};
}

std::string sweep_to_csv(const std::vector<SweepRow>& rows) {
  std::string out =
      "map,map_seed,speed_set,method,status,segments,length,max_deviation,rms_deviation,"
      "max_cross_track,collided\n";
  for (const SweepRow& r : rows)
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", r.map, r.map_seed, r.speed_set,
                       to_string(r.method), to_string(r.status), r.segments, r.length, r.max_deviation,
                       r.rms_deviation, r.max_cross_track, r.collided ? 1 : 0);
  return out;
}

nlohmann::json summary_to_json(const std::vector<SweepSummary>& summary) {
  nlohmann::json rows = nlohmann::json::array();
  for (const SweepSummary& s : summary)
    rows.push_back({{"speed_set", s.speed_set},
                    {"method", std::string(to_string(s.method))},
                    {"runs", s.runs},
                    {"arrived", s.arrived},
                    {"blocked", s.blocked},
                    {"collided", s.collided},
                    {"deviation_median", s.deviation.median},
                    {"deviation_p95", s.deviation.p95},
                    {"deviation_max", s.deviation.max},
                    {"cross_track_median", s.cross_track.median},
                    {"cross_track_p95", s.cross_track.p95},
                    {"cross_track_max", s.cross_track.max}});
  return rows;
}

std::string summary_to_markdown(const std::vector<SweepSummary>& summary) {
  std::string out =
      "| set | method | runs | arrived | blocked | true path collided | deviation median [m] | p95 [m] | max "
      "[m] |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const SweepSummary& s : summary)
    out += fmt::format("| {} | {} | {} | {:.1f}% | {:.1f}% | {:.1f}% | {:.3g} | {:.3g} | {:.3g} |\n",
                       s.speed_set, to_string(s.method), s.runs, 100.0 * s.arrived, 100.0 * s.blocked,
                       100.0 * s.collided, s.deviation.median, s.deviation.p95, s.deviation.max);
  return out;
}

}  // namespace tentacles::io
