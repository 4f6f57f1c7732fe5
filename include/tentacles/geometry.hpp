#pragma once

#include <cmath>
#include <variant>
#include <vector>

#include "tentacles/state.hpp"

namespace tentacles {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
inline Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
inline Vec2 operator*(double s, Vec2 a) {
  return {s * a.x, s * a.y};
}
inline double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
double norm(Vec2 a);

/// A point given in a pose's body frame, expressed in the world frame.
Vec2 to_world(const Pose& pose, Vec2 body);

/// A pose with its heading's cosine and sine taken once, to place many body points: to_world(body) is
/// tentacles::to_world(pose, body), bit for bit.
struct PlacedPose {
  explicit PlacedPose(const Pose& pose)
      : x(pose.x), y(pose.y), c(std::cos(pose.theta)), s(std::sin(pose.theta)) {}
  Vec2 to_world(Vec2 body) const { return {x + c * body.x - s * body.y, y + s * body.x + c * body.y}; }
  double x, y, c, s;
};

/// A disc obstacle.
struct Circle {
  Vec2 centre;
  double radius = 1.0;  // [m]
};

/// A rectangle obstacle, rotated by `yaw` about its centre.
struct Rectangle {
  Vec2 centre;
  double length = 1.0;  // side along the rectangle's own x axis [m]
  double width = 1.0;   // side along its own y axis [m]
  double yaw = 0.0;     // [rad]
};

using Shape = std::variant<Circle, Rectangle>;

/// The corners of a rectangle, counter-clockwise.
std::vector<Vec2> corners(const Rectangle& rectangle);

/// Which side of a boundary the robot may drive on, looking from its first point toward its last.
enum class DrivableSide { left, right };

/// A boundary line (spec §6): a polyline the robot must not touch or cross. A road has two, a sidewalk one.
struct Boundary {
  std::vector<Vec2> points;  // at least two
  DrivableSide drivable = DrivableSide::left;
};

/// True when the convex polygon `polygon` (counter-clockwise, or a single point) touches or crosses the
/// boundary, or lies on its forbidden side (a vertex that projects onto a segment and lies strictly beyond
/// it).
bool violates(const Boundary& boundary, const std::vector<Vec2>& polygon);

/// The least distance from a point to a boundary polyline [m].
double distance_to(const Boundary& boundary, Vec2 point);

/// True when the segments [a, b] and [c, d] share a point.
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// Exact distance from a point to a segment.
double distance_to_segment(Vec2 p, Vec2 a, Vec2 b);

/// True when the convex polygon (counter-clockwise, ≥ 3 vertices) is convex and wound counter-clockwise.
bool is_convex_ccw(const std::vector<Vec2>& polygon);

}  // namespace tentacles
