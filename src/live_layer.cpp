#include "tentacles/live_layer.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <string>

#include "check.hpp"

namespace tentacles {

void validate(const LiveLayerParams& params) {
  detail::require_in("live.decay_time", params.decay_time, 0.0, kMaxDecayTime, "s");
  detail::require_in("live.marking_range", params.marking_range, 0.0, kMaxScanRange, "m");
  detail::require_in("live.clearing_range", params.clearing_range, 0.0, kMaxScanRange, "m");
  detail::require_above("live.distance_cap", params.distance_cap, 0.0, kMaxDistanceCap, "m");
}

namespace {

struct Direction {
  double c, s;  // cosine and sine of the heading in the grid's frame
};

GridSegment segment_at(GridPoint from, Direction d, double cells) {
  return {from, {from.x + cells * d.c, from.y + cells * d.s}};
}

Direction direction(double heading) {
  return {std::cos(heading), std::sin(heading)};
}

// The traversal of cells_crossed(), calling visit(x, y) for each cell in order.
template <class Visit>
void traverse(const GridSegment& segment, int width, int height, Visit&& visit) {
  double x0 = segment.from.x, y0 = segment.from.y;
  const double x1 = segment.to.x, y1 = segment.to.y;
  if (x0 == x1 && y0 == y1) {
    // A point meets the open square that holds it, none when it lies on an edge.
    if (x0 > 0.0 && y0 > 0.0 && x0 < width && y0 < height && x0 != std::floor(x0) && y0 != std::floor(y0))
      visit(static_cast<int>(x0), static_cast<int>(y0));
    return;
  }
  // Clip to the grid's box (Liang-Barsky), so that a sensor off the map costs nothing for the cells off it.
  {
    const double dx = x1 - x0, dy = y1 - y0;
    double t0 = 0.0, t1 = 1.0;
    auto clip = [&](double p, double q) {  // keep the t with p t <= q
      if (p == 0.0) return q >= 0.0;
      const double r = q / p;
      if (p < 0.0) {
        if (r > t1) return false;
        t0 = std::max(t0, r);
      } else {
        if (r < t0) return false;
        t1 = std::min(t1, r);
      }
      return true;
    };
    if (!clip(-dx, x0) || !clip(dx, width - x0) || !clip(-dy, y0) || !clip(dy, height - y0) || !(t0 < t1))
      return;
    if (t0 > 0.0) {
      x0 = std::clamp(x0 + t0 * dx, 0.0, double(width));
      y0 = std::clamp(y0 + t0 * dy, 0.0, double(height));
    }
  }
  const double dx = x1 - x0, dy = y1 - y0;
  const double ax = std::abs(dx), ay = std::abs(dy);
  // Along a grid line: no open square is met.
  if ((ax == 0.0 && x0 == std::floor(x0)) || (ay == 0.0 && y0 == std::floor(y0))) return;
  const int sx = dx < 0.0 ? -1 : 1, sy = dy < 0.0 ? -1 : 1;
  // The first cell: the one the segment enters from its start, also when the start lies on an edge.
  const double fx = sx > 0 ? std::floor(x0) : std::ceil(x0) - 1.0;
  const double fy = sy > 0 ? std::floor(y0) : std::ceil(y0) - 1.0;
  long i = static_cast<long>(fx), j = static_cast<long>(fy);
  // The distances along each axis from the start to the next grid line crossed, in (0, 1] at first: the
  // next x line is crossed at t = Dx / ax, the next y line at Dy / ay, and Dx ay - Dy ax says which is first
  // without a division (0: both at once, through a corner).
  double Dx = sx > 0 ? fx + 1.0 - x0 : x0 - fx;
  double Dy = sy > 0 ? fy + 1.0 - y0 : y0 - fy;
  while (i >= 0 && j >= 0 && i < width && j < height) {
    visit(static_cast<int>(i), static_cast<int>(j));
    const double e = Dx * ay - Dy * ax;
    if (e < 0.0) {
      if (Dx >= ax) return;
      i += sx;
      Dx += 1.0;
    } else if (e > 0.0) {
      if (Dy >= ay) return;
      j += sy;
      Dy += 1.0;
    } else {
      if (Dx >= ax) return;
      i += sx;
      j += sy;
      Dx += 1.0;
      Dy += 1.0;
    }
  }
}

}  // namespace

GridSegment beam_segment(const OccupancyGrid& grid, const RangeScan& scan, int index, double length) {
  validate(scan);
  detail::require_count("index", index, 0, static_cast<double>(scan.ranges.size()) - 1.0);
  detail::require_in("length", length, 0.0, kMaxScanRange, "m");
  const double heading = scan.sensor.theta - grid.info().origin.theta;
  return segment_at(grid.to_grid(scan.sensor.x, scan.sensor.y),
                    direction(heading + scan.angle_min + index * scan.angle_increment),
                    length / grid.resolution());
}

std::vector<std::pair<int, int>> cells_crossed(const GridSegment& segment, int width, int height) {
  // Beyond any position on any map: 2 x 1e8 m from a map's origin at 1 mm cells is 2e11 cells.
  const double bound = 1e12;
  detail::require_in("segment.from.x", segment.from.x, -bound, bound, "cells");
  detail::require_in("segment.from.y", segment.from.y, -bound, bound, "cells");
  detail::require_in("segment.to.x", segment.to.x, -bound, bound, "cells");
  detail::require_in("segment.to.y", segment.to.y, -bound, bound, "cells");
  detail::require_at_most("segment cells",
                          std::abs(segment.to.x - segment.from.x) + std::abs(segment.to.y - segment.from.y),
                          kMaxSegmentCells, "|dx| + |dy| of the segment");
  if (width < 1) detail::fail("width", width, ">= 1 cell");
  if (height < 1) detail::fail("height", height, ">= 1 cell");
  std::vector<std::pair<int, int>> cells;
  traverse(segment, width, height, [&](int x, int y) { cells.emplace_back(x, y); });
  return cells;
}

namespace {

std::shared_ptr<const CollisionMap> prepared(std::shared_ptr<const World> world) {
  if (!world) throw InvalidArgument("static map: must not be null");
  return std::make_shared<const CollisionMap>(std::move(world));
}

}  // namespace

LiveObstacleLayer::LiveObstacleLayer(std::shared_ptr<const World> static_map, LiveLayerParams params)
    : LiveObstacleLayer(prepared(std::move(static_map)), params) {}

LiveObstacleLayer::LiveObstacleLayer(std::shared_ptr<const CollisionMap> static_map, LiveLayerParams params)
    : static_(std::move(static_map)), params_(params), time_(-std::numeric_limits<double>::infinity()) {
  if (!static_) throw InvalidArgument("static map: must not be null");
  validate(params_);
  world_ = static_->world_;
  const OccupancyGrid& grid = world_->grid;
  width_ = grid.width();
  height_ = grid.height();
  const double cap_cells = std::ceil(params_.distance_cap / grid.resolution() - 1e-9);
  if (!(cap_cells <= kMaxDistanceCapCells))
    detail::fail("live.distance_cap", params_.distance_cap,
                 "at most " + std::to_string(kMaxDistanceCapCells) +
                     " cells: " + detail::format_number(kMaxDistanceCapCells * grid.resolution()) + " m at " +
                     detail::format_number(grid.resolution()) + " m/cell");
  cap_ = std::max(1, static_cast<int>(cap_cells));
  live_grid_ = OccupancyGrid(grid.info(), OccupancyGrid::kFree);
  const std::size_t cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  slot_.assign(cells, 0);
  touched_flag_.assign(cells, 0);
  working_ = *static_;
  sixteenths_.resize(static_cast<std::size_t>(cap_) * cap_);
  for (std::size_t n = 0; n < sixteenths_.size(); ++n)
    sixteenths_[n] = static_cast<std::uint16_t>(
        std::floor(DistanceField::kSubdivisions * std::sqrt(static_cast<double>(n))));
  const std::uint16_t capped = static_cast<std::uint16_t>(DistanceField::kSubdivisions * cap_);
  for (std::uint16_t& value : working_.distance_.cells_) value = std::min(value, capped);
  const int side = 2 * cap_ + 1;
  offset_sixteenths_.resize(static_cast<std::size_t>(side) * side);
  for (int dy = -cap_; dy <= cap_; ++dy)
    for (int dx = -cap_; dx <= cap_; ++dx) {
      const std::size_t squared = static_cast<std::size_t>(dx * dx + dy * dy);
      offset_sixteenths_[static_cast<std::size_t>(dy + cap_) * side + (dx + cap_)] =
          squared < sixteenths_.size() ? sixteenths_[squared] : capped;
    }
  // The column distances, capped at D + 1, a row at a time down and then up, as DistanceField's first pass.
  column_.assign(cells, 0);
  const std::uint32_t far = static_cast<std::uint32_t>(cap_) + 1u;
  std::vector<std::uint32_t> run(width_, far);
  for (int pass = 0; pass < 2; ++pass)
    for (int k = 0; k < height_; ++k) {
      const int y = pass == 0 ? k : height_ - 1 - k;
      std::uint16_t* row = &column_[static_cast<std::size_t>(y) * width_];
      for (int x = 0; x < width_; ++x) {
        run[x] = working_.obstacle(x, y) ? 0u : std::min(run[x] + 1u, far);
        row[x] = static_cast<std::uint16_t>(pass == 0 ? run[x] : std::min<std::uint32_t>(row[x], run[x]));
      }
      if (pass == 0 && k == height_ - 1) std::fill(run.begin(), run.end(), far);
    }
  row_low_.assign(height_, 0);
  row_high_.assign(height_, INT_MIN);
  row_version_.assign(height_, 0);
  if (params_.track_observed) observed_.assign(cells, -std::numeric_limits<float>::infinity());
}

double LiveObstacleLayer::observed(int x, int y) const {
  if (observed_.empty()) return -std::numeric_limits<double>::infinity();
  return observed_[static_cast<std::size_t>(y) * width_ + x];
}

namespace {

// The distance from `p` to a convex counter-clockwise polygon (at least three vertices), 0 inside.
double distance_to_polygon(const std::vector<Vec2>& polygon, Vec2 p) {
  bool inside = true;
  double best = INFINITY;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 a = polygon[k], b = polygon[(k + 1) % polygon.size()];
    if (cross(b - a, p - a) < 0.0) inside = false;
    best = std::min(best, distance_to_segment(p, a, b));
  }
  return inside ? 0.0 : best;
}

}  // namespace

