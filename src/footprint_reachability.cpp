#include "tentacles/footprint_reachability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <unordered_set>

#include "check.hpp"
#include "tentacles/angles.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/route.hpp"

namespace tentacles {

std::string_view to_string(Reachability verdict) {
  switch (verdict) {
    case Reachability::reachable:
      return "reachable";
    case Reachability::unreachable:
      return "unreachable";
    case Reachability::unknown:
      break;
  }
  return "unknown";
}

void validate(const ReachabilityParams& params) {
  detail::require_in("position_step", params.position_step, 0.005, 1.0, "m");
  detail::require_count("headings", params.headings, 8, 1440);
  detail::require_in("goal_radius", params.goal_radius, 0.0, 100.0, "m");
  if (params.goal_heading) detail::require_finite("goal_heading", *params.goal_heading);
  detail::require_in("heading_tolerance", params.heading_tolerance, 0.0, kPi, "rad");
  detail::require_in("sweep_margin", params.sweep_margin, 0.0005, 0.05, "m");
  detail::require_count("max_states", static_cast<double>(params.max_states), 1, 4e9);
}

Footprint shrink(const Footprint& footprint, double margin) {
  detail::require_non_negative("margin", margin);
  if (footprint.is_point() || margin == 0.0) return footprint;
  const std::vector<Vec2>& outline = footprint.vertices;
  std::vector<Vec2> polygon = outline;
  // The erosion of a convex polygon is the intersection of its edges' half-planes, each pushed in: clip by
  // each in turn (Sutherland-Hodgman).
  for (std::size_t e = 0; e < outline.size() && !polygon.empty(); ++e) {
    const Vec2 a = outline[e], b = outline[(e + 1) % outline.size()];
    const Vec2 edge = b - a;
    const Vec2 inward = (1.0 / norm(edge)) * Vec2{-edge.y, edge.x};  // left of a counter-clockwise edge
    auto inside = [&](Vec2 p) { return dot(inward, p - a) - margin; };
    std::vector<Vec2> clipped;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const Vec2 p = polygon[k], q = polygon[(k + 1) % polygon.size()];
      const double sp = inside(p), sq = inside(q);
      if (sp >= 0.0) clipped.push_back(p);
      if ((sp >= 0.0) != (sq >= 0.0)) clipped.push_back(p + (sp / (sp - sq)) * (q - p));
    }
    polygon = std::move(clipped);
  }
  // Dropping a vertex of a convex polygon leaves a part of it, so the result stays inside the erosion: drop
  // those that would make it not strictly convex.
  bool dropped = true;
  while (dropped && polygon.size() >= 3) {
    dropped = false;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      const Vec2 prev = polygon[(k + polygon.size() - 1) % polygon.size()];
      const Vec2 next = polygon[(k + 1) % polygon.size()];
      const Vec2 u = polygon[k] - prev, v = next - polygon[k];
      if (u.x * v.y - u.y * v.x <= 1e-12 || norm(u) <= 1e-9) {
        polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(k));
        dropped = true;
        break;
      }
    }
  }
  Footprint shrunk;
  if (polygon.size() >= 3) shrunk.vertices = std::move(polygon);
  return shrunk;
}

double relaxation_margin(const ReachabilityParams& params, double circumscribed_radius) {
  const double heading_step = 2.0 * kPi / params.headings;
  return params.position_step * std::sqrt(0.5) + 2.0 * circumscribed_radius * std::sin(heading_step / 4.0);
}

namespace {

Robot robot_with(const Footprint& footprint) {
  Robot robot;
  robot.name = "footprint";
  robot.footprint = footprint;
  return robot;
}

// The lattice over the map's extent: poses (x0 + i·step, y0 + j·step, k·2π/headings).
struct Lattice {
  double x0 = 0.0, y0 = 0.0, step = 0.0, heading_step = 0.0;
  int nx = 0, ny = 0, headings = 0;

