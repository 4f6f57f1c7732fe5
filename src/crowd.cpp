#include "tentacles/crowd.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <random>
#include <string>

#include "check.hpp"
#include "crowd_internal.hpp"

namespace tentacles {

namespace {

constexpr int kAttempts = 10000;     // draws per pedestrian and per obstacle before giving up
constexpr int kPassageChecks = 100;  // of them, the most whose passage (keep_passable) is searched

// Uniforms drawn by hand from std::mt19937_64, which is specified bit for bit (the distributions are not).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  double unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double gaussian() {
    const double u1 = 1.0 - unit();  // (0, 1]
    const double u2 = unit();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 rng_;
};

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A polyline with its arc length.
class Polyline {
 public:
  explicit Polyline(const std::vector<Vec2>& points) : points_(points), lengths_{0.0} {
    for (std::size_t i = 1; i < points_.size(); ++i)
      lengths_.push_back(lengths_.back() + norm(points_[i] - points_[i - 1]));
  }
  double length() const { return lengths_.back(); }
  // The point at arc length s, and the direction there (+x for a single point).
  Vec2 at(double s, Vec2& direction) const {
    direction = {1.0, 0.0};
    if (points_.size() == 1) return points_[0];
    std::size_t i = 1;
    while (i + 1 < points_.size() && lengths_[i] < s) ++i;
    const Vec2 a = points_[i - 1], b = points_[i];
    const double piece = lengths_[i] - lengths_[i - 1];
    if (piece <= 0.0) return a;
    direction = (1.0 / piece) * (b - a);
    return a + std::clamp(s - lengths_[i - 1], 0.0, piece) * direction;
  }
  bool crosses(Vec2 a, Vec2 b) const {
    for (std::size_t i = 1; i < points_.size(); ++i)
      if (segments_intersect(a, b, points_[i - 1], points_[i])) return true;
    return false;
  }

 private:
  std::vector<Vec2> points_;
  std::vector<double> lengths_;
};

// The same along a segment: samples half a cell apart, each with the half-spacing slack.
bool segment_free(const CollisionMap& map, Vec2 a, Vec2 b, double radius) {
  const double res = map.grid().resolution();
  const double length = norm(b - a);
  const int pieces = std::max(1, static_cast<int>(std::ceil(length / (0.5 * res))));
  for (int k = 0; k <= pieces; ++k)
    if (!detail::disc_free(map, a + (static_cast<double>(k) / pieces) * (b - a), radius, 0.25 * res))
      return false;
  return true;
}

double shape_radius(const Shape& shape) {  // of the disc about its centre that holds it [m]
  if (const auto* circle = std::get_if<Circle>(&shape)) return circle->radius;
  const auto& r = std::get<Rectangle>(shape);
  return 0.5 * std::hypot(r.length, r.width);
}

Vec2 shape_centre(const Shape& shape) {
  if (const auto* circle = std::get_if<Circle>(&shape)) return circle->centre;
  return std::get<Rectangle>(shape).centre;
}

// Whether a disc of `radius` can go from cell `from` to cell `to` on the map with `extra` rasterised: a
// breadth-first search over 8-connected cells whose centres lie more than `radius` from every obstacle
// cell's centre and from the map's edge.
bool passable(const CollisionMap& map, const std::vector<Shape>& extra, Vec2 from, Vec2 to, double radius) {
  const OccupancyGrid& grid = map.grid();
  const int w = grid.width(), h = grid.height();
  OccupancyGrid blocked(grid.info(), OccupancyGrid::kFree);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (map.obstacle(x, y)) blocked.set(x, y, OccupancyGrid::kOccupied);
  for (const Shape& shape : extra) rasterize(blocked, shape);
  std::vector<std::uint8_t> mask(blocked.data().size());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = blocked.data()[i] != 0;
  const DistanceField field(mask, w, h);
  const double r = radius / grid.resolution();
  auto open = [&](int x, int y) {
    const double edge = std::min({x + 0.5, y + 0.5, w - x - 0.5, h - y - 0.5});
    return !mask[static_cast<std::size_t>(y) * w + x] && field.cells(x, y) > r && edge > r;
  };
  auto cell = [&](Vec2 p, int& x, int& y) {
    const GridPoint g = grid.to_grid(p.x, p.y);
    x = std::clamp(static_cast<int>(std::floor(g.x)), 0, w - 1);
    y = std::clamp(static_cast<int>(std::floor(g.y)), 0, h - 1);
  };
  int sx, sy, gx, gy;
  cell(from, sx, sy);
  cell(to, gx, gy);
  if (!open(sx, sy) || !open(gx, gy)) return false;
  std::vector<std::uint8_t> seen(mask.size(), 0);
  std::deque<std::pair<int, int>> queue{{sx, sy}};
  seen[static_cast<std::size_t>(sy) * w + sx] = 1;
  while (!queue.empty()) {
    const auto [x, y] = queue.front();
    queue.pop_front();
    if (x == gx && y == gy) return true;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || !grid.contains_cell(nx, ny)) continue;
        std::uint8_t& s = seen[static_cast<std::size_t>(ny) * w + nx];
        if (s || !open(nx, ny)) continue;
        s = 1;
        queue.emplace_back(nx, ny);
      }
  }
  return false;
}