double observed_turn(const LiveObstacleLayer& layer, const Footprint& footprint, const Pose& pose,
                     double turn, double since) {
  detail::require_coordinate("pose.x", pose.x);
  detail::require_coordinate("pose.y", pose.y);
  detail::require_finite("pose.theta", pose.theta);
  detail::require_in("turn", turn, -4.0 * std::numbers::pi, 4.0 * std::numbers::pi, "rad");
  if (std::isnan(since)) detail::fail("since", since, "a time or -infinity");
  const double whole = std::abs(turn);
  if (footprint.is_point() || whole == 0.0) return whole;
  const OccupancyGrid& grid = layer.live_grid();
  const CollisionMap& fixed = *layer.static_map();
  const double resolution = grid.resolution();
  const double radius = footprint.circumscribed_radius();
  const double step = resolution / radius;  // [rad]: the farthest point moves a cell a sample
  const double slack = resolution * (0.5 * std::numbers::sqrt2 + 0.5);
  // The cells that must have been seen, in the turn's frame: centres relative to the pivot.
  const double reach = radius + slack;
  const GridPoint g = grid.to_grid(pose.x, pose.y);
  const double r = reach / resolution + 1.0;
  const std::vector<Vec2> start = footprint.at(pose);
  std::vector<Vec2> unseen;
  for (int y = static_cast<int>(std::floor(g.y - r)); y <= static_cast<int>(std::ceil(g.y + r)); ++y)
    for (int x = static_cast<int>(std::floor(g.x - r)); x <= static_cast<int>(std::ceil(g.x + r)); ++x) {
      double cx, cy;
      grid.to_world(GridPoint{x + 0.5, y + 0.5}, cx, cy);
      const Vec2 centre{cx - pose.x, cy - pose.y};
      if (norm(centre) > reach) continue;
      if (distance_to_polygon(start, {cx, cy}) <= slack) continue;  // under the chair now
      if (!grid.contains_cell(x, y)) {
        unseen.push_back(centre);
        continue;
      }
      if (grid.at(x, y) != 0 || fixed.obstacle(x, y)) continue;
      if (layer.observed(x, y) >= since) continue;
      unseen.push_back(centre);
    }
  if (unseen.empty()) return whole;
  // The footprint in the body frame about the pivot, and each unseen centre turned back by the sample's
  // angle into that frame.
  const std::vector<Vec2> body = footprint.at(Pose{0.0, 0.0, 0.0});
  const double direction = turn > 0.0 ? 1.0 : -1.0;
  const int samples = static_cast<int>(std::ceil(whole / step));
  for (int k = 0; k <= samples; ++k) {
    const double angle = std::min(whole, k * step);
    const double heading = pose.theta + direction * angle;
    const double c = std::cos(heading), s = std::sin(heading);
    for (const Vec2& centre : unseen) {
      const Vec2 local{c * centre.x + s * centre.y, -s * centre.x + c * centre.y};
      if (distance_to_polygon(body, local) <= slack) return std::max(0.0, std::min(whole, (k - 1) * step));
    }
  }
  return whole;
}

