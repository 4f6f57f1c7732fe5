#include "tentacles/plot/plan_plot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tentacles::plot {

std::vector<Point> tentacle_polyline(const Tentacle& tentacle, double length) {
  std::vector<Point> points;
  for (const TentacleSample& sample : tentacle.sample(std::max(0.02, length / 200.0), length))
    points.push_back({sample.state.pose.x, sample.state.pose.y});
  return points;
}

Bounds world_bounds(const World& world) {
  Bounds b;
  const OccupancyGrid& g = world.grid;
  for (const auto& [cx, cy] :
       {std::pair{0.0, 0.0}, std::pair{double(g.width()), 0.0}, std::pair{0.0, double(g.height())},
        std::pair{double(g.width()), double(g.height())}}) {
    double x, y;
    g.to_world({cx, cy}, x, y);
    b.include(x, y);
  }
  return b;
}

void draw_world(Panel& panel, const World& world) {
  const OccupancyGrid& g = world.grid;
  constexpr double kMaxRasterCells = 4e6;
  if (world.obstacles.empty() || static_cast<double>(g.width()) * g.height() <= kMaxRasterCells) {
    // Shrink to at most ~2000 pixels a side, keeping an obstacle visible if any cell of its block has one.
    const int factor = std::max(1, static_cast<int>(std::ceil(std::max(g.width(), g.height()) / 2000.0)));
    const int w = (g.width() + factor - 1) / factor, h = (g.height() + factor - 1) / factor;
    std::vector<std::uint8_t> darkness(static_cast<std::size_t>(w) * h, 0);
    for (int y = 0; y < g.height(); ++y)
      for (int x = 0; x < g.width(); ++x) {
        const std::int8_t v = g.at(x, y);
        const std::uint8_t dark = is_obstacle(world, x, y) ? 255 : (v < 0 ? 70 : 0);
        auto& cell = darkness[static_cast<std::size_t>(y / factor) * w + x / factor];
        cell = std::max(cell, dark);
      }
    panel.raster(darkness, w, h, g.info().origin.x, g.info().origin.y, g.info().origin.theta,
                 g.resolution() * factor);
  }
  for (const Shape& shape : world.obstacles) {
    if (const auto* c = std::get_if<Circle>(&shape)) {
      panel.circle({c->centre.x, c->centre.y}, c->radius, colors::black);
    } else {
      std::vector<Point> outline;
      for (const Vec2& v : corners(std::get<Rectangle>(shape))) outline.push_back({v.x, v.y});
      panel.polygon(outline, colors::black);
    }
  }
  for (const Boundary& boundary : world.boundaries) {
    std::vector<Point> line;
    for (const Vec2& p : boundary.points) line.push_back({p.x, p.y});
    panel.polyline(line, LineStyle{colors::black, 5.0, false});
  }
  // The map's edge.
  const Bounds b = world_bounds(world);
  panel.polyline(
      {{b.min_x, b.min_y}, {b.max_x, b.min_y}, {b.max_x, b.max_y}, {b.min_x, b.max_y}, {b.min_x, b.min_y}},
      LineStyle{colors::gray, 1.0, false});
}

void draw_candidates(Panel& panel, const PlanResult& plan) {
  const LineStyle eliminated{Color{0.85, 0.12, 0.10, 0.55}, 0.8, false};
  const LineStyle feasible{Color{0.10, 0.62, 0.20, 0.55}, 0.8, false};
  for (const StepResult& step : plan.steps)
    for (std::size_t i = 0; i < step.tentacles.size(); ++i) {
      const CandidateVerdict& v = step.verdicts[i];
      panel.polyline(tentacle_polyline(step.tentacles[i], v.checked_length),
                     v.checked && !v.feasible ? eliminated : feasible);
    }
  for (const Segment& segment : plan.segments)
    panel.polyline(tentacle_polyline(segment.tentacle, segment.length), LineStyle{colors::blue, 2.6, false});
}

