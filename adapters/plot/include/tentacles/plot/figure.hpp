#pragma once

// A small plotting layer over cairo: panels with metric axes, polylines, markers and legends, encoded as PNG
// or SVG bytes. It knows nothing about tentacles, nor about files: the drawings of patterns and plans are
// built on it, and the caller writes the bytes (tentacles/io/output_files.hpp writes them whole).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tentacles::plot {

struct Color {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;
};

namespace colors {
inline constexpr Color black{0.0, 0.0, 0.0};
inline constexpr Color gray{0.55, 0.55, 0.55};
inline constexpr Color light_gray{0.88, 0.88, 0.88};
inline constexpr Color blue{0.12, 0.35, 0.80};
inline constexpr Color red{0.85, 0.12, 0.10};
inline constexpr Color green{0.10, 0.62, 0.20};
inline constexpr Color orange{0.95, 0.55, 0.05};
inline constexpr Color purple{0.55, 0.15, 0.70};
}  // namespace colors

struct LineStyle {
  Color color = colors::black;
  double width = 1.0;  // [px]
  bool dashed = false;
};

enum class Marker { circle, star, triangle, cross, square };

struct Point {
  double x = 0.0, y = 0.0;
};

/// A data rectangle; starts empty and grows with include().
struct Bounds {
  double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  void include(double x, double y);
  bool empty() const { return min_x > max_x || min_y > max_y; }
  /// Adds a margin of `fraction` of the larger side on every side, and makes a degenerate box 1 unit wide.
  Bounds padded(double fraction) const;
};

enum class ImageFormat { png, svg };
/// "png" or "svg"; throws std::invalid_argument naming the text otherwise.
ImageFormat parse_image_format(std::string_view name);

struct LegendEntry {
  std::string label;
  LineStyle line;
  bool has_marker = false;
  Marker marker = Marker::circle;
};

struct Canvas;

/// One set of axes inside a figure, mapping data units to pixels.
class Panel {
 public:
  void polyline(const std::vector<Point>& points, const LineStyle& style);
  void polygon(const std::vector<Point>& points, const Color& fill, const LineStyle* outline = nullptr);
  void circle(Point centre, double radius, const Color& fill);
  void marker(Point at, Marker shape, double size_px, const Color& color);
  /// An arrow of `length_px` from `at` along `heading` [rad], in data orientation.
  void arrow(Point at, double heading, double length_px, const LineStyle& style);
  void text(Point at, const std::string& label, double size_px, const Color& color);
  /// A grey-level raster (0 white .. 255 black), `width` x `height` cells of `cell_size` units, row 0 at the
  /// bottom, whose lower-left corner sits at (origin_x, origin_y), rotated by `rotation` [rad] about it.
  void raster(const std::vector<std::uint8_t>& darkness, int width, int height, double origin_x,
              double origin_y, double rotation, double cell_size);
  void legend(const std::vector<LegendEntry>& entries);
  const Bounds& bounds() const { return bounds_; }

 private:
  friend class Figure;
  Panel(std::shared_ptr<Canvas> canvas, double left, double top, double width, double height, Bounds bounds);
  std::pair<double, double> to_pixels(Point p) const;
  void clip() const;
  void unclip() const;

  std::shared_ptr<Canvas> canvas_;
  double left_, top_, width_, height_;  // plot area [px]
  Bounds bounds_;
  double scale_x_, scale_y_;  // [px per unit]
};

struct Axes {
  std::string title;
  std::string x_label = "x [m]";
  std::string y_label = "y [m]";
  bool equal = true;    // one unit is as long on both axes
  bool x_ticks = true;  // numbers along the x axis
};

/// A drawing of one or more panels, recorded and then written as PNG or SVG.
class Figure {
 public:
  Figure(int width_px, int height_px);
  /// A panel filling the pixel rectangle (left, top, width, height) of the figure, axes and labels included.
  Panel add_panel(double left, double top, double width, double height, const Bounds& data, const Axes& axes);
  /// Draws the shapes that follow without antialiasing (text keeps it): a PNG of many thin curves comes out
  /// about a fifth the size.
  void crisp_edges();
  /// A title across the top of the figure.
  void title(const std::string& text);
  /// The figure as a PNG or SVG file's bytes. Throws std::runtime_error with cairo's reason on failure.
  std::string encode(ImageFormat format) const;

 private:
  std::shared_ptr<Canvas> canvas_;
};

}  // namespace tentacles::plot
