#include "tentacles/plot/figure.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace tentacles::plot {

struct Canvas {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  int width = 0;
  int height = 0;
  ~Canvas() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
  }
};

namespace {

constexpr const char* kFont = "DejaVu Sans";

void set_color(cairo_t* cr, const Color& c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

void apply_line(cairo_t* cr, const LineStyle& style) {
  set_color(cr, style.color);
  cairo_set_line_width(cr, style.width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  if (style.dashed) {
    const double dashes[] = {6.0, 4.0};
    cairo_set_dash(cr, dashes, 2, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

void font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

// Draws `text` with its anchor at (x, y): ax, ay in [0, 1] pick the anchor inside the text's box.
void anchored_text(cairo_t* cr, const std::string& text, double x, double y, double ax, double ay) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_move_to(cr, x - e.x_bearing - ax * e.width, y - e.y_bearing - ay * e.height);
  cairo_show_text(cr, text.c_str());
}

double nice_step(double span, int target_ticks) {
  const double raw = span / std::max(1, target_ticks);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * magnitude >= raw) return m * magnitude;
  return 10.0 * magnitude;
}

// The multiples of `step` in [lo, hi] (a hair beyond hi, for round-off). None when they would be more than a
// picture can show: a step too small for the box, or a box so far from 0 (a map whose origin lies at 1e20 m)
// that adding the step no longer changes a coordinate.
std::vector<double> ticks(double lo, double hi, double step) {
  std::vector<double> values;
  if (!(step > 0.0) || !std::isfinite(lo) || !std::isfinite(hi)) return values;
  const double first = std::ceil(lo / step);
  const double count = std::floor(hi / step + 1e-9) - first + 1.0;
  constexpr double kMaxTicks = 100.0;
  if (!(count >= 1.0 && count <= kMaxTicks) || first + 1.0 == first) return values;
  for (int i = 0; i < static_cast<int>(count); ++i) values.push_back((first + i) * step);
  return values;
}

std::string tick_label(double value, double step) {
  char buffer[32];
  int decimals = 0;
  while (decimals < 6) {
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * scaled) break;
    ++decimals;
  }
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, std::abs(value) < step * 1e-6 ? 0.0 : value);
  return buffer;
}

void marker_path(cairo_t* cr, double x, double y, Marker shape, double size) {
  const double r = 0.5 * size;
  switch (shape) {
    case Marker::circle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0.0, 2.0 * std::numbers::pi);
      break;
    case Marker::square:
      cairo_rectangle(cr, x - r, y - r, size, size);
      break;
    case Marker::triangle:
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x + 0.87 * r, y + 0.5 * r);
      cairo_line_to(cr, x - 0.87 * r, y + 0.5 * r);
      cairo_close_path(cr);
      break;
    case Marker::cross:
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      break;
    case Marker::star:
      for (int i = 0; i < 10; ++i) {
        const double angle = -std::numbers::pi / 2.0 + i * std::numbers::pi / 5.0;
        const double radius = i % 2 == 0 ? r : 0.42 * r;
        const double px = x + radius * std::cos(angle);
        const double py = y + radius * std::sin(angle);
        if (i == 0)
          cairo_move_to(cr, px, py);
        else
          cairo_line_to(cr, px, py);
      }
      cairo_close_path(cr);
      break;
  }
}

}  // namespace

void Bounds::include(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  min_x = std::min(min_x, x);
  max_x = std::max(max_x, x);
  min_y = std::min(min_y, y);
  max_y = std::max(max_y, y);
}

Bounds Bounds::padded(double fraction) const {
  Bounds b = *this;
  if (b.empty()) b = {0.0, 1.0, 0.0, 1.0};
  if (b.max_x - b.min_x < 1e-9) b.min_x -= 0.5, b.max_x += 0.5;
  if (b.max_y - b.min_y < 1e-9) b.min_y -= 0.5, b.max_y += 0.5;
  const double margin = fraction * std::max(b.max_x - b.min_x, b.max_y - b.min_y);
  return {b.min_x - margin, b.max_x + margin, b.min_y - margin, b.max_y + margin};
}

