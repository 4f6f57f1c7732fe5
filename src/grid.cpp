#include "tentacles/grid.hpp"

#include <cmath>

#include "check.hpp"

namespace tentacles {

OccupancyGrid::OccupancyGrid(const GridInfo& info, std::int8_t fill) : info_(info) {
  if (info.width < 1) detail::fail("width", info.width, ">= 1 cell");
  if (info.height < 1) detail::fail("height", info.height, ">= 1 cell");
  detail::require_positive("resolution", info.resolution);
  detail::require_finite("origin.x", info.origin.x);
  detail::require_finite("origin.y", info.origin.y);
  detail::require_finite("origin.theta", info.origin.theta);
  constexpr double kMaxCells = 1e9;
  if (static_cast<double>(info.width) * info.height > kMaxCells)
    detail::fail("cells", static_cast<double>(info.width) * info.height, "at most 1e9");
  data_.assign(static_cast<std::size_t>(info.width) * info.height, fill);
  cos_ = std::cos(info.origin.theta);
  sin_ = std::sin(info.origin.theta);
}

GridPoint OccupancyGrid::to_grid(double world_x, double world_y) const {
  const double dx = world_x - info_.origin.x, dy = world_y - info_.origin.y;
  return {(cos_ * dx + sin_ * dy) / info_.resolution, (-sin_ * dx + cos_ * dy) / info_.resolution};
}

void OccupancyGrid::to_world(const GridPoint& cell, double& world_x, double& world_y) const {
  const double gx = cell.x * info_.resolution, gy = cell.y * info_.resolution;
  world_x = info_.origin.x + cos_ * gx - sin_ * gy;
  world_y = info_.origin.y + sin_ * gx + cos_ * gy;
}

void OccupancyGrid::cell_centre(int x, int y, double& world_x, double& world_y) const {
  to_world({x + 0.5, y + 0.5}, world_x, world_y);
}

bool OccupancyGrid::contains(double world_x, double world_y) const {
  const GridPoint g = to_grid(world_x, world_y);
  return g.x >= 0.0 && g.y >= 0.0 && g.x < info_.width && g.y < info_.height;
}

}  // namespace tentacles
