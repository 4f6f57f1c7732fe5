#include "tentacles/crowd_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "check.hpp"
#include "crowd_internal.hpp"

namespace tentacles {

namespace {

// The point of a convex counter-clockwise polygon (or a single point) nearest to `p`: `p` when inside.
Vec2 nearest_on_polygon(const std::vector<Vec2>& polygon, Vec2 p) {
  if (polygon.size() == 1) return polygon[0];
  bool inside = polygon.size() >= 3;
  Vec2 best = polygon[0];
  double best_distance = INFINITY;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 a = polygon[k], b = polygon[(k + 1) % polygon.size()];
    if (cross(b - a, p - a) < 0.0) inside = false;
    const Vec2 ab = b - a;
    const double squared = dot(ab, ab);
    const double t = squared > 0.0 ? std::clamp(dot(p - a, ab) / squared, 0.0, 1.0) : 0.0;
    const Vec2 q = a + t * ab;
    const double d = norm(p - q);
    if (d < best_distance) best_distance = d, best = q;
  }
  return inside ? p : best;
}

// Whether `towards` (not zero) lies within half the view angle of `facing` (a unit vector).
bool in_view(Vec2 facing, Vec2 towards, double view_angle) {
  return dot(facing, towards) >= norm(towards) * std::cos(0.5 * view_angle);
}

}  // namespace

CrowdSimulation::CrowdSimulation(const Crowd& crowd, const CollisionMap& walls, double time)
    : crowd_(crowd), walls_(&walls), time_(time), previous_time_(time) {
  detail::require_finite("time", time);
  validate(crowd_.social);
  for (const Pedestrian& person : crowd_.people) {
    const detail::PathState path = detail::path_state(person, time);
    PedestrianState state;
    state.position = position(person, time);
    const Vec2 way = person.to - person.from;
    const double length = norm(way);
    if (length > 0.0) state.facing = (path.outbound ? 1.0 : -1.0) / length * way;
    state.outbound = path.outbound;
    state.pause_left = path.pause_left;
    if (path.pause_left <= 0.0) state.velocity = person.speed * state.facing;
    states_.push_back(state);
  }
  for (const PedestrianState& state : states_) previous_.push_back(state.position);
}

double CrowdSimulation::speed_bound() const {
  double fastest = 0.0;
  for (const Pedestrian& person : crowd_.people) fastest = std::max(fastest, person.speed);
  return crowd_.social.max_speed_factor * fastest;
}

std::vector<Shape> CrowdSimulation::shapes(double time) const {
  std::vector<Shape> shapes = crowd_.unmapped;
  shapes.reserve(crowd_.unmapped.size() + states_.size());
  const double span = time_ - previous_time_;
  const double f = span > 0.0 ? std::clamp((time - previous_time_) / span, 0.0, 1.0) : 1.0;
  for (std::size_t i = 0; i < states_.size(); ++i)
    shapes.push_back(
        Circle{previous_[i] + f * (states_[i].position - previous_[i]), crowd_.people[i].radius});
  return shapes;
}

