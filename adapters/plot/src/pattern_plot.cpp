#include "tentacles/plot/pattern_plot.hpp"

#include <algorithm>

namespace tentacles::plot {

namespace {

std::vector<Point> polyline_of(const Tentacle& tentacle, double spacing) {
  // A drawing needs no more than a few hundred vertices per curve.
  const double step = std::max(spacing, tentacle.length() / 400.0);
  std::vector<Point> points;
  for (const auto& s : tentacle.sample(step)) points.push_back({s.state.pose.x, s.state.pose.y});
  return points;
}

std::string method_label(const std::vector<Tentacle>& pattern) {
  return pattern.empty() ? "" : std::string(to_string(pattern.front().method()));
}

}  // namespace

std::string draw_pattern(const PatternPicture& picture, ImageFormat format) {
  Bounds bounds;
  bounds.include(0.0, 0.0);
  std::vector<std::vector<Point>> primary, comparison;
  for (const auto& tentacle : picture.pattern) primary.push_back(polyline_of(tentacle, picture.spacing));
  for (const auto& tentacle : picture.comparison)
    comparison.push_back(polyline_of(tentacle, picture.spacing));
  for (const auto* set : {&primary, &comparison})
    for (const auto& line : *set)
      for (const auto& p : line) bounds.include(p.x, p.y);

  Figure figure(1100, 930);
  figure.title(picture.title);
  Axes axes;
  axes.title = picture.subtitle;
  Panel panel = figure.add_panel(0.0, 34.0, 1100.0, 896.0, bounds.padded(0.04), axes);

  const LineStyle comparison_style{colors::orange, 1.1, true};
  const LineStyle primary_style{colors::blue, 1.0, false};
  const LineStyle highlight_style{colors::red, 3.0, false};
  for (const auto& line : comparison) panel.polyline(line, comparison_style);
  for (const auto& line : primary) panel.polyline(line, primary_style);
  if (picture.highlighted_index) {
    for (std::size_t i = 0; i < picture.pattern.size(); ++i)
      if (picture.pattern[i].index() == *picture.highlighted_index)
        panel.polyline(primary[i], highlight_style);
  }
  panel.marker({0.0, 0.0}, Marker::circle, 10.0, colors::black);
  panel.arrow({0.0, 0.0}, 0.0, 50.0, LineStyle{colors::black, 2.5, false});

  std::vector<LegendEntry> legend;
  legend.push_back({method_label(picture.pattern) + " tentacles", primary_style});
  if (!comparison.empty())
    legend.push_back({method_label(picture.comparison) + " tentacles", comparison_style});
  if (picture.highlighted_index)
    legend.push_back({"previous tentacle " + std::to_string(*picture.highlighted_index), highlight_style});
  legend.push_back({"start, heading +x", LineStyle{colors::black, 1.0, false}, true, Marker::circle});
  panel.legend(legend);
  return figure.encode(format);
}

}  // namespace tentacles::plot
