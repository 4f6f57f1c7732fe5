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
  // The legend's names of the two patterns; empty: "<method> tentacles".
  std::string pattern_label;
  std::string comparison_label;
  bool crisp = false;  // curves without antialiasing (Figure::crisp_edges): a far smaller PNG
};

/// Draws the pattern in the ego frame, on equal metric axes, with the start marked.
/// The picture's PNG or SVG bytes.
std::string draw_pattern(const PatternPicture& picture, ImageFormat format);

/// Several patterns side by side, `columns` to a row, each panel titled with its picture's subtitle (its
/// title unused), the curves crisp: thesis Figs. 4.4-4.6, (a) to (e).
std::string draw_pattern_panels(const std::string& title, const std::vector<PatternPicture>& panels,
                                int columns, ImageFormat format);

/// The steady yaw rate ω_j = v_k / r_j against the tentacle index j, one curve per speed set (thesis Fig.
/// 4.1).
struct YawRateCurve {
  std::string label;              // "set 5 (2.859 m/s)"; empty: not in the legend
  std::vector<double> yaw_rates;  // [rad/s], at j = 0, 1, ...
};
struct YawRatePicture {
  std::string title;
  std::string subtitle;
  std::vector<YawRateCurve> curves;
};
std::string draw_yaw_rates(const YawRatePicture& picture, ImageFormat format);

}  // namespace tentacles::plot
