#pragma once

// The driven footprint, checked against the map without gaps: drive_closed_loop() (closed_loop.cpp) and the
// loop modes (replanning.cpp) drive the simulator through it.

#include <algorithm>
#include <cmath>
#include <optional>

#include "tentacles/closed_loop.hpp"
#include "tentacles/collision.hpp"
#include "tentacles/crowd.hpp"
#include "tentacles/crowd_simulation.hpp"
#include "tentacles/simulator.hpp"

namespace tentacles::detail {

// Issue 14 point 2: what the map does not hold, checked too: the unmapped obstacles and the pedestrians at
// each instant (`speed`, the fastest of them [m/s]). A contact counts as a collision (under its claim) only
// while the chair moves, its fastest footprint point faster than `moving_speed` [m/s]; a contact at rest
// (a pedestrian walking into the chair standing still) is recorded apart.
// With pedestrians that react (PedestrianReaction::social_force), `simulation` holds where they are, stepped
// by the loop; `speed` is then its speed_bound().
struct CrowdTruth {
  const Crowd* crowd = nullptr;
  const CrowdSimulation* simulation = nullptr;
  double speed = 0.0;
  double moving_speed = 0.05;
};

// Watches the driven footprint between successive states of the simulator, and records per claim the
// closest approach and the first collision.
class FootprintMonitor {
 public:
  // `reach` bounds how fast any footprint point can move during the run [m/s].
  FootprintMonitor(const CollisionChecker& truth, double limit, double reach, ClosedLoopResult& result,
                   CrowdTruth crowd = {})
      : truth_(truth), limit_(limit), reach_(reach + crowd.speed), result_(result), crowd_(crowd) {
    radius_ = truth.robot().footprint.circumscribed_radius();
    result_.closest.fill(limit);
  }

  void begin(const RobotState& state) { clearance_ = look(state, Claim::none); }
  double clearance() const { return clearance_; }

  /// Advances the simulator by `duration` under `claim`, checking the footprint all the way. The loop
  /// advances at most a control period (1 s) at a time, or before the first command takes effect the model's
  /// latency: within the simulator's 10 s either way.
  void advance(DifferentialDriveSimulator& simulator, double duration, Claim claim) {
    if (duration <= 0.0) return;
    const RobotState before = simulator.state();
    const double clearance_before = clearance_;
    // A copy to look closer with, only when this stretch might need it.
    std::optional<DifferentialDriveSimulator> copy;
    if (clearance_before <= 2.0 * reach_ * duration) copy.emplace(simulator);
    simulator.advance(duration);
    const RobotState& after = simulator.state();
    clearance_ = look(after, claim);
    if (!proven_free(before, clearance_before, after, clearance_, duration)) {
      if (copy) {
        refine(*copy, before, clearance_before, duration, claim, duration * kFinest);
      } else {
        // Faster than the run's bound (wheel noise beyond six deviations): nothing to look closer with, so
        // the stretch counts as unproven.
        record_unproven(before, claim);
      }
    }
    result_.duration[static_cast<std::size_t>(claim)] += duration;
    result_.driven_length += std::hypot(after.pose.x - before.pose.x, after.pose.y - before.pose.y);
  }

 private:
  static constexpr double kFinest = 1.0 / 1024.0;  // of a stretch: the shortest piece looked at

  void record_unproven(const RobotState& start, Claim claim) {
    const std::size_t c = static_cast<std::size_t>(claim);
    if (crowd_.crowd && !moving(start)) {
      if (!result_.rest_contact)
        result_.rest_contact = LoopCollision{Elimination::none, start.time, start.pose};
      return;
    }
    if (crowd_.crowd && !result_.moving_contact)
      result_.moving_contact = LoopCollision{Elimination::none, start.time, start.pose};
    if (result_.collision[c]) return;
    result_.collision[c] = LoopCollision{Elimination::none, start.time, start.pose};
    result_.closest[c] = 0.0;
  }

  // The most that any footprint point can move between two states `duration` apart: twice the larger of the
  // two speeds (within a control period the speed and yaw rate move monotonically, or by the motor lag's
  // little overshoot; twice is ample).
  double travel_bound(const RobotState& a, const RobotState& b, double duration) const {
    return 2.0 * duration *
           (std::max(std::abs(a.speed), std::abs(b.speed)) +
            radius_ * std::max(std::abs(a.yaw_rate), std::abs(b.yaw_rate)) + crowd_.speed);
  }

  // The clearance is 1-Lipschitz in how far the footprint's points move, so it stays positive between two
  // poses whose clearances add up to more than the points can travel.
  bool proven_free(const RobotState& a, double clearance_a, const RobotState& b, double clearance_b,
                   double duration) const {
    return clearance_a + clearance_b > travel_bound(a, b, duration);
  }

  void refine(DifferentialDriveSimulator& simulator, const RobotState& start, double clearance_start,
              double duration, Claim claim, double finest) {
    if (result_.collision[static_cast<std::size_t>(claim)]) return;  // already counted: nothing to learn
    if (duration < finest) {
      record_unproven(start, claim);
      return;
    }
    const double half = 0.5 * duration;
    DifferentialDriveSimulator first = simulator;
    simulator.advance(half);
    const RobotState middle = simulator.state();
    const double clearance_middle = look(middle, claim);
    if (!proven_free(start, clearance_start, middle, clearance_middle, half))
      refine(first, start, clearance_start, half, claim, finest);
    DifferentialDriveSimulator second = simulator;
    simulator.advance(half);
    const RobotState end = simulator.state();
    const double clearance_end = look(end, claim);
    if (!proven_free(middle, clearance_middle, end, clearance_end, half))
      refine(second, middle, clearance_middle, half, claim, finest);
  }

  // The clearance at a state, recorded under the claim; a pose in contact is checked for a collision.
  double look(const RobotState& state, Claim claim) {
    const std::size_t c = static_cast<std::size_t>(claim);
    double clearance = footprint_clearance(truth_, state.pose, limit_);
    if (crowd_.crowd) {
      const double others = polygon_clearance(
          truth_.robot().footprint.at(state.pose),
          crowd_.simulation ? crowd_.simulation->shapes(state.time) : crowd_shapes(*crowd_.crowd, state.time),
          limit_);
      clearance = std::min(clearance, others);
      result_.closest[c] = std::min(result_.closest[c], clearance);
      if (clearance > 0.0) return clearance;
      Elimination reason = truth_.check_pose(state.pose);
      if (reason == Elimination::none && others <= 0.0) reason = Elimination::obstacle;
      if (reason == Elimination::none) return clearance;
      const LoopCollision contact{reason, state.time, state.pose};
      if (!moving(state)) {
        if (!result_.rest_contact) result_.rest_contact = contact;
        return clearance;
      }
      if (!result_.moving_contact) result_.moving_contact = contact;
      if (!result_.collision[c]) result_.collision[c] = contact;
      return clearance;
    }
    result_.closest[c] = std::min(result_.closest[c], clearance);
    if (clearance <= 0.0 && !result_.collision[c]) {
      const Elimination reason = truth_.check_pose(state.pose);
      if (reason != Elimination::none) result_.collision[c] = LoopCollision{reason, state.time, state.pose};
    }
    return clearance;
  }

  bool moving(const RobotState& state) const {
    return std::abs(state.speed) + radius_ * std::abs(state.yaw_rate) > crowd_.moving_speed;
  }

  const CollisionChecker& truth_;
  double limit_, reach_, radius_;
  ClosedLoopResult& result_;
  CrowdTruth crowd_;
  double clearance_ = 0.0;  // at the simulator's current state
};

}  // namespace tentacles::detail