namespace {

// The part of the circle about `centre` of radius `radius` that can cross the box, as 121 points; none when
// it cannot cross it (the box lies inside the circle, or wholly outside it). A dashed circle is stroked dash
// by dash, so one far larger than the picture (an arrival tolerance of 1e300 m) must not be stroked whole.
std::vector<Point> visible_circle(Point centre, double radius, const Bounds& box) {
  const double nearest_x = std::clamp(centre.x, box.min_x, box.max_x);
  const double nearest_y = std::clamp(centre.y, box.min_y, box.max_y);
  const double nearest = std::hypot(nearest_x - centre.x, nearest_y - centre.y);
  double farthest = 0.0;
  const Point corners[4] = {
      {box.min_x, box.min_y}, {box.max_x, box.min_y}, {box.max_x, box.max_y}, {box.min_x, box.max_y}};
  for (const Point& c : corners) farthest = std::max(farthest, std::hypot(c.x - centre.x, c.y - centre.y));
  if (!(radius >= nearest && radius < farthest)) return {};
  double from = 0.0, to = 2.0 * std::numbers::pi;
  if (nearest > 0.0) {
    // From outside, the box spans less than a half turn: the angles of its corners bound the arc.
    const double middle =
        std::atan2(0.5 * (box.min_y + box.max_y) - centre.y, 0.5 * (box.min_x + box.max_x) - centre.x);
    double low = 0.0, high = 0.0;
    for (const Point& c : corners) {
      const double offset =
          std::remainder(std::atan2(c.y - centre.y, c.x - centre.x) - middle, 2.0 * std::numbers::pi);
      low = std::min(low, offset);
      high = std::max(high, offset);
    }
    from = middle + low;
    to = middle + high;
  }
  std::vector<Point> points;
  constexpr int kPieces = 120;
  for (int i = 0; i <= kPieces; ++i) {
    const double a = from + (to - from) * i / kPieces;
    points.push_back({centre.x + radius * std::cos(a), centre.y + radius * std::sin(a)});
  }
  return points;
}

}  // namespace

void draw_endpoints(Panel& panel, const MotionState& start, Vec2 destination, double arrival_tolerance) {
  panel.polyline(visible_circle({destination.x, destination.y}, arrival_tolerance, panel.bounds()),
                 LineStyle{colors::red, 1.2, true});
  panel.marker({start.pose.x, start.pose.y}, Marker::star, 20.0, colors::blue);
  panel.marker({destination.x, destination.y}, Marker::star, 20.0, colors::red);
}

std::string draw_plan(const PlanPicture& picture, ImageFormat format) {
  const Bounds bounds = world_bounds(*picture.world).padded(0.02);
  const double aspect = (bounds.max_y - bounds.min_y) / (bounds.max_x - bounds.min_x);
  const int width = 1100;
  // Clamped before the cast: a map 1 cell wide and a million tall has an aspect no int can hold.
  const int height = static_cast<int>(
      std::clamp(std::isfinite(aspect) ? std::round(1000.0 * aspect) + 120.0 : 500.0, 500.0, 1600.0));
  Figure figure(width, height);
  figure.title(picture.title);
  Axes axes;
  axes.title = picture.subtitle;
  Panel panel = figure.add_panel(0.0, 34.0, width, height - 34.0, bounds, axes);
  draw_world(panel, *picture.world);
  if (picture.plan) draw_candidates(panel, *picture.plan);
  draw_endpoints(panel, picture.start, picture.destination, picture.arrival_tolerance);
  panel.legend({{"eliminated tentacle", LineStyle{colors::red, 1.5, false}},
                {"feasible tentacle", LineStyle{colors::green, 1.5, false}},
                {"chosen tentacle", LineStyle{colors::blue, 2.6, false}},
                {"obstacle / boundary", LineStyle{colors::black, 5.0, false}},
                {"start", LineStyle{colors::blue, 1.0, false}, true, Marker::star},
                {"destination", LineStyle{colors::red, 1.0, false}, true, Marker::star}});
  return figure.encode(format);
}

}  // namespace tentacles::plot
