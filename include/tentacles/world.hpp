#pragma once

#include <cstdint>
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
  int occupied_threshold = 50;   // a cell with a value at or above this is an obstacle [0..100]
};

/// True when the cell counts as an obstacle in this world.
bool is_obstacle(const World& world, int x, int y);

/// Marks occupied every cell whose square meets the shape: a conservative rasterisation, so a footprint that
/// the grid finds free is free of the shape too.
void rasterize(OccupancyGrid& grid, const Shape& shape);

/// An empty world of `width` x `height` metres with its lower-left corner at the world origin.
World empty_world(double width, double height, double resolution);

/// Exact distance from a point to a shape's outline or interior: 0 inside [m].
double distance_to(const Shape& shape, Vec2 point);

/// The thesis's random obstacle maps (§5.1.2): circles of radius 5-10 m and rectangles with sides 5-10 m.
struct RandomMapParams {
  int obstacle_count = 10;
  double width = 100.0;       // [m]
  double height = 100.0;      // [m]
  double resolution = 0.02;   // [m/cell]; the thesis's 50 cells/m
  double min_size = 5.0;      // smallest circle radius and rectangle side [m]
  double max_size = 10.0;     // largest circle radius and rectangle side [m]
  double circle_share = 0.5;  // probability that an obstacle is a circle [-]
  bool rotate_rectangles = false;
  double keep_clear = 3.0;  // no obstacle comes closer than this to a kept-free point [m]
  std::uint64_t seed = 1;
};

/// Throws InvalidArgument naming the field.
void validate(const RandomMapParams& params);

/// A seeded random world; the points in `keep_free` (start, destination) stay at least keep_clear from every
/// obstacle. The same seed and parameters give the same world on every machine.
World random_obstacle_world(const RandomMapParams& params, const std::vector<Vec2>& keep_free);

}  // namespace tentacles
