#pragma once

#include <cstdint>
#include <vector>

#include "tentacles/state.hpp"

namespace tentacles {

/// Where a grid lies in the world, with map_server's conventions: cell (0, 0) is the lower-left one, its
/// lower-left corner is at `origin`, and the grid's x axis points along origin.theta.
struct GridInfo {
  int width = 0;             // cells along the grid's x axis, >= 1; width x height at most 1e9 cells
  int height = 0;            // cells along the grid's y axis, >= 1
  double resolution = 0.02;  // cell side [m/cell], in [0.001, 10]; the thesis's 50 cells/m
  Pose origin;  // pose of the lower-left corner of cell (0, 0) in the world frame; every corner of the map
                // within 1e8 m of the world origin in x and y, a finite heading
};

/// A grid coordinate in cells, continuous: cell (i, j) spans [i, i+1) x [j, j+1).
struct GridPoint {
  double x = 0.0;
  double y = 0.0;
};

/// An occupancy grid with ROS's values: -1 unknown, 0 free, 100 occupied, and 1..99 in between. Row-major
/// with row 0 at the bottom (smallest grid y), as nav_msgs/OccupancyGrid stores it.
class OccupancyGrid {
 public:
  static constexpr std::int8_t kUnknown = -1;
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;

  OccupancyGrid() = default;
  /// Validates the info (the ranges beside its fields); every cell starts at `fill`.
  explicit OccupancyGrid(const GridInfo& info, std::int8_t fill = kFree);

  const GridInfo& info() const { return info_; }
  int width() const { return info_.width; }
  int height() const { return info_.height; }
  double resolution() const { return info_.resolution; }
  bool contains_cell(int x, int y) const { return x >= 0 && y >= 0 && x < info_.width && y < info_.height; }

  /// Cell (x, y), which must be on the grid (contains_cell); unchecked, for the inner loops.
  std::int8_t at(int x, int y) const { return data_[index(x, y)]; }
  void set(int x, int y, std::int8_t value) { data_[index(x, y)] = value; }
  const std::vector<std::int8_t>& data() const { return data_; }
  std::vector<std::int8_t>& data() { return data_; }

  /// World metres to continuous cell coordinates, and back.
  GridPoint to_grid(double world_x, double world_y) const;
  void to_world(const GridPoint& cell, double& world_x, double& world_y) const;
  /// The world position of a cell's centre.
  void cell_centre(int x, int y, double& world_x, double& world_y) const;
  /// True when the world point lies on the map.
  bool contains(double world_x, double world_y) const;

 private:
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * info_.width + x; }

  GridInfo info_;
  std::vector<std::int8_t> data_;
  double cos_ = 1.0, sin_ = 0.0;  // of origin.theta
};

}  // namespace tentacles
