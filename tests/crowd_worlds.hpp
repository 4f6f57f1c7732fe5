#pragma once

// The worlds that the crowd's tests share: the corridor, and a brute-force test of a disc against the map.

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "random_worlds.hpp"
#include "tentacles/collision.hpp"

namespace tentacles::test {

// The corridor of scenarios/corridor.yaml: an L-shaped hallway 2 m wide.
inline std::shared_ptr<const CollisionMap> corridor() {
  return prepare(with_shapes(empty_world(12.0, 10.0, 0.02),
                             {Rectangle{{6, 0.5}, 12, 1, 0}, Rectangle{{4, 6.5}, 8, 7, 0},
                              Rectangle{{11, 5}, 2, 10, 0}, Rectangle{{9, 9.5}, 2, 1, 0}}));
}
inline const std::vector<Vec2> kCorridorRoute{{1.0, 2.0}, {9.0, 2.0}, {9.0, 7.0}};

// Whether a disc meets an obstacle cell's square of the map, or leaves the map, cell by cell.
inline bool disc_meets_map(const CollisionMap& map, Vec2 c, double r) {
  const OccupancyGrid& grid = map.grid();
  if (!grid.contains(c.x - r, c.y - r) || !grid.contains(c.x + r, c.y + r)) return true;
  const double res = grid.resolution();
  const GridPoint g = grid.to_grid(c.x, c.y);  // the cells within r + a cell of the centre
  const int reach = static_cast<int>(std::ceil(r / res)) + 1;
  for (int x = std::max(0, static_cast<int>(g.x) - reach);
       x < std::min(grid.width(), static_cast<int>(g.x) + reach + 1); ++x)
    for (int y = std::max(0, static_cast<int>(g.y) - reach);
         y < std::min(grid.height(), static_cast<int>(g.y) + reach + 1); ++y) {
      if (!map.obstacle(x, y)) continue;
      double cx, cy;
      grid.cell_centre(x, y, cx, cy);
      if (distance_to(Rectangle{{cx, cy}, res, res, 0.0}, c) <= r) return true;
    }
  return false;
}

}  // namespace tentacles::test
