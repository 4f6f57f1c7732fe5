#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tentacles/plot/figure.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles::plot {

/// What a picture of one pattern shows (thesis Figs. 4.4-4.6).
struct PatternPicture {
  std::string title;
  std::string subtitle;
  std::vector<Tentacle> pattern;         // drawn solid
  std::vector<Tentacle> comparison;      // drawn dashed underneath, when not empty (the classic pattern)
  std::optional<int> highlighted_index;  // the previous tentacle, drawn thick
  double spacing = 0.02;                 // sampling of the drawn curves [m]
};

/// Draws the pattern in the ego frame, on equal metric axes, with the start marked.
/// The picture's PNG or SVG bytes.
std::string draw_pattern(const PatternPicture& picture, ImageFormat format);

}  // namespace tentacles::plot
