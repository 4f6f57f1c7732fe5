#pragma once

#include <vector>

#include "tentacles/geometry.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles {

class Planner;
class RouteField;
class SweepMemo;

/// What a step's critics and prerequisites know about the step being planned: one a step, passed with every
/// call, so that they need no per-step state and one planner can serve several threads.
struct StepContext {
  Vec2 destination;
  double travelled_length = 0.0;     // length of the tentacles chosen so far [m]
  double speed = 0.0;                // v_k of the speed set [m/s]
  double zoom = 1.0;                 // β of the step's candidates
  const Planner* planner = nullptr;  // the planner taking the step: its tentacles, checker and config
  // The route to `destination` when the planner's heuristic is route (Planner::route), else null.
  const RouteField* route = nullptr;
  // Method::dwa (issue 13, point 6's peer): the route's local part from the step's state (dwa.hpp's
  // local_path), which DwaPathCritic scores the distance to; null for the tentacle methods.
  const std::vector<Vec2>* local_path = nullptr;
  // Issue 13 point 7 (the planning step): what the step's candidate sweeps proved so far, for the later
  // ones (CollisionChecker::sweep); null for none.
  SweepMemo* sweep_memo = nullptr;
};

/// One candidate: the tentacle and the part of it that counts (cut where it enters the arrival circle).
struct CandidateView {
  const Tentacle* tentacle = nullptr;
  double length = 0.0;   // [m]
  MotionState end;       // the state at `length`
  bool arrives = false;  // enters the arrival circle, at `length`
  bool partial = false;  // blocked beyond `length`, its last free sample (PlannerConfig::partial_tentacles)
};

}  // namespace tentacles