// Ray against disc: the least t >= 0 with |o + t d - c| = r (d a unit vector), 0 from inside, else inf.
double ray_circle(Vec2 o, Vec2 d, const Circle& circle) {
  const Vec2 m = o - circle.centre;
  const double c = dot(m, m) - circle.radius * circle.radius;
  if (c <= 0.0) return 0.0;
  const double b = dot(m, d);
  if (b >= 0.0) return INFINITY;
  const double disc = b * b - c;
  if (disc < 0.0) return INFINITY;
  return -b - std::sqrt(disc);
}

// Ray against a rotated box: the slab method in the box's frame.
double ray_box(Vec2 o, Vec2 d, const Rectangle& box) {
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Vec2 m = o - box.centre;
  const double ox = c * m.x + s * m.y, oy = -s * m.x + c * m.y;
  const double dx = c * d.x + s * d.y, dy = -s * d.x + c * d.y;
  const double hx = box.length / 2.0, hy = box.width / 2.0;
  double t0 = 0.0, t1 = INFINITY;
  for (const auto& [origin, dir, half] : {std::tuple{ox, dx, hx}, std::tuple{oy, dy, hy}}) {
    if (dir == 0.0) {
      if (std::abs(origin) > half) return INFINITY;
      continue;
    }
    double a = (-half - origin) / dir, b = (half - origin) / dir;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return INFINITY;
  }
  return t0;
}

// The ray against the map's obstacle cells: Amanatides and Woo's traversal in cell coordinates, from where
// the ray enters the grid; the distance at which it enters the first obstacle cell's square [m], or inf.
double ray_grid(const World& world, Vec2 origin, double angle, double range_max) {
  const OccupancyGrid& grid = world.grid;
  const double res = grid.resolution();
  const GridPoint g = grid.to_grid(origin.x, origin.y);
  const double heading = angle - grid.info().origin.theta;
  const double dx = std::cos(heading) / res, dy = std::sin(heading) / res;  // cells per metre
  const double w = grid.width(), h = grid.height();
  // Clip to the grid's rectangle [0, w] x [0, h].
  double t0 = 0.0, t1 = range_max;
  for (const auto& [o, d, size] : {std::tuple{g.x, dx, w}, std::tuple{g.y, dy, h}}) {
    if (d == 0.0) {
      if (o < 0.0 || o >= size) return INFINITY;
      continue;
    }
    double a = (0.0 - o) / d, b = (size - o) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1) return INFINITY;
  const double px = g.x + t0 * dx, py = g.y + t0 * dy;
  int x = std::clamp(static_cast<int>(std::floor(px)), 0, grid.width() - 1);
  int y = std::clamp(static_cast<int>(std::floor(py)), 0, grid.height() - 1);
  const int step_x = dx > 0.0 ? 1 : -1, step_y = dy > 0.0 ? 1 : -1;
  // The t at which the ray crosses the next vertical and horizontal cell edge.
  double next_x = dx != 0.0 ? ((dx > 0.0 ? x + 1.0 : x) - g.x) / dx : INFINITY;
  double next_y = dy != 0.0 ? ((dy > 0.0 ? y + 1.0 : y) - g.y) / dy : INFINITY;
  const double delta_x = dx != 0.0 ? std::abs(1.0 / dx) : INFINITY;
  const double delta_y = dy != 0.0 ? std::abs(1.0 / dy) : INFINITY;
  double t = t0;  // where the ray enters cell (x, y)
  while (t <= t1) {
    if (is_obstacle(world, x, y)) return t;
    if (next_x < next_y) {
      t = next_x;
      next_x += delta_x;
      x += step_x;
    } else {
      t = next_y;
      next_y += delta_y;
      y += step_y;
    }
    if (!grid.contains_cell(x, y)) return INFINITY;
  }
  return INFINITY;
}

