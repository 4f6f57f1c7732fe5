#pragma once

#include <string>

#include "tentacles/planner.hpp"
#include "tentacles/plot/figure.hpp"
#include "tentacles/world.hpp"

namespace tentacles::plot {

/// The data box of a world: the map's extent.
Bounds world_bounds(const World& world);

/// Obstacles (exact shapes, or the grid where the shapes are not known) and boundaries, in black.
void draw_world(Panel& panel, const World& world);

/// Every step's candidates: eliminated red, feasible green, the chosen ones blue (thesis Figs. 5.1-5.5).
void draw_candidates(Panel& panel, const PlanResult& plan);

/// The start (blue star), the destination (red star) and the arrival circle.
void draw_endpoints(Panel& panel, const MotionState& start, Vec2 destination, double arrival_tolerance);

struct PlanPicture {
  std::string title;
  std::string subtitle;
  const World* world = nullptr;
  const PlanResult* plan = nullptr;
  MotionState start;
  Vec2 destination;
  double arrival_tolerance = 5.0;
};

std::string draw_plan(const PlanPicture& picture, ImageFormat format);

/// A curve of a tentacle for drawing, at most a few hundred vertices, up to `length`.
std::vector<Point> tentacle_polyline(const Tentacle& tentacle, double length);

}  // namespace tentacles::plot
