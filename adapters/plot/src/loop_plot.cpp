#include "tentacles/plot/loop_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "tentacles/plot/plan_plot.hpp"

namespace tentacles::plot {

namespace {

const LineStyle kChain{colors::black, 2.0, false};
const LineStyle kTrue{colors::blue, 1.6, true};

struct ReplanMark {
  Marker marker;
  double size;
  Color color;
};

ReplanMark mark_of(ReplanReason reason) {
  switch (reason) {
    case ReplanReason::deviation:
      return {Marker::triangle, 13.0, colors::orange};
    case ReplanReason::chain_end:
      return {Marker::square, 11.0, colors::purple};
    case ReplanReason::step:
      break;
  }
  return {Marker::circle, 2.0, colors::gray};
}

}  // namespace

std::string draw_loop_run(const LoopPicture& picture, ImageFormat format) {
  const LoopRun& run = *picture.run;
  const World& world = *picture.world;
  const int width = 1500, height = 1300;
  Figure figure(width, height);
  figure.title(picture.title);
  const double top = 36.0, half_w = width / 2.0, half_h = (height - top) / 2.0;

  std::vector<std::vector<Point>> chains;
  for (const LoopPlan& p : run.plans)
    for (const Segment& segment : p.plan.segments)
      chains.push_back(tentacle_polyline(segment.tentacle, segment.length));
  std::vector<Point> true_xy, true_x, true_y;
  for (const TrajectoryPoint& p : run.trace) {
    true_xy.push_back({p.pose.x, p.pose.y});
    true_x.push_back({p.time, p.pose.x});
    true_y.push_back({p.time, p.pose.y});
  }

  Axes a;
  a.title = "(a) map and the chains planned";
  Panel map_panel = figure.add_panel(0.0, top, half_w, half_h, world_bounds(world).padded(0.02), a);
  draw_world(map_panel, world);
  for (const auto& chain : chains) map_panel.polyline(chain, LineStyle{colors::blue, 2.0, false});
  map_panel.polyline(true_xy, LineStyle{colors::blue, 1.0, true});
  draw_endpoints(map_panel, picture.start, picture.destination, picture.arrival_tolerance);

  Bounds path_bounds;
  for (const Point& p : true_xy) path_bounds.include(p.x, p.y);
  for (const auto& chain : chains)
    for (const Point& p : chain) path_bounds.include(p.x, p.y);
  path_bounds.include(picture.destination.x, picture.destination.y);
  Axes b;
  b.title = fmt::format(
      "(b) chains (black), true path (blue), {} re-plans ({} for deviation){}", run.replans.size(),
      run.replans_for(ReplanReason::deviation),
      run.max_deviation ? fmt::format("; biggest path error {:.3f} m", *run.max_deviation) : std::string());
  Panel path_panel = figure.add_panel(half_w, top, half_w, half_h, path_bounds.padded(0.08), b);
  draw_world(path_panel, world);
  for (const auto& chain : chains) path_panel.polyline(chain, kChain);
  path_panel.polyline(true_xy, kTrue);
  for (const Replan& r : run.replans) {
    const ReplanMark m = mark_of(r.reason);
    path_panel.marker({r.measured.pose.x, r.measured.pose.y}, m.marker, m.size, m.color);
  }
  draw_endpoints(path_panel, picture.start, picture.destination, picture.arrival_tolerance);
  if (run.collision)
    path_panel.marker({run.collision->pose.x, run.collision->pose.y}, Marker::cross, 16.0, colors::red);
  std::vector<LegendEntry> legend = {{"chain planned", kChain}, {"true path", kTrue}};
  const ReplanReason reasons[] = {ReplanReason::deviation, ReplanReason::chain_end, ReplanReason::step};
  for (ReplanReason reason : reasons)
    if (run.replans_for(reason) > 0) {
      const ReplanMark m = mark_of(reason);
      legend.push_back(
          {fmt::format("re-plan: {}", to_string(reason)), LineStyle{m.color, 1.0, false}, true, m.marker});
    }
  if (run.collision)
    legend.push_back({"footprint collides", LineStyle{colors::red, 1.0, false}, true, Marker::cross});
  path_panel.legend(legend);

  for (int axis = 0; axis < 2; ++axis) {
    const auto& truth = axis == 0 ? true_x : true_y;
    Bounds bounds;
    for (const Point& p : truth) bounds.include(p.x, p.y);
    Axes t;
    t.title = axis == 0 ? "(c) X(t), re-plans marked" : "(d) Y(t), re-plans marked";
    t.x_label = "t [s]";
    t.y_label = axis == 0 ? "x [m]" : "y [m]";
    t.equal = false;
    Panel panel = figure.add_panel(axis * half_w, top + half_h, half_w, half_h, bounds.padded(0.04), t);
    panel.polyline(truth, kTrue);
    for (const Replan& r : run.replans) {
      if (r.reason == ReplanReason::step) continue;  // at the replan rate they would hide the curve
      const ReplanMark m = mark_of(r.reason);
      panel.marker({r.time, axis == 0 ? r.measured.pose.x : r.measured.pose.y}, m.marker, m.size, m.color);
    }
    panel.legend({{"true", kTrue}});
  }
  return figure.encode(format);
}

std::string draw_replanning_sweep(const std::string& title, const std::string& replans_label,
                                  const std::vector<ReplanBar>& bars, ImageFormat format) {
  std::vector<int> sets;
  for (const auto& bar : bars)
    if (std::find(sets.begin(), sets.end(), bar.speed_set) == sets.end()) sets.push_back(bar.speed_set);
  const double count = static_cast<double>(sets.size());
  Figure figure(1400, 640);
  figure.title(title);
  auto x_of = [&](std::size_t i, Method method) {
    return static_cast<double>(i) + (method == Method::modified ? -0.18 : 0.18);
  };
  auto color_of = [](Method method) { return method == Method::modified ? colors::blue : colors::orange; };
  auto bar = [](Panel& panel, double x, double value, Color color) {
    panel.polygon({{x - 0.12, 0.0}, {x + 0.12, 0.0}, {x + 0.12, value}, {x - 0.12, value}},
                  Color{color.r, color.g, color.b, 0.8});
  };

  double highest = 1.0;
  for (const auto& b : bars) highest = std::max(highest, b.replans_per_100m);
  Bounds left;
  left.include(-0.7, 0.0);
  left.include(count - 0.3, highest * 1.2);
  Axes la;
  la.title = replans_label;
  la.x_label = "speed set: modified (left) and classic (right)";
  la.x_ticks = false;
  la.y_label = "re-plans per 100 m driven";
  la.equal = false;
  Panel replans = figure.add_panel(0.0, 34.0, 760.0, 606.0, left, la);
  Bounds right;
  right.include(-0.7, 0.0);
  right.include(count - 0.3, 115.0);
  Axes ra;
  ra.title = "arrived (bar) and footprint collided (dot) [% of runs]";
  ra.x_label = la.x_label;
  ra.x_ticks = false;
  ra.y_label = "% of runs";
  ra.equal = false;
  Panel shares = figure.add_panel(760.0, 34.0, 640.0, 606.0, right, ra);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    replans.text({static_cast<double>(i) - 0.1, highest * 1.12}, fmt::format("set {}", sets[i]), 14.0,
                 colors::black);
    shares.text({static_cast<double>(i) - 0.1, 108.0}, fmt::format("set {}", sets[i]), 14.0, colors::black);
    for (const auto& b : bars) {
      if (b.speed_set != sets[i]) continue;
      const double x = x_of(i, b.method);
      bar(replans, x, b.replans_per_100m, color_of(b.method));
      replans.text({x - 0.1, b.replans_per_100m + highest * 0.02}, fmt::format("{:.3g}", b.replans_per_100m),
                   12.0, colors::black);
      bar(shares, x, 100.0 * b.arrived, color_of(b.method));
      shares.marker({x, 100.0 * b.collided}, Marker::circle, 9.0, colors::red);
    }
  }
  replans.legend({{"modified", LineStyle{colors::blue, 6.0, false}},
                  {"classic", LineStyle{colors::orange, 6.0, false}}});
  shares.legend({{"arrived", LineStyle{colors::gray, 6.0, false}},
                 {"collided", LineStyle{colors::red, 1.0, false}, true, Marker::circle}});
  return figure.encode(format);
}

}  // namespace tentacles::plot
