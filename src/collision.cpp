#include "tentacles/collision.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "check.hpp"
#include "grid_geometry.hpp"

namespace tentacles {

std::string_view to_string(Elimination reason) {
  switch (reason) {
    case Elimination::none:
      return "feasible";
    case Elimination::obstacle:
      return "obstacle";
    case Elimination::boundary:
      return "boundary";
    case Elimination::off_map:
      return "off_map";
  }
  return "unknown";
}

CollisionMap::CollisionMap(std::shared_ptr<const World> world) : world_(std::move(world)) {
  if (!world_) throw InvalidArgument("world: must not be null");
  validate(*world_);
  const OccupancyGrid& g = world_->grid;
  const std::vector<std::int8_t>& cells = g.data();
  // is_obstacle_value() over the whole grid at once: a byte a cell for the distance field, then packed into
  // bits, so that a row span is tested a word at a time.
  std::vector<std::uint8_t> bytes(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i)
    bytes[i] = static_cast<std::uint8_t>(is_obstacle_value(*world_, cells[i]));
  distance_ = DistanceField(bytes, g.width(), g.height());
  words_per_row_ = (static_cast<std::size_t>(g.width()) + 63) / 64;
  mask_.assign(words_per_row_ * g.height(), 0);
  for (int y = 0; y < g.height(); ++y) {
    const std::uint8_t* row = &bytes[static_cast<std::size_t>(y) * g.width()];
    std::uint64_t* words = &mask_[static_cast<std::size_t>(y) * words_per_row_];
    for (int x = 0; x < g.width(); ++x) words[x >> 6] |= static_cast<std::uint64_t>(row[x]) << (x & 63);
  }
}

void require_same_grid(const GridInfo& given, const GridInfo& expected) {
  auto same = [](std::string_view field, double value, double wanted, std::string_view unit) {
    if (value != wanted)
      detail::fail(field, value,
                   detail::format_number(wanted) + (unit.empty() ? "" : " ") + std::string(unit) +
                       ", as the planner's map (the same grid)");
  };
  same("map.width", given.width, expected.width, "cells");
  same("map.height", given.height, expected.height, "cells");
  same("map.resolution", given.resolution, expected.resolution, "m/cell");
  same("map.origin.x", given.origin.x, expected.origin.x, "m");
  same("map.origin.y", given.origin.y, expected.origin.y, "m");
  same("map.origin.theta", given.origin.theta, expected.origin.theta, "rad");
}

bool CollisionMap::obstacle_in_row(int y, int x0, int x1) const {
  const std::uint64_t* words = &mask_[static_cast<std::size_t>(y) * words_per_row_];
  const int first = x0 >> 6, last = x1 >> 6;
  const std::uint64_t head = ~std::uint64_t{0} << (x0 & 63);         // bits x0 % 64 and up
  const std::uint64_t tail = ~std::uint64_t{0} >> (63 - (x1 & 63));  // bits up to x1 % 64
  if (first == last) return (words[first] & head & tail) != 0;
  if ((words[first] & head) != 0 || (words[last] & tail) != 0) return true;
  for (int w = first + 1; w < last; ++w)
    if (words[w] != 0) return true;
  return false;
}

namespace {

// The region a boundary segment forbids, as a closed half-strip: points that project onto [a, b] and lie on
// its forbidden side. The distance to it bounds how far the robot may move before the verdict can change.
double distance_to_forbidden_strip(const Boundary& boundary, std::size_t i, Vec2 p) {
  const Vec2 a = boundary.points[i], b = boundary.points[i + 1];
  const Vec2 ab = b - a;
  const double length = norm(ab);
  const Vec2 along = (1.0 / length) * ab;
  const double u = dot(p - a, along);
  // Positive toward the forbidden side.
  const double w = (boundary.drivable == DrivableSide::left ? -1.0 : 1.0) * cross(along, p - a);
  const double du = std::max({0.0, -u, u - length});
  const double dw = std::max(0.0, -w);
  return std::hypot(du, dw);
}

// How near an obstacle square may come to a point, in cells: the field gives d from the centre of the point's
// cell to the nearest obstacle cell's centre, the point lies |p - c| from its cell's centre, and the
// obstacle's square reaches √2/2 nearer than its centre.
double obstacle_room(const DistanceField& field, GridPoint p) {
  const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
  const double dx = p.x - x - 0.5, dy = p.y - y - 0.5;
  return field.cells(x, y) - std::sqrt(dx * dx + dy * dy) - std::sqrt(0.5);
}

// A pose in grid cells: body points map to cells with one rotation and no trigonometry per point.
struct GridFrame {
  double x, y, c, s, inverse_resolution;
  GridFrame(const OccupancyGrid& grid, const Pose& pose) {
    const GridPoint g = grid.to_grid(pose.x, pose.y);
    x = g.x;
    y = g.y;
    const double theta = pose.theta - grid.info().origin.theta;
    c = std::cos(theta);
    s = std::sin(theta);
    inverse_resolution = 1.0 / grid.resolution();
  }
  GridPoint cell(Vec2 body) const {
    return {x + (c * body.x - s * body.y) * inverse_resolution,
            y + (s * body.x + c * body.y) * inverse_resolution};
  }
};

// The room around one body point [cells]: to the map's edge, the nearest obstacle square and the boundaries'
// forbidden strips; -infinity off the map.
double room_in_cells(const CollisionMap& map, const Pose& pose, const GridFrame& frame, Vec2 body) {
  const OccupancyGrid& grid = map.grid();
  const GridPoint g = frame.cell(body);
  if (!(g.x >= 0.0 && g.y >= 0.0 && g.x < grid.width() && g.y < grid.height())) return -INFINITY;
  double room = std::min({g.x, g.y, grid.width() - g.x, grid.height() - g.y});
  room = std::min(room, obstacle_room(map.distance_field(), g));
  const auto& boundaries = map.world().boundaries;
  if (!boundaries.empty()) {
    const Vec2 p = to_world(pose, body);
    const double inverse_resolution = 1.0 / grid.resolution();
    for (const Boundary& boundary : boundaries)
      for (std::size_t i = 0; i + 1 < boundary.points.size(); ++i)
        room = std::min(room, distance_to_forbidden_strip(boundary, i, p) * inverse_resolution);
  }
  return room;
}

}  // namespace

void validate_sweep_margin(double sweep_margin) {
  if (!(sweep_margin == 0.0 || (sweep_margin >= kMinSweepMargin && sweep_margin <= kMaxSweepMargin)))
    detail::fail("sweep_margin", sweep_margin,
                 "0 (0.45 cells) or in " + detail::interval(kMinSweepMargin, kMaxSweepMargin, "m"));
}

CollisionChecker::CollisionChecker(std::shared_ptr<const CollisionMap> map, Robot robot, CheckMode mode,
                                   double sweep_margin)
    : map_(std::move(map)), robot_(std::move(robot)), mode_(mode) {
  if (!map_) throw InvalidArgument("collision map: must not be null");
  validate(robot_);
  validate_sweep_margin(sweep_margin);
  // Samples at most 0.9 cells apart (see sample_spacing), so every point of the footprint is, between two
  // samples, within 0.45 cells of where it is at one of them.
  sweep_margin_ = 0.45 * map_->grid().resolution();
  step_movement_ = 0.9 * map_->grid().resolution();
  // Issue 13 point 7 (MRPB): on a coarse map (0.1 m cells) 0.45 cells is 4.5 cm on every side, more than
  // the room that a 0.635 m wide chair has in a 0.7 m doorway; samples twice as close as the margin keep
  // the same guarantee with a thinner one.
  if (sweep_margin > 0.0 && sweep_margin < sweep_margin_) {
    sweep_margin_ = sweep_margin;
    step_movement_ = 2.0 * sweep_margin;
  }
  swept_ = inflate(robot_.footprint, sweep_margin_);
  // A corner far sharper than any robot's would mitre out of all proportion, and with it the work per sample.
  for (const Vec2& v : swept_.vertices)
    if (!(std::max(std::abs(v.x), std::abs(v.y)) <= 2.0 * kMaxFootprintExtent))
      detail::fail("robot.footprint's margin-grown corner", std::max(std::abs(v.x), std::abs(v.y)),
                   "at most " + detail::format_number(2.0 * kMaxFootprintExtent) +
                       " m from the axle: a corner of the footprint is too sharp");
  circumscribed_radius_ = swept_.circumscribed_radius();
  // Cover the footprint's body-frame bounding box with a row of discs, one per near-square piece along its
  // long side: for Norma, three discs of 0.35 m instead of one of 0.56 m, so the certificate fails only close
  // to contact.
  {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (const Vec2& v : swept_.vertices) {
      x0 = std::min(x0, v.x), x1 = std::max(x1, v.x);
      y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    }
    const bool along_x = x1 - x0 >= y1 - y0;
    const double long_side = along_x ? x1 - x0 : y1 - y0, short_side = along_x ? y1 - y0 : x1 - x0;
    // At most kMaxDiscs: a footprint thinner than that gets larger discs, a weaker but still sound
    // certificate.
    const int pieces = static_cast<int>(
        std::clamp(std::ceil(long_side / std::max(short_side, 1e-9) - 1e-9), 1.0, double(kMaxDiscs)));
    const double piece = long_side / pieces;
    const double radius = 0.5 * std::hypot(piece, short_side);
    for (int i = 0; i < pieces; ++i) {
      const double along = (along_x ? x0 : y0) + (i + 0.5) * piece;
      const double across = along_x ? 0.5 * (y0 + y1) : 0.5 * (x0 + x1);
      discs_.push_back({along_x ? Vec2{along, across} : Vec2{across, along}, radius});
    }
    // Points along the outline, at most 5 cm (and 2 cells) apart.
    outline_spacing_ = std::min(0.05, 2.0 * map_->grid().resolution());
    const auto& vertices = swept_.vertices;
    double spacing = 0.0;
    for (std::size_t k = 0; k < vertices.size(); ++k) {
      const Vec2 a = vertices[k], b = vertices[(k + 1) % vertices.size()];
      const int steps = std::max(1, static_cast<int>(std::ceil(norm(b - a) / outline_spacing_)));
      spacing = std::max(spacing, norm(b - a) / steps);
      for (int i = 0; i < steps; ++i)
        outline_points_.push_back(a + (static_cast<double>(i) / steps) * (b - a));
    }
    outline_spacing_ = spacing;
    // Runs of neighbouring points, at most kMaxOutlineChunks of them, each with a disc that holds it.
    const int count = static_cast<int>(outline_points_.size());
    const int per_chunk = std::max(8, (count + kMaxOutlineChunks - 1) / kMaxOutlineChunks);
    for (int begin = 0; begin < count; begin += per_chunk) {
      OutlineChunk chunk{{0.0, 0.0}, 0.0, begin, std::min(count, begin + per_chunk)};
      for (int i = chunk.begin; i < chunk.end; ++i) chunk.centre = chunk.centre + outline_points_[i];
      chunk.centre = (1.0 / (chunk.end - chunk.begin)) * chunk.centre;
      for (int i = chunk.begin; i < chunk.end; ++i)
        chunk.radius = std::max(chunk.radius, norm(outline_points_[i] - chunk.centre));
      outline_chunks_.push_back(chunk);
    }
  }
}

CollisionChecker CollisionChecker::with_map(std::shared_ptr<const CollisionMap> map) const {
  if (!map) throw InvalidArgument("collision map: must not be null");
  require_same_grid(map->grid().info(), map_->grid().info());
  CollisionChecker checker = *this;
  checker.map_ = std::move(map);
  return checker;
}

bool CollisionChecker::footprint_hits_obstacle_by_cells(const Pose& pose, const Footprint& footprint) const {
  const OccupancyGrid& grid = map_->grid();
  if (footprint.is_point()) {
    const GridPoint g = grid.to_grid(pose.x, pose.y);
    return map_->obstacle(static_cast<int>(std::floor(g.x)), static_cast<int>(std::floor(g.y)));
  }
  std::vector<Vec2> polygon;
  polygon.reserve(footprint.vertices.size());
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const Vec2& v : footprint.at(pose)) {
    const GridPoint g = grid.to_grid(v.x, v.y);
    polygon.push_back({g.x, g.y});
    min_x = std::min(min_x, g.x), max_x = std::max(max_x, g.x);
    min_y = std::min(min_y, g.y), max_y = std::max(max_y, g.y);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(min_x)));
  const int x1 = std::min(grid.width() - 1, static_cast<int>(std::floor(max_x)));
  const int y0 = std::max(0, static_cast<int>(std::floor(min_y)));
  const int y1 = std::min(grid.height() - 1, static_cast<int>(std::floor(max_y)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (map_->obstacle(x, y) && detail::cell_meets_polygon(x, y, polygon, min_x, max_x, min_y, max_y))
        return true;
  return false;
}

bool CollisionChecker::footprint_hits_obstacle(const Vec2* polygon, std::size_t n, double min_y,
                                               double max_y) const {
  const OccupancyGrid& grid = map_->grid();
  // Row by row: a cell's open square meets the convex polygon exactly when the cell's x-interval meets the
  // x-extent of the polygon's part inside the cell's row, because the square spans the whole row. That extent
  // is reached at the row's two edges or at a vertex inside it, so one pass over the edges, stepping through
  // the integer levels each one crosses, gives every row's extent.
  const int y0 = std::max(0, static_cast<int>(std::floor(min_y)));
  const int y1 = std::min(grid.height() - 1, static_cast<int>(std::ceil(max_y)) - 1);
  if (y1 < y0) return false;
  const int rows = y1 - y0 + 1;
  std::array<double, 512> stack_extent;
  std::vector<double> heap_extent;
  double* extent = stack_extent.data();  // [2 * rows]: low, high per row
  if (2 * rows > static_cast<int>(stack_extent.size())) {
    heap_extent.resize(2 * static_cast<std::size_t>(rows));
    extent = heap_extent.data();
  }
  for (int r = 0; r < rows; ++r) extent[2 * r] = INFINITY, extent[2 * r + 1] = -INFINITY;
  auto widen = [&](int row, double x) {
    if (row < y0 || row > y1) return;
    double* e = extent + 2 * (row - y0);
    e[0] = std::min(e[0], x);
    e[1] = std::max(e[1], x);
  };
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = polygon[k], q = polygon[(k + 1) % n];
    // A vertex strictly inside a row counts for that row; one on a level counts for neither (open squares).
    if (p.y != std::floor(p.y)) widen(static_cast<int>(std::floor(p.y)), p.x);
    const double lo = std::min(p.y, q.y), hi = std::max(p.y, q.y);
    // A horizontal edge crosses no level strictly inside it; its ends count as vertices.
    if (!(lo < hi)) continue;
    const double slope = (q.x - p.x) / (q.y - p.y);
    for (double level = std::floor(lo) + 1.0; level < hi; level += 1.0) {
      const double x = p.x + (level - p.y) * slope;
      const int above = static_cast<int>(level);
      widen(above - 1, x);
      widen(above, x);
    }
  }
  for (int r = 0; r < rows; ++r) {
    const double a = extent[2 * r], b = extent[2 * r + 1];
    if (!(a < b)) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(a)));
    const int x1 = std::min(grid.width() - 1, static_cast<int>(std::ceil(b)) - 1);
    if (x1 < x0) continue;
    if (map_->obstacle_in_row(y0 + r, x0, x1)) return true;
  }
  return false;
}