bool LiveObstacleLayer::merged_obstacle(std::size_t cell) const {
  return live_grid_.data()[cell] == OccupancyGrid::kOccupied ||
         static_->obstacle(static_cast<int>(cell % width_), static_cast<int>(cell / width_));
}

void LiveObstacleLayer::touch(std::size_t cell) {
  if (touched_flag_[cell]) return;
  touched_flag_[cell] = 1;
  touched_.push_back(static_cast<std::uint32_t>(cell));
}

void LiveObstacleLayer::mark(std::size_t cell, double time) {
  if (slot_[cell] != 0) {
    double& seen = marks_[slot_[cell] - 1].last_seen;
    seen = std::max(seen, time);
    return;
  }
  ++last_update_.marked;
  marks_.push_back({static_cast<std::uint32_t>(cell), time});
  slot_[cell] = static_cast<std::uint32_t>(marks_.size());
  live_grid_.data()[cell] = OccupancyGrid::kOccupied;
  touch(cell);
}

void LiveObstacleLayer::unmark(std::size_t cell) {
  const std::uint32_t slot = slot_[cell];
  if (slot == 0) return;
  marks_[slot - 1] = marks_.back();
  slot_[marks_[slot - 1].cell] = slot;
  marks_.pop_back();
  slot_[cell] = 0;
  live_grid_.data()[cell] = OccupancyGrid::kFree;
  touch(cell);
}

