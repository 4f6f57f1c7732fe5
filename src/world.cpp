#include "tentacles/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "check.hpp"
#include "grid_geometry.hpp"

namespace tentacles {

bool is_obstacle(const World& world, int x, int y) {
  const std::int8_t value = world.grid.at(x, y);
  if (value < 0) return !world.unknown_is_free;
  return value >= world.occupied_threshold;
}

namespace {

Vec2 grid_point(const OccupancyGrid& grid, Vec2 world) {
  const GridPoint g = grid.to_grid(world.x, world.y);
  return {g.x, g.y};
}

struct CellRange {
  int x0, x1, y0, y1;  // inclusive
};

CellRange clamp_range(const OccupancyGrid& grid, double min_x, double max_x, double min_y, double max_y) {
  return {std::max(0, static_cast<int>(std::floor(min_x))),
          std::min(grid.width() - 1, static_cast<int>(std::floor(max_x))),
          std::max(0, static_cast<int>(std::floor(min_y))),
          std::min(grid.height() - 1, static_cast<int>(std::floor(max_y)))};
}

}  // namespace

void rasterize(OccupancyGrid& grid, const Shape& shape) {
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
  detail::require_positive("map width", width);
  detail::require_positive("map height", height);
  detail::require_positive("resolution", resolution);
  GridInfo info;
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
  if (p.obstacle_count < 0) detail::fail("obstacles", p.obstacle_count, ">= 0");
  detail::require_positive("width", p.width);
  detail::require_positive("height", p.height);
  detail::require_positive("resolution", p.resolution);
  detail::require_positive("min_size", p.min_size);
  detail::require_positive("max_size", p.max_size);
  if (p.max_size < p.min_size) detail::fail("max_size", p.max_size, ">= min_size");
  if (!(p.circle_share >= 0.0 && p.circle_share <= 1.0))
    detail::fail("circle_share", p.circle_share, "in [0, 1]");
  detail::require_non_negative("keep_clear", p.keep_clear);
}

World random_obstacle_world(const RandomMapParams& p, const std::vector<Vec2>& keep_free) {
  validate(p);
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
