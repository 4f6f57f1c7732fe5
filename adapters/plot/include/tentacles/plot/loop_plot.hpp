#pragma once

#include <string>
#include <vector>

#include "tentacles/plot/figure.hpp"
#include "tentacles/replanning.hpp"
#include "tentacles/world.hpp"

namespace tentacles::plot {

/// One run of a loop mode (replanning.hpp), as draw_simulation draws an open-loop one: (a) the map with every
/// chain planned, (b) the chains (black) and the true path (blue) with each re-plan marked where the robot
/// was (orange triangle: deviation; purple square: chain end; small grey dot: a receding planning step), (c)
/// X(t) and (d) Y(t) of the true path, the re-plans marked at their times.
struct LoopPicture {
  std::string title;
  const World* world = nullptr;
  const LoopRun* run = nullptr;
  MotionState start;
  Vec2 destination;
  double arrival_tolerance = 5.0;
};

std::string draw_loop_run(const LoopPicture& picture, ImageFormat format);

/// A sweep in a loop mode, per speed set and method: re-plans for deviation per 100 m driven (left), and the
/// shares of runs that arrived and whose footprint collided (right); modified and classic side by side.
struct ReplanBar {
  int speed_set = 0;
  Method method = Method::modified;
  double replans_per_100m = 0.0;  // for deviation (receding: every planning step)
  double arrived = 0.0;           // share in [0, 1]
  double collided = 0.0;          // share in [0, 1]
};
std::string draw_replanning_sweep(const std::string& title, const std::string& replans_label,
                                  const std::vector<ReplanBar>& bars, ImageFormat format);

}  // namespace tentacles::plot
