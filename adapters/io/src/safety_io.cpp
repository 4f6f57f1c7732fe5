#include "tentacles/io/safety_io.hpp"

#include <fmt/format.h>

namespace tentacles::io {

namespace {

constexpr Claim kClaims[] = {Claim::none, Claim::chosen, Claim::committed, Claim::stopping};

std::size_t at(Claim claim) {
  return static_cast<std::size_t>(claim);
}

}  // namespace

std::string safety_to_csv(const std::vector<SafetyRow>& rows) {
  std::string out =
      "case,case_seed,speed_set,alpha,method,model,robot,start_x,start_y,start_theta,start_yaw_rate,"
      "destination_x,destination_y,outcome,time,driven_length,steps,committed_steps,stops,vetoed,"
      "unusable_measurements";
  for (Claim claim : kClaims) {
    const auto name = to_string(claim);
    out += fmt::format(
        ",{0}_time,{0}_closest,{0}_collision_reason,{0}_collision_time,{0}_collision_x,"
        "{0}_collision_y,{0}_collision_theta",
        name);
  }
  out += "\n";
  for (const SafetyRow& row : rows) {
    const ClosedLoopResult& r = row.result;
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", row.case_index,
                       row.case_seed, row.speed_set, row.alpha, to_string(row.method), row.model, row.robot,
                       row.start.pose.x, row.start.pose.y, row.start.pose.theta, row.start.yaw_rate,
                       row.destination.x, row.destination.y, to_string(r.outcome), r.time, r.driven_length,
                       r.steps, r.committed_steps, r.stops, r.vetoed, r.unusable_measurements);
    for (Claim claim : kClaims) {
      const auto& collision = r.collision[at(claim)];
      out += fmt::format(",{},{}", r.duration[at(claim)], r.closest[at(claim)]);
      if (collision)
        out += fmt::format(",{},{},{},{},{}",
                           collision->reason == Elimination::none ? "unproven" : to_string(collision->reason),
                           collision->time, collision->pose.x, collision->pose.y, collision->pose.theta);
      else
        out += ",,,,,";
    }
    out += "\n";
  }
  return out;
}

nlohmann::json safety_summary_to_json(const std::vector<SafetySummary>& summary) {
  nlohmann::json rows = nlohmann::json::array();
  for (const SafetySummary& s : summary) {
    nlohmann::json collided = nlohmann::json::object(), closest = nlohmann::json::object();
    for (Claim claim : kClaims) {
      collided[std::string(to_string(claim))] = s.collided[at(claim)];
      closest[std::string(to_string(claim))] = s.closest[at(claim)];
    }
    rows.push_back({{"method", std::string(to_string(s.method))},
                    {"model", s.model},
                    {"robot", s.robot},
                    {"runs", s.runs},
                    {"arrived", s.arrived},
                    {"blocked", s.blocked},
                    {"no_progress", s.no_progress},
                    {"time_limit", s.time_limit},
                    {"steps", s.steps},
                    {"vetoed", s.vetoed},
                    {"unusable_measurements", s.unusable_measurements},
                    {"collided_while_claimed_safe", s.claimed},
                    {"collided", collided},
                    {"closest", closest}});
  }
  return rows;
}

std::string safety_summary_to_markdown(const std::vector<SafetySummary>& summary) {
  std::string out =
      "| method | model | robot | runs | arrived | blocked | no progress | collided while claimed safe | "
      "closest while claimed safe [m] | collided while stopping | closest while stopping [m] | vetoed |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SafetySummary& s : summary) {
    const double claimed_closest = std::min(s.closest[at(Claim::chosen)], s.closest[at(Claim::committed)]);
    out +=
        fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.4f} | {} | {:.4f} | {:.2f}% |\n",
                    to_string(s.method), s.model, s.robot, s.runs, s.arrived, s.blocked,
                    s.no_progress + s.time_limit, s.claimed, claimed_closest, s.collided[at(Claim::stopping)],
                    s.closest[at(Claim::stopping)], s.steps > 0 ? 100.0 * s.vetoed / s.steps : 0.0);
  }
  return out;
}

}  // namespace tentacles::io