Elimination CollisionChecker::check_pose(const Pose& pose) const {
  detail::require_coordinate("pose.x", pose.x);
  detail::require_coordinate("pose.y", pose.y);
  detail::require_finite("pose.theta", pose.theta);
  return verdict(pose, robot_.footprint);
}

Elimination CollisionChecker::verdict(const Pose& pose, const Footprint& footprint) const {
  const OccupancyGrid& grid = map_->grid();
  if (footprint.is_point()) {
    const GridPoint g = grid.to_grid(pose.x, pose.y);
    if (!(g.x >= 0.0 && g.y >= 0.0 && g.x < grid.width() && g.y < grid.height())) return Elimination::off_map;
    for (const Boundary& boundary : map_->world().boundaries)
      if (violates(boundary, {{pose.x, pose.y}})) return Elimination::boundary;
    const bool hit = mode_ == CheckMode::reference ? footprint_hits_obstacle_by_cells(pose, footprint)
                                                   : map_->obstacle(static_cast<int>(std::floor(g.x)),
                                                                    static_cast<int>(std::floor(g.y)));
    return hit ? Elimination::obstacle : Elimination::none;
  }
  // The outline in the world and in grid cells, each vertex placed once: the same arithmetic as
  // Footprint::at() and to_world(), with the heading's cosine and sine taken once for all of them.
  const std::size_t n = footprint.vertices.size();
  std::array<Vec2, 16> stack_world, stack_cells;
  std::vector<Vec2> heap_world, heap_cells;
  Vec2* world = stack_world.data();
  Vec2* cells = stack_cells.data();
  if (n > stack_world.size()) {
    heap_world.resize(n);
    heap_cells.resize(n);
    world = heap_world.data();
    cells = heap_cells.data();
  }
  const PlacedPose placed(pose);
  double min_y = INFINITY, max_y = -INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    world[k] = placed.to_world(footprint.vertices[k]);
    const GridPoint g = grid.to_grid(world[k].x, world[k].y);
    if (!(g.x >= 0.0 && g.y >= 0.0 && g.x < grid.width() && g.y < grid.height())) return Elimination::off_map;
    cells[k] = {g.x, g.y};
    min_y = std::min(min_y, g.y), max_y = std::max(max_y, g.y);
  }
  const auto& boundaries = map_->world().boundaries;
  if (!boundaries.empty()) {
    const std::vector<Vec2> outline(world, world + n);
    for (const Boundary& boundary : boundaries)
      if (violates(boundary, outline)) return Elimination::boundary;
  }
  const bool hit = mode_ == CheckMode::reference ? footprint_hits_obstacle_by_cells(pose, footprint)
                                                 : footprint_hits_obstacle(cells, n, min_y, max_y);
  return hit ? Elimination::obstacle : Elimination::none;
}