void LiveObstacleLayer::forget_expired() {
  for (std::size_t k = 0; k < marks_.size();) {
    if (time_ - marks_[k].last_seen > params_.decay_time) {
      unmark(marks_[k].cell);  // moves the last mark into slot k
      ++last_update_.forgotten;
    } else
      ++k;
  }
}

void LiveObstacleLayer::integrate(const RangeScan& scan) {
  validate(scan);
  const OccupancyGrid& grid = world_->grid;
  const double resolution = grid.resolution();
  const double reach = std::min(scan.range_max, params_.clearing_range);
  const double per_beam = 2.0 * reach / resolution + 4.0;
  detail::require_at_most(
      "scan ray cells", static_cast<double>(scan.ranges.size()) * per_beam, kMaxScanRayCells,
      std::to_string(scan.ranges.size()) + " beams of up to " + detail::format_number(std::ceil(per_beam)) +
          " cells: " + detail::format_number(reach) + " m of clearing range on " +
          detail::format_number(resolution) +
          " m cells; use fewer beams, a shorter clearing_range or a coarser map");
  const GridPoint origin = grid.to_grid(scan.sensor.x, scan.sensor.y);
  const double heading = scan.sensor.theta - grid.info().origin.theta;
  const double inverse_resolution = 1.0 / resolution;
  auto end_cell = [&](const GridSegment& s, int& x, int& y) {
    const double fx = std::floor(s.to.x), fy = std::floor(s.to.y);
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_)) return false;
    x = static_cast<int>(fx), y = static_cast<int>(fy);
    return true;
  };
  const int beams = static_cast<int>(scan.ranges.size());
  last_update_ = {};
  const std::int8_t* const live_marks = live_grid_.data().data();
  const float seen_at = static_cast<float>(scan.time);
  // Clear, then mark; each beam's direction as beam_segment() takes it, once.
  directions_.resize(scan.ranges.size());
  for (int i = 0; i < beams; ++i) {
    const double range = scan.ranges[i];
    if (std::isnan(range) || range < scan.range_min) continue;
    const bool returned = range <= scan.range_max;
    const Direction d = direction(heading + scan.angle_min + i * scan.angle_increment);
    directions_[i] = {d.c, d.s};
    const double length = returned ? std::min(range, params_.clearing_range) : reach;
    int ex = -1, ey = -1;
    if (returned) end_cell(segment_at(origin, d, range * inverse_resolution), ex, ey);
    const GridSegment segment = segment_at(origin, d, length * inverse_resolution);
    auto clear = [&](std::size_t cell) {
      if (live_marks[cell] == OccupancyGrid::kOccupied) {  // 1 byte a cell: fewer cache misses than slot_
        unmark(cell);
        ++last_update_.cleared;
      }
    };
    // Two traversals, so that the layer without track_observed pays nothing for it.
    if (params_.track_observed)
      traverse(segment, width_, height_, [&](int x, int y) {
        if (x == ex && y == ey) return;
        const std::size_t cell = static_cast<std::size_t>(y) * width_ + x;
        observed_[cell] = std::max(observed_[cell], seen_at);
        clear(cell);
      });
    else
      traverse(segment, width_, height_, [&](int x, int y) {
        if (x == ex && y == ey) return;
        clear(static_cast<std::size_t>(y) * width_ + x);
      });
  }
  for (int i = 0; i < beams; ++i) {
    const double range = scan.ranges[i];
    if (!(range >= scan.range_min && range <= scan.range_max && range <= params_.marking_range)) continue;
    const Direction d{directions_[i].first, directions_[i].second};
    int ex, ey;
    if (end_cell(segment_at(origin, d, range * inverse_resolution), ex, ey))
      mark(static_cast<std::size_t>(ey) * width_ + ex, scan.time);
  }
  time_ = std::max(time_, scan.time);
  forget_expired();
  update_merged();
}

