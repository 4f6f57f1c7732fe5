#pragma once

// The planner settings of ros/config/norma_corridor.yaml (scenarios/corridor.yaml's), as the node reads them
// (every candidate checked, for the markers), for the tests and the fuzz target.

#include "tentacles/planner.hpp"

namespace tentacles_ros {

inline tentacles::PlannerConfig corridor_settings() {
  tentacles::PlannerConfig c;
  c.pattern.length_scale = 0.1;
  c.time_weight = 0.25;
  c.arrival_tolerance = 0.5;
  c.max_iterations = 300;
  c.candidate_checks = tentacles::CandidateChecks::all;
  return c;
}

}  // namespace tentacles_ros