double CollisionChecker::outline_clearance(const Pose& pose) const {
  const double resolution = map_->grid().resolution();
  const GridFrame frame(map_->grid(), pose);
  // In cells until the end: the least room found, and where it stops being worth looking.
  const double enough = 0.5 * outline_spacing_ / resolution;
  // The true room is 1-Lipschitz and room_in_cells a lower bound on it, so every point of a chunk has at
  // least the room found at the chunk's centre less its radius. Visiting the chunks from the least such bound
  // up, and stopping where it reaches the least room found, gives a bound as sound as visiting every point,
  // with fewer lookups.
  std::array<std::pair<double, int>, kMaxOutlineChunks> bounds;
  const int chunks = static_cast<int>(outline_chunks_.size());
  for (int c = 0; c < chunks; ++c) {
    const double centre_room = room_in_cells(*map_, pose, frame, outline_chunks_[c].centre);
    bounds[c] = {centre_room - outline_chunks_[c].radius / resolution, c};
  }
  std::sort(bounds.begin(), bounds.begin() + chunks);
  double clearance = INFINITY;
  for (int k = 0; k < chunks && bounds[k].first < clearance; ++k) {
    const OutlineChunk& chunk = outline_chunks_[bounds[k].second];
    for (int i = chunk.begin; i < chunk.end; ++i) {
      clearance = std::min(clearance, room_in_cells(*map_, pose, frame, outline_points_[i]));
      if (clearance <= enough) return 0.0;  // also off the map, at -infinity
    }
  }
  // Every point of the outline lies within half a spacing of one of the points checked.
  return clearance * resolution - 0.5 * outline_spacing_;
}

