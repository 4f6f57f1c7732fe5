#pragma once

#include <string>
#include <vector>

#include "tentacles/experiment.hpp"
#include "tentacles/plot/figure.hpp"

namespace tentacles::plot {

/// Thesis Fig. 6.2's four panels for one run: (a) the map with the tentacles, (b) the selected path (black)
/// and the true path (blue), (c) X(t) and (d) Y(t), planned against true.
struct SimulationPicture {
  std::string title;
  const World* world = nullptr;
  const Run* run = nullptr;
  MotionState start;
  Vec2 destination;
  double arrival_tolerance = 5.0;
};

std::string draw_simulation(const SimulationPicture& picture, ImageFormat format);

/// One box per (speed set, method): the median, the 95th percentile and the maximum of the biggest deviation,
/// on a logarithmic axis, modified and classic side by side.
struct DeviationBox {
  int speed_set = 0;
  Method method = Method::modified;
  Spread spread;
};
std::string draw_sweep(const std::string& title, const std::vector<DeviationBox>& boxes, ImageFormat format);

}  // namespace tentacles::plot
