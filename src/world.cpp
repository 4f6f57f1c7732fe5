#include "tentacles/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "check.hpp"
#include "grid_geometry.hpp"

namespace tentacles {

bool is_obstacle(const World& world, int x, int y) {
  return is_obstacle_value(world, world.grid.at(x, y));
}

namespace {

Vec2 grid_point(const OccupancyGrid& grid, Vec2 world) {
  const GridPoint g = grid.to_grid(world.x, world.y);
  return {g.x, g.y};
}

struct CellRange {
  int x0, x1, y0, y1;  // inclusive
};

// The cells of the grid that a box in cell coordinates reaches, clamped to the grid in floating point before
// any conversion to int, so that a shape larger than the map, or far off it, covers what it covers. An empty
// range (x1 < x0 or y1 < y0) when the box misses the grid.
CellRange clamp_range(const OccupancyGrid& grid, double min_x, double max_x, double min_y, double max_y) {
  auto clamp = [](double value, int limit) {
    return static_cast<int>(std::clamp(std::floor(value), -1.0, double(limit)));
  };
  return {std::max(0, clamp(min_x, grid.width())), std::min(grid.width() - 1, clamp(max_x, grid.width())),
          std::max(0, clamp(min_y, grid.height())), std::min(grid.height() - 1, clamp(max_y, grid.height()))};
}

void validate_size(const std::string& field, double size) {
  detail::require_in(field, size, 0.0, kMaxShapeSize, "m");
}

void validate_position(const std::string& field, Vec2 point) {
  detail::require_coordinate(field + ".x", point.x);
  detail::require_coordinate(field + ".y", point.y);
}

// A map of width x height metres at this resolution: its sizes, and its cells, which must fit one grid.
void validate_map_size(std::string_view prefix, double width, double height, double resolution) {
  const std::string p(prefix);
  detail::require_above(p + "width", width, 0.0, kMaxCoordinate, "m");
  detail::require_above(p + "height", height, 0.0, kMaxCoordinate, "m");
  detail::require_in("resolution", resolution, kMinResolution, kMaxResolution, "m/cell");
  const double columns = std::ceil(width / resolution - 1e-9), rows = std::ceil(height / resolution - 1e-9);
  detail::require_at_most(p + "cells", columns * rows, kMaxCells,
                          detail::format_number(columns) + " x " + detail::format_number(rows) +
                              " cells of " + detail::format_number(resolution) + " m for " +
                              detail::format_number(width) + " x " + detail::format_number(height) + " m");
}

}  // namespace

void validate(const Shape& shape, std::string_view name) {
  const std::string prefix(name);
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    validate_position(prefix + ".centre", circle->centre);
    validate_size(prefix + ".radius", circle->radius);
    return;
  }
  const auto& rectangle = std::get<Rectangle>(shape);
  validate_position(prefix + ".centre", rectangle.centre);
  validate_size(prefix + ".length", rectangle.length);
  validate_size(prefix + ".width", rectangle.width);
  detail::require_finite(prefix + ".yaw", rectangle.yaw);
}

void validate(const World& world) {
  const OccupancyGrid& grid = world.grid;
  if (grid.data().size() !=
          static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height()) ||
      grid.data().empty())
    throw InvalidArgument("world.grid: must have at least one cell and a value for each (" +
                          std::to_string(grid.data().size()) + " values for " + std::to_string(grid.width()) +
                          " x " + std::to_string(grid.height()) + " cells)");
  for (std::size_t i = 0; i < world.obstacles.size(); ++i)
    validate(world.obstacles[i], "world.obstacles[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < world.boundaries.size(); ++i) {
    const std::string name = "world.boundaries[" + std::to_string(i) + "]";
    const auto& points = world.boundaries[i].points;
    if (points.size() < 2) detail::fail(name + " points", static_cast<double>(points.size()), "at least 2");
    for (std::size_t k = 0; k < points.size(); ++k) {
      validate_position(name + ".points[" + std::to_string(k) + "]", points[k]);
      // A segment of no length has no side to drive on.
      if (k > 0 && points[k].x == points[k - 1].x && points[k].y == points[k - 1].y)
        throw InvalidArgument(name + ".points[" + std::to_string(k) +
                              "]: must differ from the point before it");
    }
  }
}