double CollisionChecker::free_arc_length(const Pose& pose, double max_curvature) const {
  detail::require_coordinate("pose.x", pose.x);
  detail::require_coordinate("pose.y", pose.y);
  detail::require_finite("pose.theta", pose.theta);
  detail::require_non_negative("max_curvature", max_curvature);
  const double resolution = map_->grid().resolution();
  const GridFrame frame(map_->grid(), pose);
  double free = INFINITY;
  for (const Disc& disc : discs_) {
    const double room = room_in_cells(*map_, pose, frame, disc.centre) * resolution;
    // Driving Δs along a curve of curvature at most κ moves this centre by at most Δs (1 + |c| κ).
    free = std::min(free, (room - disc.radius) / (1.0 + norm(disc.centre) * max_curvature));
    if (free <= 0.0) return 0.0;  // also off the map, at -infinity
  }
  return free;
}

double CollisionChecker::clearance(const Pose& pose) const {
  detail::require_coordinate("pose.x", pose.x);
  detail::require_coordinate("pose.y", pose.y);
  detail::require_finite("pose.theta", pose.theta);
  // The grown footprint holds every point within the margin of the footprint, so the footprint is at least
  // the margin farther from anything than the grown outline is.
  const double grown = outline_clearance(pose);
  return grown > 0.0 ? grown + sweep_margin_ : 0.0;
}

