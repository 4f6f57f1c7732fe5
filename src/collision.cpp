#include "tentacles/collision.hpp"

#include <algorithm>
#include <cmath>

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
  const OccupancyGrid& g = world_->grid;
  mask_.resize(static_cast<std::size_t>(g.width()) * g.height());
  const std::int8_t threshold = static_cast<std::int8_t>(std::clamp(world_->occupied_threshold, 0, 100));
  const bool unknown_blocks = !world_->unknown_is_free;
  const std::vector<std::int8_t>& cells = g.data();
  // The same rule as is_obstacle(), over the whole grid at once.
  for (std::size_t i = 0; i < cells.size(); ++i)
    mask_[i] = static_cast<std::uint8_t>(cells[i] < 0 ? unknown_blocks : cells[i] >= threshold);
  distance_ = DistanceField(mask_, g.width(), g.height());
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

}  // namespace

CollisionChecker::CollisionChecker(std::shared_ptr<const CollisionMap> map, Robot robot, CheckMode mode)
    : map_(std::move(map)), robot_(std::move(robot)), mode_(mode) {
  if (!map_) throw InvalidArgument("collision map: must not be null");
  validate(robot_);
  circumscribed_radius_ = robot_.footprint.circumscribed_radius();
}

bool CollisionChecker::footprint_hits_obstacle(const Pose& pose) const {
  const OccupancyGrid& grid = map_->grid();
  if (robot_.footprint.is_point()) {
    const GridPoint g = grid.to_grid(pose.x, pose.y);
    return map_->obstacle(static_cast<int>(std::floor(g.x)), static_cast<int>(std::floor(g.y)));
  }
  std::vector<Vec2> polygon;
  polygon.reserve(robot_.footprint.vertices.size());
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const Vec2& v : robot_.footprint.at(pose)) {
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

Elimination CollisionChecker::check_pose(const Pose& pose) const {
  const OccupancyGrid& grid = map_->grid();
  const std::vector<Vec2> outline = robot_.footprint.at(pose);
  for (const Vec2& v : outline) {
    const GridPoint g = grid.to_grid(v.x, v.y);
    if (!(g.x >= 0.0 && g.y >= 0.0 && g.x < grid.width() && g.y < grid.height())) return Elimination::off_map;
  }
  for (const Boundary& boundary : map_->world().boundaries)
    if (violates(boundary, outline)) return Elimination::boundary;
  return footprint_hits_obstacle(pose) ? Elimination::obstacle : Elimination::none;
}

double CollisionChecker::free_radius(const Pose& pose) const {
  const OccupancyGrid& grid = map_->grid();
  const GridPoint g = grid.to_grid(pose.x, pose.y);
  if (!(g.x >= 0.0 && g.y >= 0.0 && g.x < grid.width() && g.y < grid.height())) return 0.0;
  const double resolution = grid.resolution();
  // The map's edge.
  double radius = resolution * std::min({g.x, g.y, grid.width() - g.x, grid.height() - g.y});
  // Obstacles: the nearest obstacle centre is at least (d - √2/2) cells from the reference point, and its
  // square reaches √2/2 cells nearer still.
  const std::uint16_t cells = map_->distance_field().at(static_cast<int>(g.x), static_cast<int>(g.y));
  if (cells != DistanceField::kFar) radius = std::min(radius, (cells - std::sqrt(2.0)) * resolution);
  const Vec2 p{pose.x, pose.y};
  for (const Boundary& boundary : map_->world().boundaries)
    for (std::size_t i = 0; i + 1 < boundary.points.size(); ++i)
      radius = std::min(radius, distance_to_forbidden_strip(boundary, i, p));
  return std::max(0.0, radius - circumscribed_radius_);
}

double CollisionChecker::sample_spacing(const Tentacle& tentacle) const {
  // Between samples a footprint point moves at most Δs (1 + r_c |κ|max); keep that under 0.9 cells, and never
  // coarser than 2 cm.
  const double max_curvature = std::max({std::abs(tentacle.curvature_at(0.0)), std::abs(tentacle.curvature()),
                                         std::abs(tentacle.curvature_at(tentacle.length()))});
  const double spacing = 0.9 * map_->grid().resolution() / (1.0 + circumscribed_radius_ * max_curvature);
  return std::min(spacing, 0.02);
}

SweepResult CollisionChecker::sweep(const Tentacle& tentacle, double up_to) const {
  if (!(up_to >= 0.0)) detail::fail("up_to", up_to, ">= 0");
  const double end = std::min(up_to, tentacle.length());
  const double spacing = sample_spacing(tentacle);
  const auto last = static_cast<long>(std::ceil(end / spacing - 1e-9));
  auto arc_at = [&](long n) { return n >= last ? end : static_cast<double>(n) * spacing; };

  SweepResult result;
  result.samples = static_cast<int>(last + 1);
  TentacleSample cursor{0.0, 0.0, tentacle.start()};
  long n = 0;
  while (n <= last) {
    const double s = arc_at(n);
    cursor = tentacle.step(cursor, s);
    if (mode_ == CheckMode::fast) {
      const double radius = free_radius(cursor.state.pose);
      if (radius > 0.0) {
        // Every lattice sample closer than `radius` along the curve is closer than that in the plane too.
        long next = n + 1;
        while (next <= last && arc_at(next) - s < radius) ++next;
        n = next;
        continue;
      }
    }
    ++result.exact_checks;
    const Elimination reason = check_pose(cursor.state.pose);
    if (reason != Elimination::none) {
      result.reason = reason;
      result.arc_length = s;
      return result;
    }
    ++n;
  }
  result.arc_length = end;
  return result;
}

}  // namespace tentacles