void LiveObstacleLayer::decay(double time) {
  detail::require_finite("time", time);
  last_update_ = {};
  if (!(time > time_)) return;
  time_ = time;
  forget_expired();
  update_merged();
}

void LiveObstacleLayer::update_merged() {
  std::vector<std::uint32_t> changed;
  for (const std::uint32_t cell : touched_) {
    touched_flag_[cell] = 0;
    const int x = static_cast<int>(cell % width_), y = static_cast<int>(cell / width_);
    const bool now = merged_obstacle(cell);
    if (now == working_.obstacle(x, y)) continue;
    working_.mask_[static_cast<std::size_t>(y) * working_.words_per_row_ + (static_cast<unsigned>(x) >> 6)] ^=
        std::uint64_t{1} << (x & 63);
    changed.push_back(cell);
  }
  touched_.clear();
  last_update_.changed = static_cast<int>(changed.size());
  if (changed.empty()) return;
  snapshot_.reset();
  // Every row whose mask or field this update may change: those within D of a changed cell.
  ++version_;
  for (const std::uint32_t cell : changed) {
    const int cy = static_cast<int>(cell / width_);
    for (int y = std::max(0, cy - cap_); y <= std::min(height_ - 1, cy + cap_); ++y)
      row_version_[y] = version_;
  }
  // By column, then row: the order that both passes want.
  std::sort(changed.begin(), changed.end(), [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t ax = a % width_, bx = b % width_;
    return ax != bx ? ax < bx : a < b;
  });
  update_columns(changed);
  // A new obstacle only brings cells nearer: outside the windows of the removed ones, the exact capped value
  // is the old one or the distance to a new obstacle, whichever is less (a table of offsets, no envelope).
  // The windows of the removed ones are recomputed from the columns, which hold the new ones already.
  std::vector<std::uint32_t> added, removed;
  for (const std::uint32_t cell : changed)
    (working_.obstacle(static_cast<int>(cell % width_), static_cast<int>(cell / width_)) ? added : removed)
        .push_back(cell);
  update_rows(removed);
  const int D = cap_, side = 2 * D + 1;
  for (const std::uint32_t cell : added) {
    const int cx = static_cast<int>(cell % width_), cy = static_cast<int>(cell / width_);
    const int x0 = std::max(0, cx - D), x1 = std::min(width_ - 1, cx + D);
    for (int y = std::max(0, cy - D); y <= std::min(height_ - 1, cy + D); ++y) {
      std::uint16_t* field = &working_.distance_.cells_[static_cast<std::size_t>(y) * width_ + x0];
      const std::uint16_t* offsets =
          &offset_sixteenths_[static_cast<std::size_t>(y - cy + D) * side + (x0 - cx + D)];
      for (int k = 0; k <= x1 - x0; ++k) field[k] = std::min(field[k], offsets[k]);
    }
  }
}

