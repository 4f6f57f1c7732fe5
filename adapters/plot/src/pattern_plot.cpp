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

// The curves of a picture, sampled for drawing, and the box that holds them and the start.
struct PatternLines {
  std::vector<std::vector<Point>> primary, comparison;
  Bounds bounds;
};

PatternLines lines_of(const PatternPicture& picture) {
  PatternLines lines;
  lines.bounds.include(0.0, 0.0);
  for (const auto& tentacle : picture.pattern)
    lines.primary.push_back(polyline_of(tentacle, picture.spacing));
  for (const auto& tentacle : picture.comparison)
    lines.comparison.push_back(polyline_of(tentacle, picture.spacing));
  for (const auto* set : {&lines.primary, &lines.comparison})
    for (const auto& line : *set)
      for (const auto& p : line) lines.bounds.include(p.x, p.y);
  return lines;
}

void draw_pattern_lines(Panel& panel, const PatternPicture& picture, const PatternLines& lines) {
  const LineStyle comparison_style{colors::orange, 1.1, true};
  const LineStyle primary_style{colors::blue, 1.0, false};
  const LineStyle highlight_style{colors::red, 3.0, false};
  for (const auto& line : lines.comparison) panel.polyline(line, comparison_style);
  for (const auto& line : lines.primary) panel.polyline(line, primary_style);
  if (picture.highlighted_index) {
    for (std::size_t i = 0; i < picture.pattern.size(); ++i)
      if (picture.pattern[i].index() == *picture.highlighted_index)
        panel.polyline(lines.primary[i], highlight_style);
  }
  panel.marker({0.0, 0.0}, Marker::circle, 10.0, colors::black);
  panel.arrow({0.0, 0.0}, 0.0, 50.0, LineStyle{colors::black, 2.5, false});

  std::vector<LegendEntry> legend;
  const auto label = [](const std::string& given, const std::vector<Tentacle>& pattern) {
    return given.empty() ? method_label(pattern) + " tentacles" : given;
  };
  legend.push_back({label(picture.pattern_label, picture.pattern), primary_style});
  if (!lines.comparison.empty())
    legend.push_back({label(picture.comparison_label, picture.comparison), comparison_style});
  if (picture.highlighted_index)
    legend.push_back({"previous tentacle " + std::to_string(*picture.highlighted_index), highlight_style});
  legend.push_back({"start, heading +x", LineStyle{colors::black, 1.0, false}, true, Marker::circle});
  panel.legend(legend);
}

// A colour from blue (0) through purple to red (1).
Color ramp(double t) {
  return Color{0.12 + 0.73 * t, 0.35 - 0.23 * t, 0.80 - 0.70 * t};
}

}  // namespace

std::string draw_pattern(const PatternPicture& picture, ImageFormat format) {
  const PatternLines lines = lines_of(picture);
  Figure figure(1100, 930);
  if (picture.crisp) figure.crisp_edges();
  figure.title(picture.title);
  Axes axes;
  axes.title = picture.subtitle;
  Panel panel = figure.add_panel(0.0, 34.0, 1100.0, 896.0, lines.bounds.padded(0.04), axes);
  draw_pattern_lines(panel, picture, lines);
  return figure.encode(format);
}

std::string draw_pattern_panels(const std::string& title, const std::vector<PatternPicture>& panels,
                                int columns, ImageFormat format) {
  columns = std::max(1, columns);
  const int rows = std::max(1, (static_cast<int>(panels.size()) + columns - 1) / columns);
  const double panel_width = 620.0, panel_height = 560.0, top = 34.0;
  Figure figure(static_cast<int>(panel_width * columns), static_cast<int>(top + panel_height * rows));
  figure.crisp_edges();
  figure.title(title);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const PatternLines lines = lines_of(panels[i]);
    Axes axes;
    axes.title = panels[i].subtitle;
    const double left = panel_width * static_cast<double>(i % columns);
    const double y = top + panel_height * static_cast<double>(i / columns);
    Panel panel = figure.add_panel(left, y, panel_width, panel_height, lines.bounds.padded(0.04), axes);
    draw_pattern_lines(panel, panels[i], lines);
  }
  return figure.encode(format);
}

std::string draw_yaw_rates(const YawRatePicture& picture, ImageFormat format) {
  Bounds data;
  for (const auto& curve : picture.curves)
    for (std::size_t j = 0; j < curve.yaw_rates.size(); ++j)
      data.include(static_cast<double>(j), curve.yaw_rates[j]);
  // Padded on each axis by its own span: padded() pads both by the larger, here the 80 tentacles.
  if (data.empty()) data = {0.0, 1.0, -1.0, 1.0};
  const double pad_x = 0.02 * std::max(1.0, data.max_x - data.min_x);
  const double pad_y = 0.06 * std::max(1e-6, data.max_y - data.min_y);
  const Bounds bounds{data.min_x - pad_x, data.max_x + pad_x, data.min_y - pad_y, data.max_y + pad_y};
  Figure figure(1100, 760);
  figure.title(picture.title);
  Axes axes;
  axes.title = picture.subtitle;
  axes.x_label = "tentacle index j";
  axes.y_label = "steady yaw rate ω_j [rad/s] (> 0: counter-clockwise)";
  axes.equal = false;
  Panel panel = figure.add_panel(0.0, 34.0, 1100.0, 726.0, bounds, axes);
  std::vector<LegendEntry> legend;
  const std::size_t n = picture.curves.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& curve = picture.curves[i];
    std::vector<Point> points;
    for (std::size_t j = 0; j < curve.yaw_rates.size(); ++j)
      points.push_back({static_cast<double>(j), curve.yaw_rates[j]});
    const LineStyle style{ramp(n > 1 ? static_cast<double>(i) / static_cast<double>(n - 1) : 0.0), 1.6,
                          false};
    panel.polyline(points, style);
    if (!curve.label.empty()) legend.push_back({curve.label, style});
  }
  panel.legend(legend);
  return figure.encode(format);
}

}  // namespace tentacles::plot
