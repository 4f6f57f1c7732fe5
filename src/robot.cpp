#include "tentacles/robot.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"

namespace tentacles {

double Footprint::circumscribed_radius() const {
  double radius = 0.0;
  for (const Vec2& v : vertices) radius = std::max(radius, norm(v));
  return radius;
}

std::vector<Vec2> Footprint::at(const Pose& pose) const {
  if (vertices.empty()) return {{pose.x, pose.y}};
  std::vector<Vec2> world;
  world.reserve(vertices.size());
  const PlacedPose placed(pose);
  for (const Vec2& v : vertices) world.push_back(placed.to_world(v));
  return world;
}

namespace {

void validate_footprint(const Footprint& footprint, const std::string& name) {
  const std::size_t n = footprint.vertices.size();
  if (n != 0 && !(n >= 3 && n <= static_cast<std::size_t>(kMaxFootprintVertices)))
    detail::fail(name + " vertices", static_cast<double>(n),
                 "0 (a point robot) or in 3.." + std::to_string(kMaxFootprintVertices));
  for (std::size_t i = 0; i < n; ++i) {
    const std::string field = name + "[" + std::to_string(i) + "]";
    detail::require_in(field + ".x", footprint.vertices[i].x, -kMaxFootprintExtent, kMaxFootprintExtent, "m");
    detail::require_in(field + ".y", footprint.vertices[i].y, -kMaxFootprintExtent, kMaxFootprintExtent, "m");
  }
  if (!footprint.is_point() && !is_convex_ccw(footprint.vertices))
    throw InvalidArgument(name + ": must be a convex polygon with its vertices counter-clockwise (" +
                          std::to_string(n) + " vertices given)");
}

}  // namespace

void validate(const Robot& robot) {
  detail::require_in("robot.track_width", robot.track_width, kMinTrackWidth, kMaxTrackWidth, "m");
  detail::require_in("robot.top_speed", robot.top_speed, 0.0, kMaxTopSpeed, "m/s");
  detail::require_in("robot.rotational_acceleration", robot.rotational_acceleration,
                     kMinRotationalAcceleration, kMaxRotationalAcceleration, "rad/s^2");
  validate_footprint(robot.footprint, "robot.footprint");
}

Footprint rectangle_footprint(double length, double width, double axle_from_centre) {
  detail::require_above("footprint length", length, 0.0, 2.0 * kMaxFootprintExtent, "m");
  detail::require_above("footprint width", width, 0.0, 2.0 * kMaxFootprintExtent, "m");
  detail::require_in("axle_from_centre", axle_from_centre, -kMaxFootprintExtent, kMaxFootprintExtent, "m");
  const double front = length / 2.0 - axle_from_centre, back = -length / 2.0 - axle_from_centre;
  const double side = width / 2.0;
  return {{{back, -side}, {front, -side}, {front, side}, {back, side}}};
}

Footprint inflate(const Footprint& footprint, double margin) {
  validate_footprint(footprint, "footprint");
  detail::require_in("margin", margin, 0.0, kMaxFootprintExtent, "m");
  if (margin == 0.0) return footprint;
  if (footprint.is_point()) return rectangle_footprint(2.0 * margin, 2.0 * margin);
  const auto& v = footprint.vertices;
  const std::size_t n = v.size();
  std::vector<Vec2> normals(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 e = v[(k + 1) % n] - v[k];
    normals[k] = (1.0 / norm(e)) * Vec2{e.y, -e.x};  // outward for counter-clockwise vertices
  }
  Footprint grown;
  for (std::size_t k = 0; k < n; ++k) {
    // Vertex k where the offset lines of edges k-1 and k meet: n_a·p = n_a·v_k + m and n_b·p = n_b·v_k + m.
    const Vec2 a = normals[(k + n - 1) % n], b = normals[k];
    const double det = a.x * b.y - a.y * b.x;
    const double ra = dot(a, v[k]) + margin, rb = dot(b, v[k]) + margin;
    grown.vertices.push_back({(ra * b.y - rb * a.y) / det, (a.x * rb - b.x * ra) / det});
  }
  return grown;
}

Robot padded_robot(const Robot& robot, double margin) {
  detail::require_in("footprint_margin", margin, 0.0, kMaxFootprintMargin, "m");
  validate(robot);
  if (margin == 0.0) return robot;
  Robot out = robot;
  out.footprint = inflate(robot.footprint, margin);
  return out;
}

Robot norma() {
  constexpr double kC300TopSpeed = 7.0 / 3.6;  // 7 km/h [m/s]
  Robot robot;
  robot.name = "norma";
  robot.footprint = rectangle_footprint(0.915, 0.635);
  robot.track_width = 0.54;
  robot.top_speed = kC300TopSpeed;
  return robot;
}

Robot simulated_norma() {
  Robot robot = norma();
  robot.name = "simulated-norma";
  robot.top_speed = 0.0;
  return robot;
}

Robot jackal() {
  Robot robot;
  robot.name = "jackal";
  robot.footprint = rectangle_footprint(0.42, 0.33);
  robot.track_width = 0.37559;
  robot.top_speed = 2.0;
  robot.rotational_acceleration = 1.0;
  return robot;
}

Robot point_robot() {
  Robot robot;
  robot.name = "point";
  robot.top_speed = 0.0;
  return robot;
}

}  // namespace tentacles
