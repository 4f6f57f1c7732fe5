#include "tentacles/distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tentacles/error.hpp"

namespace tentacles {

DistanceField::DistanceField(const std::vector<std::uint8_t>& obstacle, int width, int height)
    : width_(width), height_(height) {
  if (width < 1 || height < 1 ||
      obstacle.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw InvalidArgument("distance field: " + std::to_string(obstacle.size()) + " cells given for " +
                          std::to_string(width) + " x " + std::to_string(height) +
                          ": must be width x height >= 1");
  cells_.resize(obstacle.size());
  // Pass 1, per column: the distance to the nearest obstacle in the same column, in whole cells (kFar for
  // none). Swept a row at a time (all columns together) so that memory is read in order.
  const std::uint16_t far = kFar;
  std::vector<std::uint32_t> run(width, far);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* obstacle_row = &obstacle[static_cast<std::size_t>(y) * width];
    std::uint16_t* row = &cells_[static_cast<std::size_t>(y) * width];
    for (int x = 0; x < width; ++x) {
      run[x] = obstacle_row[x] ? 0u : std::min<std::uint32_t>(run[x] + 1u, far);
      row[x] = static_cast<std::uint16_t>(run[x]);
    }
  }
  std::fill(run.begin(), run.end(), far);
  for (int y = height - 1; y >= 0; --y) {
    const std::uint8_t* obstacle_row = &obstacle[static_cast<std::size_t>(y) * width];
    std::uint16_t* row = &cells_[static_cast<std::size_t>(y) * width];
    for (int x = 0; x < width; ++x) {
      run[x] = obstacle_row[x] ? 0u : std::min<std::uint32_t>(run[x] + 1u, far);
      row[x] = static_cast<std::uint16_t>(std::min<std::uint32_t>(row[x], run[x]));
    }
  }
  // Pass 2, per row: the lower envelope of the parabolas (x - q)^2 + g(q)^2.
  std::vector<double> f(width), z(width + 1);
  std::vector<int> v(width);
  for (int y = 0; y < height; ++y) {
    std::uint16_t* row = &cells_[static_cast<std::size_t>(y) * width];
    for (int q = 0; q < width; ++q) {
      const double g = row[q] >= far ? 1e12 : static_cast<double>(row[q]);
      f[q] = g >= 1e12 ? 1e24 : g * g;
    }
    int k = 0;
    v[0] = 0;
    z[0] = -std::numeric_limits<double>::infinity();
    z[1] = std::numeric_limits<double>::infinity();
    auto intersection = [&](int q, int p) {
      return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
    };
    for (int q = 1; q < width; ++q) {
      // z[0] is -infinity, so this stops at k = 0 at the latest. Unreachable cells are 1e24, never infinite,
      // so the arithmetic stays finite.
      double s = intersection(q, v[k]);
      while (s <= z[k]) s = intersection(q, v[--k]);
      ++k;
      v[k] = q;
      z[k] = s;
      z[k + 1] = std::numeric_limits<double>::infinity();
    }
    k = 0;
    for (int q = 0; q < width; ++q) {
      while (z[k + 1] < q) ++k;
      const double dx = q - v[k];
      const double squared = dx * dx + f[v[k]];
      // sqrt is correctly rounded and exact on perfect squares, so this never rounds up past a level.
      const double sixteenths = std::floor(kSubdivisions * std::sqrt(squared));
      row[q] = sixteenths >= far ? far : static_cast<std::uint16_t>(sixteenths);
    }
  }
}

}  // namespace tentacles