// Whether a point lies inside (or on) a convex counter-clockwise polygon.
bool inside(const std::vector<Vec2>& polygon, Vec2 p) {
  for (std::size_t k = 0; k < polygon.size(); ++k)
    if (cross(polygon[(k + 1) % polygon.size()] - polygon[k], p - polygon[k]) < 0.0) return false;
  return true;
}

// The distance between two convex polygons (counter-clockwise, at least one vertex each), 0 when they meet.
double polygon_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if ((b.size() >= 3 && inside(b, a[0])) || (a.size() >= 3 && inside(a, b[0]))) return 0.0;
  double best = INFINITY;
  auto edges = [](const std::vector<Vec2>& p, std::size_t k) {
    return std::pair{p[k], p[(k + 1) % p.size()]};
  };
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const auto [a0, a1] = edges(a, i);
      const auto [b0, b1] = edges(b, j);
      if (segments_intersect(a0, a1, b0, b1)) return 0.0;
      best = std::min({best, distance_to_segment(a0, b0, b1), distance_to_segment(b0, a0, a1)});
    }
  return best;
}

}  // namespace

namespace detail {

// Whether a disc of `radius` about `point` lies on the map and clear of every obstacle cell's square,
// judged conservatively from the distance field (between cell centres): the point lies within half a cell's
// diagonal of its cell's centre, and an obstacle square within half a diagonal of its centre.
bool disc_free(const CollisionMap& map, Vec2 point, double radius, double slack) {
  const OccupancyGrid& grid = map.grid();
  const double res = grid.resolution();
  const GridPoint g = grid.to_grid(point.x, point.y);
  const double r = (radius + slack) / res;  // [cells]
  if (!(g.x - r >= 0.0 && g.y - r >= 0.0 && g.x + r <= grid.width() && g.y + r <= grid.height()))
    return false;
  const int x = std::clamp(static_cast<int>(std::floor(g.x)), 0, grid.width() - 1);
  const int y = std::clamp(static_cast<int>(std::floor(g.y)), 0, grid.height() - 1);
  if (map.obstacle(x, y)) return false;
  return map.distance_field().cells(x, y) - std::numbers::sqrt2 > r;
}

Vec2 nearest_point(const Shape& shape, Vec2 point) {
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    const Vec2 d = point - circle->centre;
    const double r = norm(d);
    return r <= circle->radius ? point : circle->centre + (circle->radius / r) * d;
  }
  const auto& box = std::get<Rectangle>(shape);
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Vec2 d = point - box.centre;
  const double u = std::clamp(c * d.x + s * d.y, -box.length / 2.0, box.length / 2.0);
  const double v = std::clamp(-s * d.x + c * d.y, -box.width / 2.0, box.width / 2.0);
  return box.centre + Vec2{c * u - s * v, s * u + c * v};
}

