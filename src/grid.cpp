#include "tentacles/grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "check.hpp"

namespace tentacles {

OccupancyGrid::OccupancyGrid(const GridInfo& info, std::int8_t fill) : info_(info) {
  if (info.width < 1) detail::fail("width", info.width, ">= 1 cell");
  if (info.height < 1) detail::fail("height", info.height, ">= 1 cell");
  detail::require_in("resolution", info.resolution, kMinResolution, kMaxResolution, "m/cell");
  detail::require_coordinate("origin.x", info.origin.x);
  detail::require_coordinate("origin.y", info.origin.y);
  detail::require_finite("origin.theta", info.origin.theta);
  const double cells = static_cast<double>(info.width) * info.height;
  detail::require_at_most("cells", cells, kMaxCells,
                          std::to_string(info.width) + " x " + std::to_string(info.height) + " cells");
  cos_ = std::cos(info.origin.theta);
  sin_ = std::sin(info.origin.theta);
  // Every point of the map in range, so that every position on it is one.
  for (const GridPoint corner :
       {GridPoint{0.0, 0.0}, GridPoint{double(info.width), 0.0}, GridPoint{0.0, double(info.height)},
        GridPoint{double(info.width), double(info.height)}}) {
    double x, y;
    to_world(corner, x, y);
    if (!(std::max(std::abs(x), std::abs(y)) <= kMaxCoordinate))
      detail::fail(
          "map corner", std::max(std::abs(x), std::abs(y)),
          "at most " + detail::format_number(kMaxCoordinate) + " m from the world origin in x and y");
  }
  data_.assign(static_cast<std::size_t>(cells), fill);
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
