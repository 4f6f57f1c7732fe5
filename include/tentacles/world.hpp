#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "tentacles/geometry.hpp"
#include "tentacles/grid.hpp"

namespace tentacles {

/// Everything the robot must stay clear of: the occupancy grid (whose bounds are the map's), the boundary
/// lines, and, when the map was made from shapes, the exact shapes too (for drawing and for exact checks in
/// tests).
struct World {
  OccupancyGrid grid;
  std::vector<Shape> obstacles;  // exact geometry behind the grid; empty for a map loaded from a file
  std::vector<Boundary> boundaries;
  bool unknown_is_free = false;  // unknown cells (-1) count as occupied unless this is set
};

/// Checks a shape: its centre within kMaxCoordinate (1e8 m) of the origin in x and y, its radius or sides in
/// [0, kMaxShapeSize] (1e9 m), a finite yaw. Throws InvalidArgument naming `name`.field.
void validate(const Shape& shape, std::string_view name);

/// Checks a world: a grid with a value per cell, every obstacle shape (see
/// validate(Shape)), and every boundary with at least two points in range, no two consecutive ones equal.
void validate(const World& world);

/// The occupancy rule, the one place it is written: a cell with this value counts as an obstacle in this
/// world (unknown, any negative value, unless unknown_is_free; else at or above kOccupiedValue, as
/// nav_msgs/OccupancyGrid's probabilities read). A map_server file's thresholds are applied as it is read.
inline constexpr std::int8_t kOccupiedValue = 50;
inline bool is_obstacle_value(const World& world, std::int8_t value) {
  return value < 0 ? !world.unknown_is_free : value >= kOccupiedValue;
}

/// True when cell (x, y), which must be on the grid, counts as an obstacle in this world.
bool is_obstacle(const World& world, int x, int y);

/// Marks occupied every cell whose square meets the shape: a conservative rasterisation, so a footprint that
/// the grid finds free is free of the shape too. A shape larger than the map, or reaching it from far off it,
/// marks the cells of the map that it meets. Validates the shape; visits at most the cells of its bounding
/// box that lie on the map.
void rasterize(OccupancyGrid& grid, const Shape& shape);

/// An empty world of `width` x `height` metres (each in (0, 1e8]) with its lower-left corner at the world
/// origin, at `resolution` m/cell (in [0.001, 10]); at most kMaxCells (1e9) cells.
World empty_world(double width, double height, double resolution);

/// Exact distance from a point to a shape's outline or interior: 0 inside [m].
double distance_to(const Shape& shape, Vec2 point);

/// The thesis's random obstacle maps (§5.1.2): circles of radius 5-10 m and rectangles with sides 5-10 m.
struct RandomMapParams {
  int obstacle_count = 10;    // in 0..1000
  double width = 100.0;       // [m], in (0, 1e8]; with height, at most 1e9 cells
  double height = 100.0;      // [m], in (0, 1e8]
  double resolution = 0.02;   // [m/cell], in [0.001, 10]; the thesis's 50 cells/m
  double min_size = 5.0;      // smallest circle radius and rectangle side [m], in (0, 1e9]
  double max_size = 10.0;     // largest circle radius and rectangle side [m], in [min_size, 1e9]
  double circle_share = 0.5;  // probability that an obstacle is a circle [-], in [0, 1]
  bool rotate_rectangles = false;
  double keep_clear = 3.0;  // no obstacle comes closer than this to a kept-free point [m], in [0, 1e8]
  std::uint64_t seed = 1;   // any
};

/// Throws InvalidArgument naming the field.
void validate(const RandomMapParams& params);

/// A seeded random world; the points in `keep_free` (start, destination) stay at least keep_clear from every
/// obstacle. The same seed and parameters give the same world on every machine.
World random_obstacle_world(const RandomMapParams& params, const std::vector<Vec2>& keep_free);

}  // namespace tentacles
