#include "tentacles/plot/simulation_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tentacles/plot/plan_plot.hpp"

namespace tentacles::plot {

namespace {

const LineStyle kPlanned{colors::black, 2.0, false};
const LineStyle kTrue{colors::blue, 1.6, true};

}  // namespace

std::string draw_simulation(const SimulationPicture& picture, ImageFormat format) {
  const Run& run = *picture.run;
  const World& world = *picture.world;
  const int width = 1500, height = 1300;
  Figure figure(width, height);
  figure.title(picture.title);
  const double top = 36.0, half_w = width / 2.0, half_h = (height - top) / 2.0;

  // The planned path at the ticks, and the true path.
  std::vector<Point> planned_xy, true_xy, planned_x, planned_y, true_x, true_y;
  const double end = run.plan.duration();
  for (const TrajectoryPoint& p : run.execution.ticks) {
    true_xy.push_back({p.pose.x, p.pose.y});
    true_x.push_back({p.time, p.pose.x});
    true_y.push_back({p.time, p.pose.y});
    if (p.time <= end + 1e-9) {
      const MotionState s = planned_state_at(run.plan, picture.start, p.time);
      planned_x.push_back({p.time, s.pose.x});
      planned_y.push_back({p.time, s.pose.y});
    }
  }
  for (const PathPoint& p : path_points(run.plan, picture.start, 0.05)) planned_xy.push_back({p.x, p.y});

  Axes a;
  a.title = "(a) map and tentacles";
  Panel map_panel = figure.add_panel(0.0, top, half_w, half_h, world_bounds(world).padded(0.02), a);
  draw_world(map_panel, world);
  draw_candidates(map_panel, run.plan);
  draw_endpoints(map_panel, picture.start, picture.destination, picture.arrival_tolerance);

  // (b) zooms on the paths.
  Bounds path_bounds;
  for (const auto* line : {&planned_xy, &true_xy})
    for (const Point& p : *line) path_bounds.include(p.x, p.y);
  path_bounds.include(picture.destination.x, picture.destination.y);
  Axes b;
  b.title = fmt::format("(b) selected (black) and true (blue) path; biggest deviation {:.3f} m",
                        run.deviation.max_time_aligned);
  Panel path_panel = figure.add_panel(half_w, top, half_w, half_h, path_bounds.padded(0.08), b);
  draw_world(path_panel, world);
  path_panel.polyline(planned_xy, kPlanned);
  path_panel.polyline(true_xy, kTrue);
  draw_endpoints(path_panel, picture.start, picture.destination, picture.arrival_tolerance);
  if (run.collision)
    path_panel.marker({run.collision->pose.x, run.collision->pose.y}, Marker::cross, 16.0, colors::red);
  path_panel.legend({{"selected path", kPlanned}, {"true path", kTrue}});

  for (int axis = 0; axis < 2; ++axis) {
    const auto& planned = axis == 0 ? planned_x : planned_y;
    const auto& truth = axis == 0 ? true_x : true_y;
    Bounds bounds;
    for (const auto* line : {&planned, &truth})
      for (const Point& p : *line) bounds.include(p.x, p.y);
    Axes t;
    t.title = axis == 0 ? "(c) X(t)" : "(d) Y(t)";
    t.x_label = "t [s]";
    t.y_label = axis == 0 ? "x [m]" : "y [m]";
    t.equal = false;
    Panel panel = figure.add_panel(axis * half_w, top + half_h, half_w, half_h, bounds.padded(0.04), t);
    panel.polyline(planned, kPlanned);
    panel.polyline(truth, kTrue);
    panel.legend({{"planned", kPlanned}, {"true", kTrue}});
  }
  return figure.encode(format);
}

std::string draw_sweep(const std::string& title, const std::vector<DeviationBox>& boxes, ImageFormat format) {
  std::vector<int> sets;
  for (const auto& box : boxes)
    if (std::find(sets.begin(), sets.end(), box.speed_set) == sets.end()) sets.push_back(box.speed_set);
  // Logarithmic axis: deviations span round-off (1e-12 m) to metres. Clamp at 1e-6 m for the picture.
  auto log_of = [](double v) { return std::log10(std::max(v, 1e-6)); };
  Bounds bounds;
  bounds.include(-0.7, -6.2);
  bounds.include(static_cast<double>(sets.size()) - 0.3, 1.5);
  for (const auto& box : boxes) bounds.include(0.0, log_of(box.spread.max) + 0.3);
  Figure figure(1100, 700);
  figure.title(title);
  Axes axes;
  axes.title =
      "biggest time-aligned deviation per run: median (box), 95th percentile (whisker), maximum (dot); "
      "below 1e-6 m drawn at 1e-6 m";
  axes.x_label = "speed set: modified (left) and classic (right)";
  axes.x_ticks = false;
  axes.y_label = "log10 deviation [m]";
  axes.equal = false;
  Panel panel = figure.add_panel(0.0, 34.0, 1100.0, 666.0, bounds, axes);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    panel.text({static_cast<double>(i) - 0.1, 1.35}, fmt::format("set {}", sets[i]), 14.0, colors::black);
    for (const auto& box : boxes) {
      if (box.speed_set != sets[i]) continue;
      const double x = static_cast<double>(i) + (box.method == Method::modified ? -0.18 : 0.18);
      const Color color = box.method == Method::modified ? colors::blue : colors::orange;
      const double bottom = -6.2;
      panel.polygon({{x - 0.12, bottom},
                     {x + 0.12, bottom},
                     {x + 0.12, log_of(box.spread.median)},
                     {x - 0.12, log_of(box.spread.median)}},
                    Color{color.r, color.g, color.b, 0.75});
      panel.polyline({{x, log_of(box.spread.median)}, {x, log_of(box.spread.p95)}},
                     LineStyle{color, 2.0, false});
      panel.polyline({{x - 0.06, log_of(box.spread.p95)}, {x + 0.06, log_of(box.spread.p95)}},
                     LineStyle{color, 2.0, false});
      panel.marker({x, log_of(box.spread.max)}, Marker::circle, 9.0, color);
    }
  }
  panel.legend({{"modified", LineStyle{colors::blue, 6.0, false}},
                {"classic", LineStyle{colors::orange, 6.0, false}}});
  return figure.encode(format);
}

}  // namespace tentacles::plot