Vec2 CrowdSimulation::force(std::size_t i, const std::vector<Vec2>& chair, double time) {
  const SocialForceParams& p = crowd_.social;
  const Pedestrian& person = crowd_.people[i];
  PedestrianState& me = states_[i];
  const Vec2 target = me.outbound ? person.to : person.from;
  Vec2 desired{0.0, 0.0};
  if (me.pause_left <= 0.0) {
    const Vec2 way = target - me.position;
    const double distance = norm(way);
    if (distance > 0.0) {
      me.facing = (1.0 / distance) * way;
      desired = person.speed * me.facing;
    }
  }
  Vec2 f = (1.0 / p.relaxation_time) * (desired - me.velocity);
  // A push of `strength` exp(-gap / range) away from the point `from`; from in front, partly to the right.
  const Vec2 right{me.facing.y, -me.facing.x};
  auto push = [&](Vec2 from, double gap, double strength, double range, double weight) {
    const Vec2 away = me.position - from;
    const double distance = norm(away);
    if (!(distance > 0.0) || weight <= 0.0) return;
    const double size = weight * strength * std::exp(-gap / range) / distance;
    f = f + size * away;
    if (dot(away, me.facing) < 0.0) {
      const Vec2 across =
          dot(Vec2{-away.y, away.x}, right) >= 0.0 ? Vec2{-away.y, away.x} : Vec2{away.y, -away.x};
      f = f + (p.side_step * size) * across;
    }
  };
  for (std::size_t j = 0; j < states_.size(); ++j) {
    if (j == i) continue;
    const Vec2 other = states_[j].position;
    const double distance = norm(other - me.position);
    if (distance > p.interaction_range || !(distance > 0.0)) continue;
    const double weight = in_view(me.facing, other - me.position, p.view_angle) ? 1.0 : p.out_of_view_weight;
    push(other, distance - person.radius - crowd_.people[j].radius, p.person_strength, p.person_range,
         weight);
  }
  for (const Shape& shape : crowd_.unmapped) {
    const Vec2 q = detail::nearest_point(shape, me.position);
    const double distance = norm(me.position - q);
    if (distance <= p.interaction_range)
      push(q, distance - person.radius, p.wall_strength, p.wall_range, 1.0);
  }
  // The nearest obstacle cell's square, searched in the window that the distance field says holds it.
  const OccupancyGrid& grid = walls_->grid();
  const double resolution = grid.resolution();
  const GridPoint g = grid.to_grid(me.position.x, me.position.y);
  const int cx = static_cast<int>(std::floor(g.x)), cy = static_cast<int>(std::floor(g.y));
  if (grid.contains_cell(cx, cy)) {
    // Beyond ten of the walls' ranges their push is below 5e-5 of its strength: not worth the search.
    const double wall_reach = std::min(p.interaction_range, person.radius + 10.0 * p.wall_range);
    const double range_cells = wall_reach / resolution;
    const double field = walls_->distance_field().cells(cx, cy);
    if (field <= range_cells + 1.0) {
      const int r = static_cast<int>(std::ceil(field)) + 2;
      double best = INFINITY;
      GridPoint nearest{};
      for (int y = std::max(0, cy - r); y <= std::min(grid.height() - 1, cy + r); ++y)
        for (int x = std::max(0, cx - r); x <= std::min(grid.width() - 1, cx + r); ++x) {
          if (!walls_->obstacle(x, y)) continue;
          const GridPoint q{std::clamp(g.x, double(x), x + 1.0), std::clamp(g.y, double(y), y + 1.0)};
          const double d = std::hypot(q.x - g.x, q.y - g.y);
          if (d < best) best = d, nearest = q;
        }
      if (best * resolution <= wall_reach) {
        Vec2 q;
        grid.to_world(nearest, q.x, q.y);
        push(q, best * resolution - person.radius, p.wall_strength, p.wall_range, 1.0);
      }
    }
  }
  // The chair, only once noticed: in view, within the notice range, for the reaction time.
  if (!chair.empty()) {
    const Vec2 q = nearest_on_polygon(chair, me.position);
    const double distance = norm(me.position - q);
    const bool seen = distance <= p.chair_notice_range &&
                      (distance == 0.0 || in_view(me.facing, q - me.position, p.view_angle));
    if (!seen)
      me.noticed = INFINITY;
    else if (me.noticed == INFINITY)
      me.noticed = time;
    if (seen && time - me.noticed >= person.reaction_time)
      push(q, distance - person.radius, p.chair_strength, p.chair_range, 1.0);
  }
  return f;
}

void CrowdSimulation::step(double duration, const std::vector<Vec2>& chair) {
  detail::require_in("duration", duration, 0.0, 10.0, "s");
  for (std::size_t k = 0; k < chair.size(); ++k) {
    detail::require_coordinate("chair[" + std::to_string(k) + "].x", chair[k].x);
    detail::require_coordinate("chair[" + std::to_string(k) + "].y", chair[k].y);
  }
  for (std::size_t i = 0; i < states_.size(); ++i) previous_[i] = states_[i].position;
  previous_time_ = time_;
  const SocialForceParams& p = crowd_.social;
  const int pieces = std::max(1, static_cast<int>(std::ceil(duration / p.time_step - 1e-9)));
  const double h = duration / pieces;
  std::vector<Vec2> forces(states_.size());
  for (int piece = 0; piece < pieces; ++piece) {
    const double now = previous_time_ + piece * h;
    // Turning back at a path's end, then standing there.
    for (std::size_t i = 0; i < states_.size(); ++i) {
      PedestrianState& me = states_[i];
      const Pedestrian& person = crowd_.people[i];
      if (me.pause_left <= 0.0 &&
          norm((me.outbound ? person.to : person.from) - me.position) <= p.arrival_distance) {
        me.outbound = !me.outbound;
        me.pause_left = person.pause;
        me.held_up = 0.0;
      } else if (me.held_up >= p.give_up_time) {
        me.outbound = !me.outbound;
        me.held_up = 0.0;
      }
    }
    for (std::size_t i = 0; i < states_.size(); ++i) forces[i] = force(i, chair, now);
    for (std::size_t i = 0; i < states_.size(); ++i) {
      PedestrianState& me = states_[i];
      const Pedestrian& person = crowd_.people[i];
      Vec2 v = me.velocity + h * forces[i];
      const double cap = p.max_speed_factor * person.speed, speed = norm(v);
      if (speed > cap) v = (cap / speed) * v;
      const Vec2 from = me.position, to = from + h * v;
      if (detail::disc_free(*walls_, to, person.radius)) {
        me.position = to;
      } else if (detail::disc_free(*walls_, {to.x, from.y}, person.radius)) {
        me.position = {to.x, from.y};
        v.y = 0.0;
      } else if (detail::disc_free(*walls_, {from.x, to.y}, person.radius)) {
        me.position = {from.x, to.y};
        v.x = 0.0;
      } else {
        v = {0.0, 0.0};
      }
      me.velocity = v;
      me.held_up = me.pause_left <= 0.0 && norm(v) < 0.2 * person.speed ? me.held_up + h : 0.0;
      // What the steps' round-off leaves of a pause ends it.
      me.pause_left = me.pause_left - h > 1e-9 * h ? me.pause_left - h : 0.0;
    }
  }
  time_ = previous_time_ + duration;
}

}  // namespace tentacles