ImageFormat parse_image_format(std::string_view name) {
  if (name == "png") return ImageFormat::png;
  if (name == "svg") return ImageFormat::svg;
  throw std::invalid_argument("format = \"" + std::string(name) + "\": must be png or svg");
}

Figure::Figure(int width_px, int height_px) : canvas_(std::make_shared<Canvas>()) {
  canvas_->width = width_px;
  canvas_->height = height_px;
  cairo_rectangle_t extents{0.0, 0.0, static_cast<double>(width_px), static_cast<double>(height_px)};
  canvas_->surface = cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, &extents);
  canvas_->cr = cairo_create(canvas_->surface);
  cairo_t* cr = canvas_->cr;
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
}

void Figure::crisp_edges() {
  cairo_set_antialias(canvas_->cr, CAIRO_ANTIALIAS_NONE);
}

void Figure::title(const std::string& text) {
  cairo_t* cr = canvas_->cr;
  font(cr, 17.0, true);
  set_color(cr, colors::black);
  anchored_text(cr, text, canvas_->width / 2.0, 12.0, 0.5, 0.0);
}

Panel Figure::add_panel(double left, double top, double width, double height, const Bounds& data,
                        const Axes& axes) {
  cairo_t* cr = canvas_->cr;
  cairo_set_dash(cr, nullptr, 0, 0.0);
  // Room for the title above, tick labels and axis labels to the left and below.
  const double title_room = axes.title.empty() ? 8.0 : 30.0;
  const double plot_left = left + 64.0;
  const double plot_top = top + title_room;
  double plot_width = width - 64.0 - 14.0;
  double plot_height = height - title_room - 48.0;

  Bounds b = data;
  if (b.empty()) b = {0.0, 1.0, 0.0, 1.0};
  if (axes.equal) {
    // Grow the data box, not the pixel box, so that one metre is as long on both axes.
    const double span_x = b.max_x - b.min_x, span_y = b.max_y - b.min_y;
    const double scale = std::min(plot_width / span_x, plot_height / span_y);
    const double grow_x = (plot_width / scale - span_x) / 2.0;
    const double grow_y = (plot_height / scale - span_y) / 2.0;
    b = {b.min_x - grow_x, b.max_x + grow_x, b.min_y - grow_y, b.max_y + grow_y};
  }
  Panel panel(canvas_, plot_left, plot_top, plot_width, plot_height, b);

  // Grid and ticks.
  const double step_x = nice_step(b.max_x - b.min_x, std::max(3, static_cast<int>(plot_width / 90.0)));
  const double step_y = nice_step(b.max_y - b.min_y, std::max(3, static_cast<int>(plot_height / 70.0)));
  font(cr, 11.0);
  cairo_set_line_width(cr, 1.0);
  for (double x : ticks(b.min_x, b.max_x, step_x)) {
    const auto [px, unused] = panel.to_pixels({x, b.min_y});
    set_color(cr, colors::light_gray);
    cairo_move_to(cr, px, plot_top);
    cairo_line_to(cr, px, plot_top + plot_height);
    cairo_stroke(cr);
    set_color(cr, colors::black);
    if (axes.x_ticks) anchored_text(cr, tick_label(x, step_x), px, plot_top + plot_height + 5.0, 0.5, 0.0);
  }
  for (double y : ticks(b.min_y, b.max_y, step_y)) {
    const auto [unused, py] = panel.to_pixels({b.min_x, y});
    set_color(cr, colors::light_gray);
    cairo_move_to(cr, plot_left, py);
    cairo_line_to(cr, plot_left + plot_width, py);
    cairo_stroke(cr);
    set_color(cr, colors::black);
    anchored_text(cr, tick_label(y, step_y), plot_left - 6.0, py, 1.0, 0.5);
  }
  set_color(cr, colors::black);
  cairo_rectangle(cr, plot_left, plot_top, plot_width, plot_height);
  cairo_stroke(cr);

  font(cr, 13.0);
  anchored_text(cr, axes.x_label, plot_left + plot_width / 2.0, plot_top + plot_height + 24.0, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, left + 12.0, plot_top + plot_height / 2.0);
  cairo_rotate(cr, -std::numbers::pi / 2.0);
  anchored_text(cr, axes.y_label, 0.0, 0.0, 0.5, 0.5);
  cairo_restore(cr);
  if (!axes.title.empty()) {
    font(cr, 13.0);
    anchored_text(cr, axes.title, plot_left + plot_width / 2.0, top + 6.0, 0.5, 0.0);
  }
  return panel;
}

