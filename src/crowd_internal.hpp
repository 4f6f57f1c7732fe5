#pragma once

// What crowd.cpp and crowd_simulation.cpp share: where a pedestrian is along its path, and whether a disc
// stands on free space.

#include "tentacles/collision.hpp"
#include "tentacles/crowd.hpp"

namespace tentacles::detail {

/// Where a blind pedestrian is at a time: how far from `from` along its path [m], whether it walks (or
/// stands) toward `to`, and how long it still stands at the end it reached (0 while walking) [s].
struct PathState {
  double along = 0.0;
  bool outbound = true;
  double pause_left = 0.0;
};
PathState path_state(const Pedestrian& pedestrian, double time);

/// Whether a disc of `radius` (plus `slack`) about `point` lies on the map and clear of every obstacle
/// cell's square, judged conservatively from the distance field.
bool disc_free(const CollisionMap& map, Vec2 point, double radius, double slack = 0.0);

/// The point of `shape` nearest to `point` (the point itself when inside).
Vec2 nearest_point(const Shape& shape, Vec2 point);

}  // namespace tentacles::detail
