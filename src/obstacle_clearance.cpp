#include "tentacles/obstacle_clearance.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"
#include "grid_geometry.hpp"
#include "obstacle_distance.hpp"

namespace tentacles {

namespace {

// Squared distances, in cells: a point and the closed unit square of cell (i, j); a point and a segment.
double point_cell_distance2(Vec2 p, int i, int j) {
  const double dx = std::max({0.0, i - p.x, p.x - (i + 1.0)});
  const double dy = std::max({0.0, j - p.y, p.y - (j + 1.0)});
  return dx * dx + dy * dy;
}

double point_segment_distance2(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double length2 = dot(ab, ab);
  const double t = length2 > 0.0 ? std::clamp(dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
  const Vec2 d = p - (a + t * ab);
  return dot(d, d);
}

// The squared distance between a convex polygon (counter-clockwise, or a single point) and the unit square of
// cell (i, j): 0 when they overlap, else attained between a vertex of one and an edge of the other.
double polygon_cell_distance2(const std::vector<Vec2>& polygon, int i, int j, double min_x, double max_x,
                              double min_y, double max_y) {
  if (polygon.size() == 1) return point_cell_distance2(polygon[0], i, j);
  if (detail::cell_meets_polygon(i, j, polygon, min_x, max_x, min_y, max_y)) return 0.0;
  double best = INFINITY;
  const double fi = i, fj = j;
  const Vec2 square[4] = {{fi, fj}, {fi + 1.0, fj}, {fi + 1.0, fj + 1.0}, {fi, fj + 1.0}};
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    best = std::min(best, point_cell_distance2(polygon[k], i, j));
    for (const Vec2& corner : square)
      best = std::min(best, point_segment_distance2(corner, polygon[k], polygon[(k + 1) % n]));
  }
  return best;
}

}  // namespace

double detail::obstacle_distance2(const CollisionMap& map, const std::vector<Vec2>& polygon, double min_x,
                                  double max_x, double min_y, double max_y, double best) {
  const OccupancyGrid& grid = map.grid();
  auto cell_index = [](double value, int cells) {
    return static_cast<int>(std::clamp(std::floor(value), 0.0, static_cast<double>(cells - 1)));
  };
  const int x0 = cell_index(min_x - best, grid.width()), x1 = cell_index(max_x + best, grid.width());
  const int y0 = cell_index(min_y - best, grid.height()), y1 = cell_index(max_y + best, grid.height());
  double best2 = best * best;
  for (int y = y0; y <= y1; ++y) {
    const double dy = std::max({0.0, min_y - (y + 1.0), y - max_y});
    if (dy * dy >= best2 || !map.obstacle_in_row(y, x0, x1)) continue;
    for (int x = x0; x <= x1; ++x) {
      if (!map.obstacle(x, y)) continue;
      const double dx = std::max({0.0, min_x - (x + 1.0), x - max_x});
      if (dx * dx + dy * dy >= best2) continue;
      best2 = std::min(best2, polygon_cell_distance2(polygon, x, y, min_x, max_x, min_y, max_y));
      if (best2 <= 0.0) return 0.0;
    }
  }
  return best2;
}

double obstacle_clearance(const CollisionMap& map, const std::vector<Vec2>& outline, double limit) {
  detail::require_above("limit", limit, 0.0, kMaxClearanceLimit, "m");
  if (outline.empty()) throw InvalidArgument("outline: must have a vertex (a point robot has one)");
  const OccupancyGrid& grid = map.grid();
  std::vector<Vec2> polygon;
  polygon.reserve(outline.size());
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const Vec2& v : outline) {
    detail::require_coordinate("outline.x", v.x);
    detail::require_coordinate("outline.y", v.y);
    const GridPoint g = grid.to_grid(v.x, v.y);
    polygon.push_back({g.x, g.y});
    min_x = std::min(min_x, g.x), max_x = std::max(max_x, g.x);
    min_y = std::min(min_y, g.y), max_y = std::max(max_y, g.y);
  }
  const double resolution = grid.resolution();
  const double best2 =
      detail::obstacle_distance2(map, polygon, min_x, max_x, min_y, max_y, limit / resolution);
  return std::min(limit, std::sqrt(best2) * resolution);
}

}  // namespace tentacles