PathState path_state(const Pedestrian& p, double time) {
  const double length = norm(p.to - p.from);
  if (!(length > 0.0)) return {};
  const double leg = length / p.speed;  // one way [s]
  const double cycle = 2.0 * (leg + p.pause);
  // The time into the cycle, which starts walking out from `from`; the phase is walked distance, so past
  // `to` it stood there first.
  double t = std::fmod(p.phase / p.speed, 2.0 * leg);
  if (t < 0.0) t += 2.0 * leg;
  t += t >= leg ? p.pause : 0.0;
  t = std::fmod(t + time, cycle);
  if (t < 0.0) t += cycle;
  PathState state;
  if (t < leg) {
    state.along = t * p.speed;
  } else if (t < leg + p.pause) {
    state.along = length;
    state.outbound = false;
    state.pause_left = leg + p.pause - t;
  } else if (t < 2.0 * leg + p.pause) {
    state.along = length - (t - leg - p.pause) * p.speed;
    state.outbound = false;
  } else {
    state.along = 0.0;
    state.pause_left = cycle - t;
  }
  state.along = std::clamp(state.along, 0.0, length);
  return state;
}

}  // namespace detail

Vec2 position(const Pedestrian& p, double time) {
  const double length = norm(p.to - p.from);
  if (!(length > 0.0)) return p.from;
  return p.from + (detail::path_state(p, time).along / length) * (p.to - p.from);
}

void validate(const CrowdParams& p) {
  detail::require_count("people", p.people, 0, kMaxCrowd);
  detail::require_count("unmapped", p.unmapped, 0, kMaxCrowd);
  detail::require_above("person_radius", p.person_radius, 0.0, kMaxPersonRadius, "m");
  detail::require_above("min_person_speed", p.min_person_speed, 0.0, kMaxPersonSpeed, "m/s");
  detail::require_in("max_person_speed", p.max_person_speed, p.min_person_speed, kMaxPersonSpeed, "m/s");
  detail::require_in("crossing_share", p.crossing_share, 0.0, 1.0);
  detail::require_above("min_path_length", p.min_path_length, 0.0, kMaxCrowdDistance, "m");
  detail::require_in("max_path_length", p.max_path_length, p.min_path_length, kMaxCrowdDistance, "m");
  detail::require_in("max_pause", p.max_pause, 0.0, kMaxPause, "s");
  detail::require_above("min_obstacle_size", p.min_obstacle_size, 0.0, kMaxCrowdObstacleSize, "m");
  detail::require_in("max_obstacle_size", p.max_obstacle_size, p.min_obstacle_size, kMaxCrowdObstacleSize,
                     "m");
  detail::require_in("route_offset", p.route_offset, 0.0, kMaxCrowdObstacleSize, "m");
  detail::require_in("keep_clear", p.keep_clear, 0.0, kMaxCrowdDistance, "m");
  detail::require_in("keep_passable", p.keep_passable, 0.0, kMaxCrowdObstacleSize, "m");
  if (p.reaction != PedestrianReaction::none && p.reaction != PedestrianReaction::social_force)
    detail::fail("reaction", static_cast<int>(p.reaction), "none (0) or social_force (1)");
  validate(p.social);
}

