#pragma once

// Exact, brute-force geometry for the tests: distances between the robot's footprint and the true obstacle
// shapes, written without the library's grid code.

#include <algorithm>
#include <cmath>
#include <variant>
#include <vector>

#include "tentacles/geometry.hpp"
#include "tentacles/robot.hpp"

namespace tentacles::test {

inline bool point_in_convex(const std::vector<Vec2>& polygon, Vec2 p) {
  for (std::size_t i = 0; i < polygon.size(); ++i)
    if (cross(polygon[(i + 1) % polygon.size()] - polygon[i], p - polygon[i]) < 0.0) return false;
  return true;
}

/// Distance between a convex polygon (or a single point) and a convex polygon; 0 when they overlap.
inline double polygon_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (a.size() == 1)
    return point_in_convex(b, a[0]) ? 0.0 : [&] {
      double best = INFINITY;
      for (std::size_t j = 0; j < b.size(); ++j)
        best = std::min(best, distance_to_segment(a[0], b[j], b[(j + 1) % b.size()]));
      return best;
    }();
  for (const Vec2& p : a)
    if (point_in_convex(b, p)) return 0.0;
  for (const Vec2& p : b)
    if (point_in_convex(a, p)) return 0.0;
  double best = INFINITY;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vec2 a0 = a[i], a1 = a[(i + 1) % a.size()], b0 = b[j], b1 = b[(j + 1) % b.size()];
      if (segments_intersect(a0, a1, b0, b1)) return 0.0;
      best = std::min({best, distance_to_segment(a0, b0, b1), distance_to_segment(a1, b0, b1),
                       distance_to_segment(b0, a0, a1), distance_to_segment(b1, a0, a1)});
    }
  return best;
}

/// Distance between the footprint outline (world frame) and one shape; 0 when they overlap.
inline double footprint_distance(const std::vector<Vec2>& outline, const Shape& shape) {
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    if (outline.size() == 1) return std::max(0.0, norm(outline[0] - circle->centre) - circle->radius);
    if (point_in_convex(outline, circle->centre)) return 0.0;
    double best = INFINITY;
    for (std::size_t i = 0; i < outline.size(); ++i)
      best =
          std::min(best, distance_to_segment(circle->centre, outline[i], outline[(i + 1) % outline.size()]));
    return std::max(0.0, best - circle->radius);
  }
  return polygon_distance(outline, corners(std::get<Rectangle>(shape)));
}

inline double footprint_distance(const std::vector<Vec2>& outline, const std::vector<Shape>& shapes) {
  double best = INFINITY;
  for (const Shape& shape : shapes) best = std::min(best, footprint_distance(outline, shape));
  return best;
}

}  // namespace tentacles::test