namespace {

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

std::string Figure::encode(ImageFormat format) const {
  std::string bytes;
  cairo_surface_t* target =
      format == ImageFormat::png
          ? cairo_image_surface_create(CAIRO_FORMAT_ARGB32, canvas_->width, canvas_->height)
          : cairo_svg_surface_create_for_stream(append_to_string, &bytes, canvas_->width, canvas_->height);
  cairo_t* cr = cairo_create(target);
  cairo_set_source_surface(cr, canvas_->surface, 0.0, 0.0);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (format == ImageFormat::png) {
    status = cairo_surface_write_to_png_stream(target, append_to_string, &bytes);
  } else {
    cairo_surface_finish(target);
    status = cairo_surface_status(target);
  }
  cairo_surface_destroy(target);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cannot draw the image: ") + cairo_status_to_string(status));
  return bytes;
}

Panel::Panel(std::shared_ptr<Canvas> canvas, double left, double top, double width, double height,
             Bounds bounds)
    : canvas_(std::move(canvas)), left_(left), top_(top), width_(width), height_(height), bounds_(bounds) {
  scale_x_ = width_ / (bounds_.max_x - bounds_.min_x);
  scale_y_ = height_ / (bounds_.max_y - bounds_.min_y);
}

std::pair<double, double> Panel::to_pixels(Point p) const {
  return {left_ + (p.x - bounds_.min_x) * scale_x_, top_ + height_ - (p.y - bounds_.min_y) * scale_y_};
}

void Panel::clip() const {
  cairo_t* cr = canvas_->cr;
  cairo_save(cr);
  cairo_rectangle(cr, left_, top_, width_, height_);
  cairo_clip(cr);
}

void Panel::unclip() const {
  cairo_restore(canvas_->cr);
}

void Panel::polyline(const std::vector<Point>& points, const LineStyle& style) {
  if (points.size() < 2) return;
  cairo_t* cr = canvas_->cr;
  clip();
  apply_line(cr, style);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [x, y] = to_pixels(points[i]);
    if (i == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
  cairo_stroke(cr);
  unclip();
}

void Panel::polygon(const std::vector<Point>& points, const Color& fill, const LineStyle* outline) {
  if (points.size() < 3) return;
  cairo_t* cr = canvas_->cr;
  clip();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [x, y] = to_pixels(points[i]);
    if (i == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
  cairo_close_path(cr);
  set_color(cr, fill);
  if (outline) {
    cairo_fill_preserve(cr);
    apply_line(cr, *outline);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
  unclip();
}

void Panel::circle(Point centre, double radius, const Color& fill) {
  cairo_t* cr = canvas_->cr;
  clip();
  const auto [x, y] = to_pixels(centre);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, radius * scale_x_, radius * scale_y_);
  cairo_new_sub_path(cr);
  cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * std::numbers::pi);
  cairo_restore(cr);
  set_color(cr, fill);
  cairo_fill(cr);
  unclip();
}

void Panel::marker(Point at, Marker shape, double size_px, const Color& color) {
  cairo_t* cr = canvas_->cr;
  const auto [x, y] = to_pixels(at);
  marker_path(cr, x, y, shape, size_px);
  set_color(cr, color);
  if (shape == Marker::cross) {
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
  } else {
    cairo_fill_preserve(cr);
    set_color(cr, colors::black);
    cairo_set_line_width(cr, 0.8);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_stroke(cr);
  }
}

void Panel::arrow(Point at, double heading, double length_px, const LineStyle& style) {
  cairo_t* cr = canvas_->cr;
  const auto [x, y] = to_pixels(at);
  // Pixel y grows downwards, so the heading's sine flips.
  const double dx = std::cos(heading) * length_px, dy = -std::sin(heading) * length_px;
  apply_line(cr, style);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + dx, y + dy);
  cairo_stroke(cr);
  const double head = std::min(10.0, 0.4 * length_px);
  const double angle = std::atan2(dy, dx);
  cairo_move_to(cr, x + dx, y + dy);
  cairo_line_to(cr, x + dx - head * std::cos(angle - 0.4), y + dy - head * std::sin(angle - 0.4));
  cairo_line_to(cr, x + dx - head * std::cos(angle + 0.4), y + dy - head * std::sin(angle + 0.4));
  cairo_close_path(cr);
  set_color(cr, style.color);
  cairo_fill(cr);
}

void Panel::text(Point at, const std::string& label, double size_px, const Color& color) {
  cairo_t* cr = canvas_->cr;
  const auto [x, y] = to_pixels(at);
  font(cr, size_px);
  set_color(cr, color);
  anchored_text(cr, label, x, y, 0.0, 1.0);
}

void Panel::raster(const std::vector<std::uint8_t>& darkness, int width, int height, double origin_x,
                   double origin_y, double rotation, double cell_size) {
  if (width <= 0 || height <= 0) return;
  cairo_surface_t* image = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  cairo_surface_flush(image);
  unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  for (int y = 0; y < height; ++y) {
    // Image row 0 is the top; raster row 0 is the bottom.
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(height - 1 - y) * stride);
    for (int x = 0; x < width; ++x) {
      const std::uint32_t alpha = darkness[static_cast<std::size_t>(y) * width + x];
      row[x] = alpha << 24;  // premultiplied black at that opacity
    }
  }
  cairo_surface_mark_dirty(image);
  cairo_t* cr = canvas_->cr;
  clip();
  const auto [px, py] = to_pixels({origin_x, origin_y});
  cairo_translate(cr, px, py);
  cairo_scale(cr, scale_x_, -scale_y_);
  cairo_rotate(cr, rotation);
  cairo_scale(cr, cell_size, cell_size);
  // Flip back so that image row 0 (the top) lands at the raster's top.
  cairo_translate(cr, 0.0, height);
  cairo_scale(cr, 1.0, -1.0);
  cairo_set_source_surface(cr, image, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  unclip();
  cairo_surface_destroy(image);
}

void Panel::legend(const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  cairo_t* cr = canvas_->cr;
  font(cr, 12.0);
  double widest = 0.0;
  for (const auto& entry : entries) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, entry.label.c_str(), &e);
    widest = std::max(widest, e.x_advance);
  }
  const double row = 20.0, swatch = 30.0, pad = 8.0;
  const double box_width = pad * 3 + swatch + widest, box_height = pad * 2 + row * entries.size();
  const double x0 = left_ + width_ - box_width - 10.0, y0 = top_ + 10.0;
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_rectangle(cr, x0, y0, box_width, box_height);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.9);
  cairo_fill_preserve(cr);
  set_color(cr, colors::gray);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& entry = entries[i];
    const double cy = y0 + pad + row * (i + 0.5);
    if (entry.has_marker) {
      marker_path(cr, x0 + pad + swatch / 2.0, cy, entry.marker, 12.0);
      set_color(cr, entry.line.color);
      cairo_fill(cr);
    } else {
      apply_line(cr, entry.line);
      cairo_move_to(cr, x0 + pad, cy);
      cairo_line_to(cr, x0 + pad + swatch, cy);
      cairo_stroke(cr);
    }
    set_color(cr, colors::black);
    font(cr, 12.0);
    anchored_text(cr, entry.label, x0 + pad * 2 + swatch, cy, 0.0, 0.5);
  }
}

}  // namespace tentacles::plot