void LiveObstacleLayer::update_columns(const std::vector<std::uint32_t>& changed) {
  const int D = cap_;
  const std::uint16_t far = static_cast<std::uint16_t>(D + 1);
  std::vector<std::uint16_t> down;
  std::size_t k = 0;
  while (k < changed.size()) {
    const int x = static_cast<int>(changed[k] % width_);
    // The merged runs of [y - D, y + D] over this column's changes.
    while (k < changed.size() && static_cast<int>(changed[k] % width_) == x) {
      const int first = static_cast<int>(changed[k] / width_);
      int a = std::max(0, first - D), b = std::min(height_ - 1, first + D);
      ++k;
      while (k < changed.size() && static_cast<int>(changed[k] % width_) == x &&
             static_cast<int>(changed[k] / width_) - D <= b + 1) {
        b = std::min(height_ - 1, static_cast<int>(changed[k] / width_) + D);
        ++k;
      }
      // Rows a..b: the nearest obstacle below within D (reading from a - D), then above (from b + D).
      down.assign(static_cast<std::size_t>(b - a + 1), far);
      int last = INT_MIN / 2;
      for (int y = std::max(0, a - D); y <= b; ++y) {
        if (working_.obstacle(x, y)) last = y;
        if (y >= a) down[y - a] = static_cast<std::uint16_t>(std::min(y - last, D + 1));
      }
      last = INT_MAX / 2;
      for (int y = std::min(height_ - 1, b + D); y >= a; --y) {
        if (working_.obstacle(x, y)) last = y;
        if (y <= b)
          column_[static_cast<std::size_t>(y) * width_ + x] =
              static_cast<std::uint16_t>(std::min<int>(down[y - a], std::min(last - y, D + 1)));
      }
    }
  }
}

void LiveObstacleLayer::update_rows(const std::vector<std::uint32_t>& changed) {
  const int D = cap_;
  std::vector<int> rows;
  // The changes come by column, so each row's windows [x - D, x + D] come in order: merge them as they come,
  // recomputing a run when the next window leaves a gap.
  for (const std::uint32_t cell : changed) {
    const int cx = static_cast<int>(cell % width_), cy = static_cast<int>(cell / width_);
    const int lo = std::max(0, cx - D), hi = std::min(width_ - 1, cx + D);
    for (int y = std::max(0, cy - D); y <= std::min(height_ - 1, cy + D); ++y) {
      if (row_high_[y] == INT_MIN) {
        row_low_[y] = lo;
        row_high_[y] = hi;
        rows.push_back(y);
      } else if (lo <= row_high_[y] + 1) {
        row_high_[y] = std::max(row_high_[y], hi);
      } else {
        recompute_row(y, row_low_[y], row_high_[y]);
        row_low_[y] = lo;
        row_high_[y] = hi;
      }
    }
  }
  for (const int y : rows) {
    recompute_row(y, row_low_[y], row_high_[y]);
    row_high_[y] = INT_MIN;
  }
}

