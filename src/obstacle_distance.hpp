#pragma once

// The search for the nearest obstacle square, shared by obstacle_clearance() and footprint_clearance().

#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/geometry.hpp"

namespace tentacles::detail {

/// The least squared distance, in cells, from a convex polygon given in continuous cell coordinates
/// (counter-clockwise, or a single point; min_x..max_y its bounding box) to the square of an obstacle cell of
/// the map, when that is below `best` cells; else best². 0 when one touches or overlaps it.
double obstacle_distance2(const CollisionMap& map, const std::vector<Vec2>& polygon, double min_x,
                          double max_x, double min_y, double max_y, double best);

}  // namespace tentacles::detail
