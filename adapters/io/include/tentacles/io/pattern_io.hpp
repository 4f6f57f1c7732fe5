#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tentacles/tentacle.hpp"

namespace tentacles::io {

nlohmann::json to_json(const Pose& pose);
nlohmann::json to_json(const MotionState& state);

/// One tentacle as the `pattern` command documents it: index, curvature, radius (null when straight), length,
/// yaw_rate, transient_time, transient_length, end {x, y, theta} and points [[x, y], ...] every `spacing`
/// metres.
nlohmann::json tentacle_to_json(const Tentacle& tentacle, double spacing);

struct PatternDescription {
  int speed_set = 0;
  double speed = 0.0;  // [m/s]
  Method method = Method::modified;
  double initial_yaw_rate = 0.0;         // [rad/s]
  double rotational_acceleration = 0.0;  // [rad/s^2]
  double zoom = 1.0;
  double spacing = 0.02;  // [m]
};

nlohmann::json pattern_to_json(const PatternDescription& description, const std::vector<Tentacle>& pattern);

/// One row per sample: index,arc_length,time,x,y,theta,yaw_rate, after a header line.
std::string pattern_to_csv(const std::vector<Tentacle>& pattern, double spacing);

}  // namespace tentacles::io