namespace {

// Curvature is piecewise linear along a tentacle, so its largest magnitude is at the start, the end or on the
// arc; with a speed transient (issue 13 point 4 (a)) also at its pieces' ends (Tentacle::max_curvature()).
double largest_curvature(const Tentacle& tentacle) {
  return tentacle.max_curvature();
}

}  // namespace

double CollisionChecker::sample_spacing(const Tentacle& tentacle) const {
  return sample_spacing(largest_curvature(tentacle));
}

double CollisionChecker::sample_spacing(double max_curvature) const {
  // Between samples a footprint point moves at most Δs (1 + r_c |κ|max); keep that under step_movement_ (0.9
  // cells, or twice a thinner sweep margin), and never coarser than 2 cm.
  const double spacing = step_movement_ / (1.0 + circumscribed_radius_ * max_curvature);
  return std::min(spacing, 0.02);
}

namespace {

double lattice_steps(double end, double spacing) {
  return std::ceil(end / spacing - 1e-9);
}

}  // namespace

double CollisionChecker::sweep_samples(double length, double max_curvature) const {
  return lattice_steps(length, sample_spacing(max_curvature)) + 1.0;
}

CollisionChecker::Lattice CollisionChecker::lattice(const Tentacle& tentacle, double up_to) const {
  if (!(up_to >= 0.0)) detail::fail("up_to", up_to, ">= 0");
  Lattice lattice;
  lattice.end = std::min(up_to, tentacle.length());
  lattice.spacing = sample_spacing(tentacle);
  const double steps = lattice_steps(lattice.end, lattice.spacing);
  if (!(steps + 1.0 <= kMaxSweepSamples))
    detail::fail("sweep samples", steps + 1.0,
                 "at most " + detail::format_number(kMaxSweepSamples) + " (" +
                     detail::format_number(lattice.end) + " m of tentacle every " +
                     detail::format_number(lattice.spacing) + " m: a curvature of up to " +
                     detail::format_number(largest_curvature(tentacle)) + " 1/m on " +
                     detail::format_number(map_->grid().resolution()) + " m cells)");
  lattice.last = static_cast<long>(steps);
  return lattice;
}

