#include "tentacles/io/pattern_io.hpp"

#include <fmt/format.h>

namespace tentacles::io {

nlohmann::json to_json(const Pose& pose) {
  return {{"x", pose.x}, {"y", pose.y}, {"theta", pose.theta}};
}

nlohmann::json to_json(const MotionState& state) {
  return {
      {"x", state.pose.x}, {"y", state.pose.y}, {"theta", state.pose.theta}, {"yaw_rate", state.yaw_rate}};
}

nlohmann::json tentacle_to_json(const Tentacle& tentacle, double spacing) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& sample : tentacle.sample(spacing))
    points.push_back({sample.state.pose.x, sample.state.pose.y});
  const auto radius = tentacle.radius();
  return {
      {"index", tentacle.index()},
      {"curvature", tentacle.curvature()},
      {"radius", radius ? nlohmann::json(*radius) : nlohmann::json(nullptr)},
      {"length", tentacle.length()},
      {"yaw_rate", tentacle.yaw_rate()},
      {"transient_time", tentacle.transient_time()},
      {"transient_length", tentacle.transient_length()},
      {"end", to_json(tentacle.end().pose)},
      {"points", std::move(points)},
  };
}

nlohmann::json pattern_to_json(const PatternDescription& d, const std::vector<Tentacle>& pattern) {
  nlohmann::json tentacles = nlohmann::json::array();
  for (const auto& tentacle : pattern) tentacles.push_back(tentacle_to_json(tentacle, d.spacing));
  return {
      {"speed_set", d.speed_set},
      {"speed", d.speed},
      {"method", std::string(to_string(d.method))},
      {"initial_yaw_rate", d.initial_yaw_rate},
      {"rotational_acceleration", d.rotational_acceleration},
      {"zoom", d.zoom},
      {"spacing", d.spacing},
      {"tentacles", std::move(tentacles)},
  };
}

std::string pattern_to_csv(const std::vector<Tentacle>& pattern, double spacing) {
  std::string out = "index,arc_length,time,x,y,theta,yaw_rate\n";
  for (const auto& tentacle : pattern) {
    for (const auto& s : tentacle.sample(spacing)) {
      out += fmt::format("{},{},{},{},{},{},{}\n", tentacle.index(), s.arc_length, s.time, s.state.pose.x,
                         s.state.pose.y, s.state.pose.theta, s.state.yaw_rate);
    }
  }
  return out;
}

}  // namespace tentacles::io
