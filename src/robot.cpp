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
  for (const Vec2& v : vertices) world.push_back(to_world(pose, v));
  return world;
}

void validate(const Robot& robot) {
  detail::require_positive("robot.track_width", robot.track_width);
  for (std::size_t i = 0; i < robot.footprint.vertices.size(); ++i) {
    detail::require_finite("robot.footprint[" + std::to_string(i) + "].x", robot.footprint.vertices[i].x);
    detail::require_finite("robot.footprint[" + std::to_string(i) + "].y", robot.footprint.vertices[i].y);
  }
  if (!robot.footprint.is_point() && !is_convex_ccw(robot.footprint.vertices))
    throw InvalidArgument("robot.footprint: must be a convex polygon with its vertices counter-clockwise (" +
                          std::to_string(robot.footprint.vertices.size()) + " vertices given)");
}

Footprint rectangle_footprint(double length, double width, double axle_from_centre) {
  detail::require_positive("footprint length", length);
  detail::require_positive("footprint width", width);
  const double front = length / 2.0 - axle_from_centre, back = -length / 2.0 - axle_from_centre;
  const double side = width / 2.0;
  return {{{back, -side}, {front, -side}, {front, side}, {back, side}}};
}

Robot norma() {
  return {"norma", rectangle_footprint(0.915, 0.635), 0.54};
}

Robot point_robot() {
  return {"point", {}, 0.54};
}

}  // namespace tentacles