Elimination CollisionChecker::check_sample(const Tentacle& tentacle, double up_to,
                                           double near_arc_length) const {
  detail::require_finite("near_arc_length", near_arc_length);
  const Lattice samples = lattice(tentacle, up_to);
  // The samples below and above, the last of them at `end` rather than on the spacing's grid.
  const double near = std::clamp(near_arc_length, 0.0, samples.end);
  const long below = std::min(samples.last, static_cast<long>(near / samples.spacing));
  const long above = std::min(samples.last, below + 1);
  const long n = near - samples.at(below) <= samples.at(above) - near ? below : above;
  return verdict(tentacle.step({0.0, 0.0, tentacle.start()}, samples.at(n)).state.pose, swept_);
}

SweepResult CollisionChecker::sweep(const Tentacle& tentacle, double up_to) const {
  const Lattice samples = lattice(tentacle, up_to);
  const double end = samples.end, spacing = samples.spacing;
  const long last = samples.last;
  const double max_curvature = largest_curvature(tentacle);

  SweepResult result;
  result.samples = static_cast<int>(last + 1);
  TentacleSample cursor{0.0, 0.0, tentacle.start()};
  long n = 0;
  while (n <= last) {
    const double s = samples.at(n);
    cursor = tentacle.step(cursor, s);
    ++result.visited;
    if (mode_ == CheckMode::fast) {
      // Far from everything, discs that hold the footprint prove it free; closer in, points along its outline
      // do, given that the previous sample was free: an obstacle square cannot get inside the footprint
      // between two samples less than a cell apart without touching the outline.
      double radius = free_arc_length(cursor.state.pose, max_curvature);
      if (radius <= 0.0 && n > 0)
        radius = outline_clearance(cursor.state.pose) / (1.0 + circumscribed_radius_ * max_curvature);
      if (radius > 0.0) {
        // Every lattice sample closer than `radius` along the curve is proven free the same way: those before
        // floor((s + radius) / spacing) certainly are.
        long next = std::max(n + 1, static_cast<long>(std::min(1e15, std::floor((s + radius) / spacing))));
        if (next >= last) next = end - s < radius ? last + 1 : last;
        n = next;
        continue;
      }
    }
    ++result.exact_checks;
    const Elimination reason = verdict(cursor.state.pose, swept_);
    if (reason != Elimination::none) {
      result.reason = reason;
      result.arc_length = s;
      result.free_length = n > 0 ? samples.at(n - 1) : 0.0;
      return result;
    }
    ++n;
  }
  result.arc_length = result.free_length = end;
  return result;
}