  Lattice(const OccupancyGrid& grid, const ReachabilityParams& params)
      : step(params.position_step), heading_step(2.0 * kPi / params.headings), headings(params.headings) {
    double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY;
    for (const GridPoint corner :
         {GridPoint{0.0, 0.0}, GridPoint{1.0 * grid.width(), 0.0}, GridPoint{0.0, 1.0 * grid.height()},
          GridPoint{1.0 * grid.width(), 1.0 * grid.height()}}) {
      double x = 0.0, y = 0.0;
      grid.to_world(corner, x, y);
      x_min = std::min(x_min, x), x_max = std::max(x_max, x);
      y_min = std::min(y_min, y), y_max = std::max(y_max, y);
    }
    x0 = x_min, y0 = y_min;
    // One beyond the far edge, so that every point of the map lies within step / 2 of a lattice point in x
    // and in y.
    const double cells_x = std::floor((x_max - x_min) / step) + 2.0;
    const double cells_y = std::floor((y_max - y_min) / step) + 2.0;
    detail::require_at_most("lattice states", cells_x * cells_y * headings, kMaxReachabilityStates,
                            "(the map's extent / position_step)^2 x headings; take a coarser lattice");
    nx = static_cast<int>(cells_x), ny = static_cast<int>(cells_y);
  }
  std::int64_t size() const { return static_cast<std::int64_t>(nx) * ny * headings; }
  std::int64_t index(int i, int j, int k) const { return (static_cast<std::int64_t>(k) * ny + j) * nx + i; }
  double heading(int k) const { return wrap_angle(k * heading_step); }
  int nearest_heading(double theta) const {
    const int k = static_cast<int>(std::lround(wrap_angle(theta) / heading_step));
    return ((k % headings) + headings) % headings;
  }
  int nearest_i(double x) const {
    return std::clamp(static_cast<int>(std::lround((x - x0) / step)), 0, nx - 1);
  }
  int nearest_j(double y) const {
    return std::clamp(static_cast<int>(std::lround((y - y0) / step)), 0, ny - 1);
  }
  Pose pose(int i, int j, int k) const { return {x0 + i * step, y0 + j * step, heading(k)}; }
};

bool heading_reached(const ReachabilityParams& params, double theta, double slack) {
  return !params.goal_heading ||
         std::abs(wrap_angle(theta - *params.goal_heading)) <= params.heading_tolerance + slack;
}

void require_inputs(const CollisionMap& map, const Footprint& footprint, const Pose& start, Vec2 goal,
                    const ReachabilityParams& params) {
  validate(params);
  validate(robot_with(footprint));
  detail::require_coordinate("start.x", start.x);
  detail::require_coordinate("start.y", start.y);
  detail::require_finite("start.theta", start.theta);
  detail::require_coordinate("goal.x", goal.x);
  detail::require_coordinate("goal.y", goal.y);
  if (!map.grid().contains(goal.x, goal.y))
    throw InvalidArgument("goal = (" + detail::format_number(goal.x) + ", " + detail::format_number(goal.y) +
                          "): must lie on the map");
}

// One motion of the path search from a pose: a straight drive, a turn on the spot or an arc, `fraction` of
// the way along it.
struct Motion {
  double length = 0.0;  // signed arc length [m]; 0 for a turn on the spot
  double turn = 0.0;    // signed heading change [rad]

  Pose at(const Pose& from, double fraction) const {
    const double s = fraction * length, dtheta = fraction * turn;
    if (length == 0.0) return {from.x, from.y, from.theta + dtheta};
    if (turn == 0.0)
      return {from.x + s * std::cos(from.theta), from.y + s * std::sin(from.theta), from.theta};
    const double curvature = turn / length, theta = from.theta + dtheta;
    return {from.x + (std::sin(theta) - std::sin(from.theta)) / curvature,
            from.y - (std::cos(theta) - std::cos(from.theta)) / curvature, theta};
  }
  // The longest way any point within `radius` of the axle midpoint travels along it [m].
  double travel(double radius) const { return std::abs(length) + radius * std::abs(turn); }
};

}  // namespace

