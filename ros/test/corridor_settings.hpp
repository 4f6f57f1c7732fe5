#pragma once

// The planner settings of ros/config/norma_corridor.yaml (scenarios/corridor.yaml's), for the tests and the
// fuzz target that plan through core.hpp.

#include "tentacles_ros/core.hpp"

namespace tentacles_ros {

inline core::PlannerSettings corridor_settings() {
  core::PlannerSettings s = core::default_planner_settings();
  s.length_scale = 0.1;
  s.time_weight = 0.25;
  s.arrival_tolerance = 0.5;
  s.max_iterations = 300;
  return s;
}

}  // namespace tentacles_ros