void LiveObstacleLayer::recompute_row(int y, int x0, int x1) {
  const int D = cap_;
  const std::uint16_t capped = static_cast<std::uint16_t>(DistanceField::kSubdivisions * D);
  const std::uint16_t* column = &column_[static_cast<std::size_t>(y) * width_];
  std::uint16_t* field = &working_.distance_.cells_[static_cast<std::size_t>(y) * width_];
  const int q0 = std::max(0, x0 - D), q1 = std::min(width_ - 1, x1 + D);
  // The lower envelope of the parabolas (x - q)² + g(q)² over the columns with an obstacle within D
  // (Felzenszwalb & Huttenlocher, as DistanceField), the others being at least D away.
  const std::size_t span = static_cast<std::size_t>(q1 - q0 + 2);
  if (envelope_v_.size() < span) {
    envelope_v_.resize(span);
    envelope_z_.resize(span + 1);
    envelope_f_.resize(span);
  }
  int* v = envelope_v_.data();
  double* z = envelope_z_.data();
  double* f = envelope_f_.data();  // g² of v[k]
  int k = -1;
  for (int q = q0; q <= q1; ++q) {
    if (column[q] > D) continue;
    const double fq = static_cast<double>(column[q]) * column[q];
    if (k < 0) {
      k = 0;
      v[0] = q;
      f[0] = fq;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    auto intersection = [&](int p, double fp) {
      return ((fq + double(q) * q) - (fp + double(p) * p)) / (2.0 * (q - p));
    };
    double s = intersection(v[k], f[k]);
    while (s <= z[k]) {
      --k;
      if (k < 0) break;
      s = intersection(v[k], f[k]);
    }
    ++k;
    v[k] = q;
    f[k] = fq;
    z[k] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    std::fill(field + x0, field + x1 + 1, capped);
    return;
  }
  const long limit = static_cast<long>(D) * D;
  int e = 0;
  for (int x = x0; x <= x1; ++x) {
    while (z[e + 1] < x) ++e;
    const long dx = x - v[e];
    const long squared = dx * dx + static_cast<long>(f[e]);
    field[x] = squared < limit ? sixteenths_[static_cast<std::size_t>(squared)] : capped;
  }
}

struct LiveObstacleLayer::SnapshotPool {
  static constexpr std::size_t kKept = 2;
  struct Storage {
    std::uint64_t version = 0;  // of the layer when its snapshot was made; 0: nothing in it yet
    std::vector<std::uint64_t> mask;
    std::vector<std::uint16_t> field;
  };
  std::mutex mutex;
  std::vector<Storage> free;
};

LiveObstacleLayer::PoolHandle::PoolHandle() : pool(std::make_shared<SnapshotPool>()) {}
LiveObstacleLayer::PoolHandle::PoolHandle(const PoolHandle&) : pool(std::make_shared<SnapshotPool>()) {}
LiveObstacleLayer::PoolHandle& LiveObstacleLayer::PoolHandle::operator=(const PoolHandle&) {
  pool = std::make_shared<SnapshotPool>();
  return *this;
}

std::shared_ptr<const CollisionMap> LiveObstacleLayer::merged() const {
  if (snapshot_) return snapshot_;
  if (!pool_.pool) pool_.pool = std::make_shared<SnapshotPool>();  // moved from
  SnapshotPool::Storage storage;
  {
    const std::lock_guard<std::mutex> lock(pool_.pool->mutex);
    if (!pool_.pool->free.empty()) {
      storage = std::move(pool_.pool->free.back());
      pool_.pool->free.pop_back();
    }
  }
  const std::vector<std::uint64_t>& mask = working_.mask_;
  const std::vector<std::uint16_t>& field = working_.distance_.cells_;
  if (storage.version == 0 || storage.mask.size() != mask.size() || storage.field.size() != field.size()) {
    storage.mask = mask;
    storage.field = field;
  } else {
    // Released storage: only the rows changed since its snapshot was made.
    const std::size_t words = working_.words_per_row_, cells = static_cast<std::size_t>(width_);
    for (int y = 0; y < height_; ++y) {
      if (row_version_[y] <= storage.version) continue;
      const std::size_t row = static_cast<std::size_t>(y);
      std::copy_n(mask.begin() + row * words, words, storage.mask.begin() + row * words);
      std::copy_n(field.begin() + row * cells, cells, storage.field.begin() + row * cells);
    }
  }
  auto map = std::unique_ptr<CollisionMap>(new CollisionMap());
  map->world_ = working_.world_;
  map->words_per_row_ = working_.words_per_row_;
  map->mask_ = std::move(storage.mask);
  map->distance_.width_ = working_.distance_.width_;
  map->distance_.height_ = working_.distance_.height_;
  map->distance_.cells_ = std::move(storage.field);
  // The map was made non-const, so the deleter may take its storage back for the pool, with the version it
  // holds.
  const std::weak_ptr<SnapshotPool> pool = pool_.pool;
  const std::uint64_t version = version_;
  // Should the shared_ptr fail to allocate, it calls the deleter on the map.
  CollisionMap* const raw = map.release();
  snapshot_ = std::shared_ptr<const CollisionMap>(raw, [pool, version](const CollisionMap* released) {
    std::unique_ptr<CollisionMap> owned(const_cast<CollisionMap*>(released));
    if (const std::shared_ptr<SnapshotPool> keeper = pool.lock()) {
      const std::lock_guard<std::mutex> lock(keeper->mutex);
      if (keeper->free.size() < SnapshotPool::kKept)
        keeper->free.push_back({version, std::move(owned->mask_), std::move(owned->distance_.cells_)});
    }
  });
  return snapshot_;
}

}  // namespace tentacles
