#pragma once

#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/geometry.hpp"

namespace tentacles {

/// The distance from an outline in the world frame (Footprint::at(pose): convex and counter-clockwise, or a
/// single point) to the nearest obstacle cell's square of the map [m]: 0 when it touches or overlaps one,
/// `limit` when none is nearer than that, `limit` in (0, 10] m (kMaxClearanceLimit). Exact (to round-off)
/// below the limit. Only obstacle cells count: not the map's edge, not the boundaries. That is what a
/// simulator measures of a robot in a map with an open end (ros/maps/corridor.pgm is open to its west
/// edge); footprint_clearance() (closed_loop.hpp) adds the edge and the boundaries, and
/// CollisionChecker::clearance() is a cheaper lower bound of both. The outline's vertices need not lie on the
/// map; each within kMaxCoordinate of the origin.
double obstacle_clearance(const CollisionMap& map, const std::vector<Vec2>& outline, double limit);

}  // namespace tentacles
