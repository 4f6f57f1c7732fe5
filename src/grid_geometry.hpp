#pragma once

// Shapes against grid cells, in continuous cell coordinates (cell (i, j) is the square [i, i+1) x [j, j+1)).

#include <algorithm>
#include <cmath>
#include <vector>

#include "tentacles/geometry.hpp"

namespace tentacles::detail {

/// True when the open unit square of cell (i, j) and the open convex polygon (counter-clockwise) overlap, by
/// the separating axis theorem: the two axes of the square and the outward normal of each polygon edge.
inline bool cell_meets_polygon(int i, int j, const std::vector<Vec2>& polygon, double min_x, double max_x,
                               double min_y, double max_y) {
  if (max_x <= i || min_x >= i + 1 || max_y <= j || min_y >= j + 1) return false;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = polygon[k], b = polygon[(k + 1) % n];
    const Vec2 normal{b.y - a.y, a.x - b.x};  // outward for a counter-clockwise polygon
    const double limit = dot(normal, a);
    // The square's corner that reaches least far along the normal.
    const double corner_x = normal.x >= 0.0 ? i : i + 1;
    const double corner_y = normal.y >= 0.0 ? j : j + 1;
    if (normal.x * corner_x + normal.y * corner_y >= limit) return false;
  }
  return true;
}

/// True when the open unit square of cell (i, j) and the open disc overlap.
inline bool cell_meets_disc(int i, int j, Vec2 centre, double radius) {
  const double nearest_x = std::clamp(centre.x, double(i), double(i + 1));
  const double nearest_y = std::clamp(centre.y, double(j), double(j + 1));
  const double dx = centre.x - nearest_x, dy = centre.y - nearest_y;
  return dx * dx + dy * dy < radius * radius;
}

}  // namespace tentacles::detail
