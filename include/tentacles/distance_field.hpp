#pragma once

#include <cstdint>
#include <vector>

namespace tentacles {

class LiveObstacleLayer;

/// For every cell, the Euclidean distance from its centre to the nearest obstacle cell's centre, in
/// sixteenths of a cell, rounded down (so it is a lower bound), saturating at kFar (4095.94 cells, still a
/// lower bound). Exact (Felzenszwalb & Huttenlocher's lower envelope of parabolas), linear in the number of
/// cells, 2 bytes a cell.
class DistanceField {
 public:
  static constexpr std::uint16_t kFar = 65535;
  static constexpr int kSubdivisions = 16;  // per cell

  DistanceField() = default;
  /// `obstacle` is row-major, width x height (each >= 1), non-zero for obstacle cells; throws InvalidArgument
  /// when its size is not width x height.
  DistanceField(const std::vector<std::uint8_t>& obstacle, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  /// In sixteenths of a cell.
  std::uint16_t at(int x, int y) const { return cells_[static_cast<std::size_t>(y) * width_ + x]; }
  /// In cells: a lower bound on the distance from the cell's centre to the nearest obstacle cell's centre.
  double cells(int x, int y) const { return at(x, y) * (1.0 / kSubdivisions); }

 private:
  // Issue 14 point 1: the live layer updates its field in the windows that changed (live_layer.hpp).
  friend class LiveObstacleLayer;

  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint16_t> cells_;
};

}  // namespace tentacles