void validate(const SocialForceParams& p) {
  detail::require_above("social.relaxation_time", p.relaxation_time, 0.0, 100.0, "s");
  detail::require_in("social.person_strength", p.person_strength, 0.0, 1000.0, "m/s^2");
  detail::require_above("social.person_range", p.person_range, 0.0, 10.0, "m");
  detail::require_in("social.chair_strength", p.chair_strength, 0.0, 1000.0, "m/s^2");
  detail::require_above("social.chair_range", p.chair_range, 0.0, 10.0, "m");
  detail::require_in("social.wall_strength", p.wall_strength, 0.0, 1000.0, "m/s^2");
  detail::require_above("social.wall_range", p.wall_range, 0.0, 10.0, "m");
  detail::require_in("social.side_step", p.side_step, 0.0, 10.0);
  detail::require_above("social.view_angle", p.view_angle, 0.0, 2.0 * std::numbers::pi, "rad");
  detail::require_in("social.out_of_view_weight", p.out_of_view_weight, 0.0, 1.0);
  detail::require_in("social.max_speed_factor", p.max_speed_factor, 1.0, 10.0);
  detail::require_in("social.chair_notice_range", p.chair_notice_range, 0.0, 1000.0, "m");
  detail::require_in("social.min_reaction_time", p.min_reaction_time, 0.0, 60.0, "s");
  detail::require_in("social.max_reaction_time", p.max_reaction_time, p.min_reaction_time, 60.0, "s");
  detail::require_above("social.arrival_distance", p.arrival_distance, 0.0, 10.0, "m");
  detail::require_above("social.give_up_time", p.give_up_time, 0.0, 3600.0, "s");
  detail::require_above("social.interaction_range", p.interaction_range, 0.0, 100.0, "m");
  detail::require_above("social.time_step", p.time_step, 0.0, 1.0, "s");
}

Crowd make_crowd(const CrowdParams& p, const CollisionMap& map, const std::vector<Vec2>& route) {
  validate(p);
  if (route.empty()) throw InvalidArgument("route: must hold at least one point");
  for (std::size_t i = 0; i < route.size(); ++i) {
    const std::string field = "route[" + std::to_string(i) + "]";
    detail::require_coordinate(field + ".x", route[i].x);
    detail::require_coordinate(field + ".y", route[i].y);
    if (!map.grid().contains(route[i].x, route[i].y))
      throw InvalidArgument(field + " = (" + detail::format_number(route[i].x) + ", " +
                            detail::format_number(route[i].y) + "): must lie on the map");
  }
  const Polyline line(route);
  const Vec2 start = route.front(), goal = route.back();
  auto clear_of_ends = [&](const Shape& shape) {
    return distance_to(shape, start) >= p.keep_clear && distance_to(shape, goal) >= p.keep_clear;
  };
  Draw draw(p.seed);
  Crowd crowd;
  // The map's corners in the world frame bound where a path may be drawn.
  const OccupancyGrid& grid = map.grid();
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const GridPoint c :
       {GridPoint{0.0, 0.0}, GridPoint{static_cast<double>(grid.width()), 0.0},
        GridPoint{0.0, static_cast<double>(grid.height())},
        GridPoint{static_cast<double>(grid.width()), static_cast<double>(grid.height())}}) {
    double x, y;
    grid.to_world(c, x, y);
    min_x = std::min(min_x, x), max_x = std::max(max_x, x);
    min_y = std::min(min_y, y), max_y = std::max(max_y, y);
  }
  for (int i = 0; i < p.people; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
      Pedestrian person;
      person.radius = p.person_radius;
      person.speed = draw.uniform(p.min_person_speed, p.max_person_speed);
      person.crosses_route = draw.unit() < p.crossing_share;
      const double length = draw.uniform(p.min_path_length, p.max_path_length);
      if (person.crosses_route) {
        Vec2 along;
        const Vec2 crossing = line.at(draw.uniform(0.0, line.length()), along);
        // Across the route at 45 to 135 degrees, the crossing a quarter to three quarters along the path.
        const double turn = draw.uniform(0.25, 0.75) * std::numbers::pi;
        const Vec2 d{along.x * std::cos(turn) - along.y * std::sin(turn),
                     along.x * std::sin(turn) + along.y * std::cos(turn)};
        const double before = draw.uniform(0.25, 0.75) * length;
        person.from = crossing - before * d;
        person.to = crossing + (length - before) * d;
        if (route.size() > 1 && !line.crosses(person.from, person.to)) continue;
      } else {
        person.from = {draw.uniform(min_x, max_x), draw.uniform(min_y, max_y)};
        const double heading = draw.uniform(-std::numbers::pi, std::numbers::pi);
        person.to = person.from + length * Vec2{std::cos(heading), std::sin(heading)};
      }
      person.phase = draw.uniform(0.0, 2.0 * length);
      if (p.max_pause > 0.0) person.pause = draw.uniform(0.0, p.max_pause);
      const double reach = p.keep_clear + person.radius;
      if (distance_to_segment(start, person.from, person.to) < reach ||
          distance_to_segment(goal, person.from, person.to) < reach)
        continue;
      if (!segment_free(map, person.from, person.to, person.radius)) continue;
      crowd.people.push_back(person);
      placed = true;
    }
    if (!placed)
      throw InvalidArgument("people = " + std::to_string(p.people) + ": cannot place pedestrian " +
                            std::to_string(i + 1) + " on the map's free space clear of the route's ends");
  }
  for (int i = 0; i < p.unmapped; ++i) {
    bool placed = false;
    int searches = 0;
    for (int attempt = 0; attempt < kAttempts && !placed && searches < kPassageChecks; ++attempt) {
      Vec2 along;
      const Vec2 on_route = line.at(draw.uniform(0.0, line.length()), along);
      const Vec2 normal{-along.y, along.x};
      const Vec2 centre = on_route + draw.uniform(-p.route_offset, p.route_offset) * normal;
      const double size = draw.uniform(p.min_obstacle_size, p.max_obstacle_size);
      Shape shape;
      if (draw.unit() < 0.5)
        shape = Circle{centre, size / 2.0};
      else
        shape = Rectangle{centre, size, draw.uniform(p.min_obstacle_size, p.max_obstacle_size),
                          draw.uniform(0.0, std::numbers::pi)};
      if (!clear_of_ends(shape) || !detail::disc_free(map, centre, shape_radius(shape))) continue;
      if (p.keep_passable > 0.0) {
        ++searches;
        std::vector<Shape> trial = crowd.unmapped;
        trial.push_back(shape);
        if (!passable(map, trial, start, goal, p.keep_passable)) continue;
      }
      crowd.unmapped.push_back(shape);
      placed = true;
    }
    if (!placed)
      throw InvalidArgument("unmapped = " + std::to_string(p.unmapped) + ": cannot place obstacle " +
                            std::to_string(i + 1) + " on free space near the route, clear of its ends" +
                            (p.keep_passable > 0.0 ? ", leaving it passable" : ""));
  }
  if (p.reaction == PedestrianReaction::social_force) {
    crowd.reaction = p.reaction;
    crowd.social = p.social;
    Draw reactions(mix(p.seed) ^ 0x7265616374696f6eull);  // a generator of its own: the draws above stay
    for (Pedestrian& person : crowd.people)
      person.reaction_time = reactions.uniform(p.social.min_reaction_time, p.social.max_reaction_time);
  }
  return crowd;
}

