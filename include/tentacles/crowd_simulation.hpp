#pragma once

#include <cmath>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/crowd.hpp"
#include "tentacles/geometry.hpp"

namespace tentacles {

/// A pedestrian of a CrowdSimulation now.
struct PedestrianState {
  Vec2 position;              // [m]
  Vec2 velocity;              // [m/s]
  Vec2 facing{1.0, 0.0};      // the unit direction it last wanted to walk in: its field of view's axis
  bool outbound = true;       // walking (or standing) toward its path's `to`
  double pause_left = 0.0;    // how long it still stands at the end it reached [s]
  double noticed = INFINITY;  // when the chair came into its view (infinity: not in view now) [s]
  double held_up = 0.0;       // how long it has walked slower than a fifth of its speed [s]
};

/// The pedestrians of a Crowd with PedestrianReaction::social_force, stepped with the loop: each walks its
/// path back and forth (standing `pause` at its ends), at its own speed as the desired one, and avoids the
/// others, the walls (the map's obstacle cells), the unmapped obstacles and the chair by Helbing & Molnár's
/// social forces (SocialForceParams); held up for give_up_time, it turns back. It sees the chair only within
/// its field of view and reaction_time after the chair came into it. Integrated by semi-implicit Euler in
/// steps of at most time_step, all pedestrians at once from the same state; the speed is capped at
/// max_speed_factor times the desired one, and a step that would take a disc onto an obstacle cell (by
/// disc_free's conservative test) keeps the component of the move that stays clear, or stands: no pedestrian
/// enters a wall. Between two step() calls a pedestrian moves in a straight line at constant speed
/// (shapes()), so that no point of it moves faster than speed_bound(). Deterministic: no random draws (the
/// reaction times were drawn by make_crowd).
class CrowdSimulation {
 public:
  /// Every pedestrian where position() puts it at `time` [s] (finite), walking as it would there. `walls`
  /// (the map that the pedestrians walk on) must outlive the simulation.
  CrowdSimulation(const Crowd& crowd, const CollisionMap& walls, double time);

  /// Advances by `duration` [s] (in [0, 10]) while the chair's footprint is `chair` (world frame, convex,
  /// counter-clockwise, at least one point; empty: no chair), as the pedestrians see it throughout.
  void step(double duration, const std::vector<Vec2>& chair);

  double time() const { return time_; }
  const std::vector<PedestrianState>& states() const { return states_; }
  const Crowd& crowd() const { return crowd_; }
  /// The unmapped obstacles and each pedestrian as a Circle at `time`, between the last step's start and
  /// end (clamped to them): the straight line between the positions there.
  std::vector<Shape> shapes(double time) const;
  /// The fastest that any pedestrian can move [m/s].
  double speed_bound() const;

 private:
  Vec2 force(std::size_t person, const std::vector<Vec2>& chair, double time);

  Crowd crowd_;
  const CollisionMap* walls_;
  std::vector<PedestrianState> states_;
  std::vector<Vec2> previous_;  // the positions at the last step's start
  double time_ = 0.0, previous_time_ = 0.0;
};

}  // namespace tentacles