RelaxedSearch relaxed_reachability(std::shared_ptr<const CollisionMap> map, const Footprint& footprint,
                                   const Pose& start, Vec2 goal, const ReachabilityParams& params) {
  require_inputs(*map, footprint, start, goal, params);
  const Lattice lattice(map->grid(), params);
  RelaxedSearch result;
  result.margin = relaxation_margin(params, footprint.circumscribed_radius());
  const Footprint shrunk = shrink(footprint, result.margin);
  const int si = lattice.nearest_i(start.x), sj = lattice.nearest_j(start.y),
            sk = lattice.nearest_heading(start.theta);
  result.closest = lattice.pose(si, sj, sk);
  result.closest_distance = std::hypot(result.closest.x - goal.x, result.closest.y - goal.y);
  // Nothing left of the footprint (the lattice is too coarse for it): the relaxation blocks nothing, so it
  // proves nothing.
  if (!footprint.is_point() && shrunk.is_point()) {
    result.goal_reached = true;
    return result;
  }
  const CollisionChecker checker(map, robot_with(shrunk));
  const double radius = shrunk.circumscribed_radius();
  const double goal_slack = params.position_step * std::sqrt(0.5);
  enum : std::uint8_t { unseen = 0, free = 1, blocked = 2 };
  std::vector<std::uint8_t> state(static_cast<std::size_t>(lattice.size()), unseen);
  // Best first by the inscribed disc's route to the goal, so that a reachable goal is found early; the
  // order does not matter to the proof, which visits every connected pose before it claims anything.
  const RouteField route(map, goal, RouteParams{inscribed_radius(footprint), 0.0, 0.5});
  using Entry = std::pair<double, std::int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto visit = [&](int i, int j, int k) {
    const Pose pose = lattice.pose(i, j, k);
    ++result.states;
    const double distance = std::hypot(pose.x - goal.x, pose.y - goal.y);
    if (distance < result.closest_distance) result.closest = pose, result.closest_distance = distance;
    if (distance <= params.goal_radius + goal_slack &&
        heading_reached(params, pose.theta, lattice.heading_step / 2))
      result.goal_reached = true;
    const double to_go = route.cost_to_go({pose.x, pose.y});
    open.push({std::isfinite(to_go) ? to_go : 1e3 + distance, lattice.index(i, j, k)});
  };
  // The start's own lattice pose is free for the shrunk footprint when the start is free: should rounding
  // say otherwise, nothing is proven.
  if (checker.check_pose(lattice.pose(si, sj, sk)) != Elimination::none) return result;
  state[static_cast<std::size_t>(lattice.index(si, sj, sk))] = free;
  visit(si, sj, sk);
  while (!open.empty() && !result.goal_reached) {
    if (result.states >= params.max_states) return result;
    const std::int64_t at = open.top().second;
    open.pop();
    const int i = static_cast<int>(at % lattice.nx);
    const int j = static_cast<int>((at / lattice.nx) % lattice.ny);
    const int k = static_cast<int>(at / (static_cast<std::int64_t>(lattice.nx) * lattice.ny));
    // A neighbour whose footprint points all lie within the clearance of this one's is free without a check.
    const double clearance = checker.clearance(lattice.pose(i, j, k));
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          const int ni = i + di, nj = j + dj, nk = (k + dk + lattice.headings) % lattice.headings;
          if (ni < 0 || nj < 0 || ni >= lattice.nx || nj >= lattice.ny) continue;
          std::uint8_t& s = state[static_cast<std::size_t>(lattice.index(ni, nj, nk))];
          if (s != unseen) continue;
          const double moved = lattice.step * std::hypot(di, dj) +
                               2.0 * radius * std::sin(std::abs(dk) * lattice.heading_step / 2.0);
          const bool is_free =
              clearance > moved || checker.check_pose(lattice.pose(ni, nj, nk)) == Elimination::none;
          s = is_free ? free : blocked;
          if (is_free) visit(ni, nj, nk);
        }
  }
  result.exhausted = !result.goal_reached;
  return result;
}