RotationSweepResult CollisionChecker::sweep_rotation(const Pose& pose, double turn) const {
  detail::require_coordinate("pose.x", pose.x);
  detail::require_coordinate("pose.y", pose.y);
  detail::require_finite("pose.theta", pose.theta);
  detail::require_in("turn", turn, -4.0 * std::numbers::pi, 4.0 * std::numbers::pi, "rad");
  // A footprint point at radius r moves r Δφ between samples: at most step_movement_ (and 2 cm), so that
  // every pose between two samples lies inside swept_ at one of them, as along a tentacle.
  const double radius = robot_.footprint.circumscribed_radius();
  const double most = std::min(step_movement_, 0.02);
  const long steps = radius > 0.0 ? static_cast<long>(std::ceil(std::abs(turn) * radius / most - 1e-9)) : 0;
  RotationSweepResult result;
  for (long n = 0; n <= steps; ++n) {
    const double turned = steps > 0 ? turn * static_cast<double>(n) / static_cast<double>(steps) : 0.0;
    ++result.samples;
    const Elimination reason = verdict({pose.x, pose.y, pose.theta + turned}, swept_);
    if (reason != Elimination::none) {
      result.reason = reason;
      result.turned = turned;
      return result;
    }
  }
  result.turned = turn;
  return result;
}

}  // namespace tentacles