void rasterize(OccupancyGrid& grid, const Shape& shape) {
  validate(shape, "shape");
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    const Vec2 c = grid_point(grid, circle->centre);
    const double r = circle->radius / grid.resolution();
    const CellRange range = clamp_range(grid, c.x - r, c.x + r, c.y - r, c.y + r);
    for (int y = range.y0; y <= range.y1; ++y)
      for (int x = range.x0; x <= range.x1; ++x)
        if (detail::cell_meets_disc(x, y, c, r)) grid.set(x, y, OccupancyGrid::kOccupied);
    return;
  }
  const auto& rectangle = std::get<Rectangle>(shape);
  std::vector<Vec2> polygon;
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const Vec2& corner : corners(rectangle)) {
    const Vec2 g = grid_point(grid, corner);
    polygon.push_back(g);
    min_x = std::min(min_x, g.x), max_x = std::max(max_x, g.x);
    min_y = std::min(min_y, g.y), max_y = std::max(max_y, g.y);
  }
  const CellRange range = clamp_range(grid, min_x, max_x, min_y, max_y);
  for (int y = range.y0; y <= range.y1; ++y)
    for (int x = range.x0; x <= range.x1; ++x)
      if (detail::cell_meets_polygon(x, y, polygon, min_x, max_x, min_y, max_y))
        grid.set(x, y, OccupancyGrid::kOccupied);
}

World empty_world(double width, double height, double resolution) {
  validate_map_size("map ", width, height, resolution);
  GridInfo info;
  // Below kMaxCells, so in range of int.
  info.width = static_cast<int>(std::ceil(width / resolution - 1e-9));
  info.height = static_cast<int>(std::ceil(height / resolution - 1e-9));
  info.resolution = resolution;
  World world;
  world.grid = OccupancyGrid(info, OccupancyGrid::kFree);
  return world;
}

double distance_to(const Shape& shape, Vec2 p) {
  if (const auto* circle = std::get_if<Circle>(&shape))
    return std::max(0.0, norm(p - circle->centre) - circle->radius);
  const auto& r = std::get<Rectangle>(shape);
  const double c = std::cos(r.yaw), s = std::sin(r.yaw);
  const Vec2 d = p - r.centre;
  const double local_x = c * d.x + s * d.y, local_y = -s * d.x + c * d.y;
  const double out_x = std::max(0.0, std::abs(local_x) - r.length / 2.0);
  const double out_y = std::max(0.0, std::abs(local_y) - r.width / 2.0);
  return std::hypot(out_x, out_y);
}

void validate(const RandomMapParams& p) {
  detail::require_count("obstacles", p.obstacle_count, 0, kMaxRandomObstacles);
  validate_map_size("", p.width, p.height, p.resolution);
  detail::require_above("min_size", p.min_size, 0.0, kMaxShapeSize, "m");
  detail::require_above("max_size", p.max_size, 0.0, kMaxShapeSize, "m");
  if (p.max_size < p.min_size) detail::fail("max_size", p.max_size, ">= min_size");
  detail::require_in("circle_share", p.circle_share, 0.0, 1.0);
  detail::require_in("keep_clear", p.keep_clear, 0.0, kMaxCoordinate, "m");
}

World random_obstacle_world(const RandomMapParams& p, const std::vector<Vec2>& keep_free) {
  validate(p);
  for (std::size_t i = 0; i < keep_free.size(); ++i)
    validate_position("keep_free[" + std::to_string(i) + "]", keep_free[i]);
  World world = empty_world(p.width, p.height, p.resolution);
  // std::mt19937_64 is specified bit for bit; the distributions are not, so draw uniforms by hand.
  std::mt19937_64 rng(p.seed);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  };
  constexpr int kAttemptsPerObstacle = 10000;
  for (int placed = 0; placed < p.obstacle_count; ++placed) {
    bool done = false;
    for (int attempt = 0; attempt < kAttemptsPerObstacle && !done; ++attempt) {
      const Vec2 centre{uniform(0.0, p.width), uniform(0.0, p.height)};
      Shape shape;
      if (uniform(0.0, 1.0) < p.circle_share) {
        shape = Circle{centre, uniform(p.min_size, p.max_size)};
      } else {
        const double yaw = p.rotate_rectangles ? uniform(0.0, std::numbers::pi) : 0.0;
        shape = Rectangle{centre, uniform(p.min_size, p.max_size), uniform(p.min_size, p.max_size), yaw};
      }
      const bool clear = std::all_of(keep_free.begin(), keep_free.end(),
                                     [&](Vec2 point) { return distance_to(shape, point) >= p.keep_clear; });
      if (!clear) continue;
      world.obstacles.push_back(shape);
      rasterize(world.grid, shape);
      done = true;
    }
    if (!done)
      throw InvalidArgument("obstacles = " + std::to_string(p.obstacle_count) + ": cannot place obstacle " +
                            std::to_string(placed + 1) + " clear of the start and destination");
  }
  return world;
}

}  // namespace tentacles