FootprintPath find_footprint_path(std::shared_ptr<const CollisionMap> map, const Footprint& footprint,
                                  const Pose& start, Vec2 goal, const ReachabilityParams& params) {
  require_inputs(*map, footprint, start, goal, params);
  FootprintPath result;
  const CollisionChecker bare(map, robot_with(footprint));
  if (bare.check_pose(start) != Elimination::none) return result;
  const CollisionChecker grown(map, robot_with(inflate(footprint, params.sweep_margin)));
  const Lattice lattice(map->grid(), params);
  const double radius = footprint.circumscribed_radius();
  // Guided by the shortest route of the inscribed disc, which the footprint cannot beat: a cell-centre
  // path, so only a guide, never a bound.
  const RouteField route(map, goal, RouteParams{inscribed_radius(footprint), 0.0, 0.5});
  auto to_go = [&](const Pose& pose) {
    const double cost = route.cost_to_go({pose.x, pose.y});
    const double straight = std::hypot(pose.x - goal.x, pose.y - goal.y);
    return std::max(0.0, (std::isfinite(cost) ? cost : 1e3 + straight) - params.goal_radius);
  };
  // Long enough that a straight drive always leaves its cell.
  const double length = 1.5 * params.position_step;

  struct Node {
    Pose pose;
    int heading = 0;  // the lattice heading it is kept at
    int parent = -1;
    double cost = 0.0;       // driven length plus the turns' arcs at the circumscribed radius [m]
    int8_t grown_free = -1;  // whether the footprint grown by sweep_margin is free there (-1: not known)
  };
  std::vector<Node> nodes;
  // One pose kept a cell of the heading's own frame: `position_step` along the heading, a quarter of it
  // across. Cells of the map's frame would let the first pose in each cell (often one turned on the spot
  // from a neighbouring heading) shadow the poses that creep sideways while they drive, which a chair
  // needs to line up in a narrow corridor.
  struct Cell {
    std::int64_t along, across;
    int heading;
    bool operator==(const Cell&) const = default;
  };
  struct CellHash {
    std::size_t operator()(const Cell& c) const {
      return std::hash<std::int64_t>()(c.along * 1000003 + c.across * 7919 + c.heading);
    }
  };
  std::unordered_set<Cell, CellHash> kept;
  auto cell_of = [&](const Pose& pose, int heading) {
    const double theta = lattice.heading(heading);
    const double along = pose.x * std::cos(theta) + pose.y * std::sin(theta);
    const double across = -pose.x * std::sin(theta) + pose.y * std::cos(theta);
    return Cell{static_cast<std::int64_t>(std::floor(along / params.position_step)),
                static_cast<std::int64_t>(std::floor(across / (0.25 * params.position_step))), heading};
  };
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto keep = [&](const Pose& pose, int heading, int parent, double cost, int8_t grown_free) {
    if (!kept.insert(cell_of(pose, heading)).second) return false;
    ++result.states;
    const double distance = std::hypot(pose.x - goal.x, pose.y - goal.y);
    if (nodes.empty() || distance < result.closest_distance) result.closest = pose, result.closest_distance = distance;
    nodes.push_back({pose, heading, parent, cost, grown_free});
    open.push({cost + 2.0 * to_go(pose), static_cast<int>(nodes.size()) - 1});
    return true;
  };
  keep(start, lattice.nearest_heading(start.theta), -1, 0.0, -1);
  int reached = -1;
  while (!open.empty() && reached < 0) {
    if (result.states >= params.max_states) return result;
    const int at = open.top().second;
    open.pop();
    const Node node = nodes[static_cast<std::size_t>(at)];
    if (std::hypot(node.pose.x - goal.x, node.pose.y - goal.y) <= params.goal_radius &&
        heading_reached(params, node.pose.theta, 0.0)) {
      reached = at;
      break;
    }
    const double clearance = bare.clearance(node.pose);
    // Forward and backward: straight, and the arcs to either neighbouring heading; the turns on the spot.
    static constexpr std::array<std::pair<int, int>, 8> kMotions{
        {{1, 0}, {-1, 0}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}, {0, 1}, {0, -1}}};
    for (const auto& [direction, turn] : kMotions) {
      const int heading = (node.heading + turn + lattice.headings) % lattice.headings;
      Motion motion;
      motion.length = direction * length;
      if (turn != 0) motion.turn = wrap_angle(lattice.heading(heading) - node.pose.theta);
      Pose end = motion.at(node.pose, 1.0);
      if (motion.turn != 0.0) end.theta = lattice.heading(heading);
      if (kept.count(cell_of(end, heading))) continue;
      const double travel = motion.travel(radius);
      int8_t end_grown_free = -1;
      if (!(clearance > travel)) {
        // Samples no more than 2·sweep_margin of travel apart, each with the grown footprint: every pose
        // between two of them lies inside the grown footprints at its two ends.
        Node& from = nodes[static_cast<std::size_t>(at)];
        if (from.grown_free < 0) from.grown_free = grown.check_pose(from.pose) == Elimination::none;
        if (!from.grown_free) continue;
        const int samples = std::max(1, static_cast<int>(std::ceil(travel / (2.0 * params.sweep_margin))));
        bool free = true;
        for (int n = 1; n <= samples && free; ++n)
          free = grown.check_pose(n == samples ? end : motion.at(node.pose, 1.0 * n / samples)) ==
                 Elimination::none;
        if (!free) continue;
        end_grown_free = 1;
      }
      keep(end, heading, at, node.cost + travel, end_grown_free);
    }
  }
  result.exhausted = open.empty() && reached < 0;
  if (reached < 0) return result;
  result.found = true;
  for (int n = reached; n >= 0; n = nodes[static_cast<std::size_t>(n)].parent)
    result.poses.push_back(nodes[static_cast<std::size_t>(n)].pose);
  std::reverse(result.poses.begin(), result.poses.end());
  return result;
}