std::vector<Shape> crowd_shapes(const Crowd& crowd, double time) {
  std::vector<Shape> shapes = crowd.unmapped;
  shapes.reserve(crowd.unmapped.size() + crowd.people.size());
  for (const Pedestrian& person : crowd.people)
    shapes.push_back(Circle{position(person, time), person.radius});
  return shapes;
}

double polygon_clearance(const std::vector<Vec2>& polygon, const std::vector<Shape>& shapes, double limit) {
  double best = limit;
  for (const Shape& shape : shapes) {
    if (const auto* circle = std::get_if<Circle>(&shape)) {
      // Cheap rejection: the polygon's first vertex is far enough.
      if (polygon.size() == 1 || !inside(polygon, circle->centre)) {
        double d = INFINITY;
        if (polygon.size() == 1) d = norm(polygon[0] - circle->centre);
        for (std::size_t k = 0; polygon.size() > 1 && k < polygon.size(); ++k)
          d = std::min(d, distance_to_segment(circle->centre, polygon[k], polygon[(k + 1) % polygon.size()]));
        best = std::min(best, std::max(0.0, d - circle->radius));
      } else {
        return 0.0;
      }
    } else {
      best = std::min(best, polygon_distance(polygon, corners(std::get<Rectangle>(shape))));
    }
    if (best <= 0.0) return 0.0;
  }
  return best;
}

