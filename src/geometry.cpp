#include "tentacles/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace tentacles {

double norm(Vec2 a) {
  return std::hypot(a.x, a.y);
}

Vec2 to_world(const Pose& pose, Vec2 body) {
  return PlacedPose(pose).to_world(body);
}

std::vector<Vec2> corners(const Rectangle& r) {
  const Pose pose{r.centre.x, r.centre.y, r.yaw};
  const double hx = r.length / 2.0, hy = r.width / 2.0;
  return {to_world(pose, {-hx, -hy}), to_world(pose, {hx, -hy}), to_world(pose, {hx, hy}),
          to_world(pose, {-hx, hy})};
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double length_squared = dot(ab, ab);
  const double t = length_squared > 0.0 ? std::clamp(dot(p - a, ab) / length_squared, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * ab));
}

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  auto orientation = [](Vec2 p, Vec2 q, Vec2 r) {
    const double value = cross(q - p, r - p);
    return (value > 0.0) - (value < 0.0);
  };
  auto on_segment = [](Vec2 p, Vec2 q, Vec2 r) {  // r collinear with p-q: is it between them?
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a),
            o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

bool violates(const Boundary& boundary, const std::vector<Vec2>& polygon) {
  const double side_sign = boundary.drivable == DrivableSide::left ? 1.0 : -1.0;
  for (std::size_t i = 0; i + 1 < boundary.points.size(); ++i) {
    const Vec2 a = boundary.points[i], b = boundary.points[i + 1];
    const Vec2 ab = b - a;
    const double length_squared = dot(ab, ab);
    for (const Vec2& v : polygon) {
      const double t = dot(v - a, ab) / length_squared;
      if (t >= 0.0 && t <= 1.0 && side_sign * cross(ab, v - a) <= 0.0) return true;
    }
    for (std::size_t k = 0; polygon.size() > 1 && k < polygon.size(); ++k)
      if (segments_intersect(a, b, polygon[k], polygon[(k + 1) % polygon.size()])) return true;
  }
  return false;
}

double distance_to(const Boundary& boundary, Vec2 point) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < boundary.points.size(); ++i)
    best = std::min(best, distance_to_segment(point, boundary.points[i], boundary.points[i + 1]));
  return best;
}

bool is_convex_ccw(const std::vector<Vec2>& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = polygon[i], b = polygon[(i + 1) % n], c = polygon[(i + 2) % n];
    if (cross(b - a, c - b) <= 0.0) return false;
  }
  return true;
}

}  // namespace tentacles