ReachabilityResult footprint_reachability(std::shared_ptr<const CollisionMap> map, const Footprint& footprint,
                                          const Pose& start, Vec2 goal, const ReachabilityParams& params) {
  require_inputs(*map, footprint, start, goal, params);
  ReachabilityResult result;
  const CollisionChecker checker(map, robot_with(footprint));
  if (checker.check_pose(start) != Elimination::none) {
    result.reason = "the footprint at the start collides";
    return result;
  }
  // The relaxed search first: it costs a byte a state and proves the unreachable ones without a path
  // search, which would search every pose it reaches before it gave up.
  result.relaxed = relaxed_reachability(map, footprint, start, goal, params);
  if (result.relaxed.exhausted) {
    result.verdict = Reachability::unreachable;
    result.reason = "no lattice chain of the footprint shrunk by " +
                    detail::format_number(result.relaxed.margin) + " m reaches the goal; nearest " +
                    detail::format_number(result.relaxed.closest_distance) + " m from it";
    return result;
  }
  if (!result.relaxed.goal_reached) {
    result.reason = "the relaxed search gave up after " + std::to_string(result.relaxed.states) + " states";
    return result;
  }
  result.path = find_footprint_path(map, footprint, start, goal, params);
  if (!result.path.found) {
    result.reason = result.path.exhausted
                        ? "the relaxation reaches the goal, the path search found no path"
                        : "the path search gave up after " + std::to_string(result.path.states) + " states";
    return result;
  }
  result.verdict = Reachability::reachable;
  result.tightest_clearance = INFINITY;
  for (const Pose& pose : result.path.poses) {
    const double c = footprint_clearance(checker, pose, 1.0);
    if (c < result.tightest_clearance) result.tightest_clearance = c, result.tightest = pose;
  }
  result.reason = "a path of " + std::to_string(result.path.poses.size() - 1) + " swept motions";
  return result;
}

}  // namespace tentacles