void validate(const LidarParams& p) {
  detail::require_count("beams", p.beams, 1, kMaxLidarBeams);
  detail::require_above("field_of_view", p.field_of_view, 0.0, 2.0 * std::numbers::pi, "rad");
  detail::require_above("range_max", p.range_max, 0.0, kMaxLidarRange, "m");
  if (!(p.range_min >= 0.0 && p.range_min < p.range_max))
    detail::fail("range_min", p.range_min, "in [0, range_max) m");
  detail::require_in("range_noise", p.range_noise, 0.0, kMaxLidarNoise, "m");
  detail::require_in("mount.x", p.mount.x, -kMaxFootprintExtent, kMaxFootprintExtent, "m");
  detail::require_in("mount.y", p.mount.y, -kMaxFootprintExtent, kMaxFootprintExtent, "m");
  detail::require_finite("mount.theta", p.mount.theta);
}

double cast_ray(const World& map, const std::vector<Shape>& shapes, Vec2 origin, double angle,
                double range_max) {
  double best = ray_grid(map, origin, angle, range_max);
  const Vec2 d{std::cos(angle), std::sin(angle)};
  for (const Shape& shape : shapes) {
    // Skip what lies beyond the best so far.
    if (norm(shape_centre(shape) - origin) - shape_radius(shape) > std::min(best, range_max)) continue;
    const double t = std::holds_alternative<Circle>(shape) ? ray_circle(origin, d, std::get<Circle>(shape))
                                                           : ray_box(origin, d, std::get<Rectangle>(shape));
    best = std::min(best, t);
  }
  return best <= range_max ? best : INFINITY;
}

RangeScan simulate_scan(const World& map, const Crowd& crowd, const Pose& robot, double time,
                        const LidarParams& params, std::uint64_t scan_index) {
  return simulate_scan_among(map, crowd_shapes(crowd, time), robot, time, params, scan_index);
}

RangeScan simulate_scan_among(const World& map, const std::vector<Shape>& crowd, const Pose& robot,
                              double time, const LidarParams& params, std::uint64_t scan_index) {
  validate(params);
  detail::require_coordinate("robot.x", robot.x);
  detail::require_coordinate("robot.y", robot.y);
  detail::require_finite("robot.theta", robot.theta);
  detail::require_finite("time", time);
  RangeScan scan;
  const Vec2 at = to_world(robot, {params.mount.x, params.mount.y});
  scan.sensor = {at.x, at.y, robot.theta + params.mount.theta};
  scan.time = time;
  scan.range_min = params.range_min;
  scan.range_max = params.range_max;
  scan.angle_min = params.beams > 1 ? -params.field_of_view / 2.0 : 0.0;
  // One beam: any increment will do; RangeScan wants a non-zero one.
  scan.angle_increment = params.beams > 1 ? params.field_of_view / (params.beams - 1) : params.field_of_view;
  // Only the shapes that the laser can reach.
  std::vector<Shape> shapes;
  for (const Shape& shape : crowd)
    if (norm(shape_centre(shape) - at) - shape_radius(shape) <= params.range_max) shapes.push_back(shape);
  Draw noise(mix(params.seed) ^ mix(scan_index + 0x5bd1e995ull));
  scan.ranges.resize(static_cast<std::size_t>(params.beams));
  for (int i = 0; i < params.beams; ++i) {
    const double angle = scan.sensor.theta + scan.angle_min + i * scan.angle_increment;
    double range = cast_ray(map, shapes, at, angle, params.range_max);
    if (params.range_noise > 0.0) {
      const double z =
          noise.gaussian();  // drawn for every beam, so that one beam's draw never moves another's
      if (std::isfinite(range) && range >= params.range_min) {
        range = std::max(params.range_min, range + params.range_noise * z);
        if (range > params.range_max) range = INFINITY;
      }
    }
    scan.ranges[static_cast<std::size_t>(i)] = static_cast<float>(range);
  }
  return scan;
}

}  // namespace tentacles
