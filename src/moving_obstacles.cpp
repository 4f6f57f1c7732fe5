#include "tentacles/moving_obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <tuple>

#include "check.hpp"
#include "tentacles/planner.hpp"

namespace tentacles {

void validate(const TrackerParams& p) {
  detail::require_above("tracker.cluster_gap", p.cluster_gap, 0.0, 10.0, "m");
  detail::require_count("tracker.min_cluster_points", p.min_cluster_points, 1, 100000);
  detail::require_above("tracker.max_cluster_size", p.max_cluster_size, 0.0, 100.0, "m");
  detail::require_in("tracker.static_margin", p.static_margin, 0.0, 10.0, "m");
  detail::require_above("tracker.gate", p.gate, 0.0, 10.0, "m");
  detail::require_above("tracker.measurement_noise", p.measurement_noise, 0.0, 10.0, "m");
  detail::require_above("tracker.acceleration_noise", p.acceleration_noise, 0.0, 100.0, "m^2/s^3");
  detail::require_above("tracker.max_speed", p.max_speed, 0.0, 50.0, "m/s");
  detail::require_in("tracker.drop_time", p.drop_time, 0.0, 60.0, "s");
  detail::require_count("tracker.confirm_scans", p.confirm_scans, 1, 1000);
  detail::require_above("tracker.min_radius", p.min_radius, 0.0, 10.0, "m");
}

void validate(const PredictionParams& p) {
  detail::require_in("prediction.clearance", p.clearance, 0.0, 10.0, "m");
  detail::require_above("prediction.horizon", p.horizon, 0.0, 60.0, "s");
  detail::require_in("prediction.time_margin", p.time_margin, 0.0, 10.0, "s");
  detail::require_in("prediction.spread_sigmas", p.spread_sigmas, 0.0, 10.0);
  detail::require_in("prediction.min_speed", p.min_speed, 0.0, 50.0, "m/s");
  detail::require_in("prediction.sample_spacing", p.sample_spacing, 0.005, 1.0, "m");
}

double Track::spread(double ahead) const {
  const double t = std::max(0.0, ahead);
  return std::sqrt(position_variance) + t * std::sqrt(velocity_variance) +
         std::sqrt(acceleration_noise * t * t * t / 3.0);
}

namespace {

bool near_static_obstacle(const CollisionMap& map, Vec2 point, double margin) {
  const OccupancyGrid& grid = map.grid();
  const GridPoint g = grid.to_grid(point.x, point.y);
  const double m = margin / grid.resolution();  // [cells]
  const double x0 = std::floor(g.x - m), x1 = std::floor(g.x + m);
  const double y0 = std::floor(g.y - m), y1 = std::floor(g.y + m);
  if (x1 < 0.0 || y1 < 0.0 || x0 >= grid.width() || y0 >= grid.height()) return false;
  const int i0 = static_cast<int>(std::max(0.0, x0)), i1 = static_cast<int>(std::min(grid.width() - 1.0, x1));
  const int j0 = static_cast<int>(std::max(0.0, y0)),
            j1 = static_cast<int>(std::min(grid.height() - 1.0, y1));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      if (!map.obstacle(i, j)) continue;
      // The point's distance to the cell's square, in cells.
      const double dx = std::max({0.0, i - g.x, g.x - (i + 1.0)});
      const double dy = std::max({0.0, j - g.y, g.y - (j + 1.0)});
      if (dx * dx + dy * dy <= m * m) return true;
    }
  return false;
}

ReturnCluster make_cluster(const std::vector<Vec2>& points) {
  Vec2 sum{0.0, 0.0};
  for (const Vec2& p : points) sum = sum + p;
  ReturnCluster cluster;
  cluster.points = static_cast<int>(points.size());
  cluster.centre = (1.0 / static_cast<double>(points.size())) * sum;
  double radius = 0.0;
  for (const Vec2& p : points) radius = std::max(radius, norm(p - cluster.centre));
  cluster.radius = radius;
  return cluster;
}

}  // namespace

std::vector<ReturnCluster> cluster_returns(const RangeScan& scan, const CollisionMap* static_map,
                                           const TrackerParams& params) {
  validate(scan);
  validate(params);
  // The runs of neighbouring returns: their end points, and their first and last beams.
  struct Run {
    std::vector<Vec2> points;
    std::size_t first = 0, last = 0;
    bool occluded = false;
  };
  const std::size_t n = scan.ranges.size();
  auto valid = [&](std::size_t i) {
    return scan.ranges[i] >= scan.range_min && scan.ranges[i] <= scan.range_max;
  };
  std::vector<Run> runs(1);
  for (std::size_t i = 0; i < n; ++i) {
    std::optional<Vec2> point;
    if (valid(i)) {
      const double range = scan.ranges[i];
      const double heading =
          scan.sensor.theta + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
      point = Vec2{scan.sensor.x + range * std::cos(heading), scan.sensor.y + range * std::sin(heading)};
      if (static_map && near_static_obstacle(*static_map, *point, params.static_margin)) point.reset();
    }
    if (!runs.back().points.empty() &&
        (!point || norm(*point - runs.back().points.back()) > params.cluster_gap))
      runs.emplace_back();
    if (point) {
      if (runs.back().points.empty()) runs.back().first = i;
      runs.back().last = i;
      runs.back().points.push_back(*point);
    }
  }
  if (runs.back().points.empty()) runs.pop_back();
  // A run whose neighbouring beam returns nearer (by more than the gap) is partly hidden behind that.
  const double turn = std::abs(scan.angle_increment) * static_cast<double>(n);
  const bool all_round = turn >= 2.0 * std::numbers::pi - 1e-9;
  auto nearer = [&](std::size_t beam, std::size_t neighbour) {
    return valid(neighbour) && scan.ranges[neighbour] < scan.ranges[beam] - params.cluster_gap;
  };
  for (Run& run : runs) {
    if (run.first > 0 || all_round) run.occluded |= nearer(run.first, (run.first + n - 1) % n);
    if (run.last + 1 < n || all_round) run.occluded |= nearer(run.last, (run.last + 1) % n);
  }
  // A scan all round continues from its last beam to its first: a thing seen across that seam is one.
  if (runs.size() > 1 && all_round && runs.front().first == 0 && runs.back().last == n - 1 &&
      norm(runs.front().points.front() - runs.back().points.back()) <= params.cluster_gap) {
    Run& front = runs.front();
    front.points.insert(front.points.begin(), runs.back().points.begin(), runs.back().points.end());
    front.occluded = runs.back().occluded || nearer(front.last, (front.last + 1) % n) ||
                     nearer(runs.back().first, (runs.back().first + n - 1) % n);
    runs.pop_back();
  }
  std::vector<ReturnCluster> clusters;
  for (const Run& run : runs) {
    if (static_cast<int>(run.points.size()) < params.min_cluster_points) continue;
    ReturnCluster cluster = make_cluster(run.points);
    // The smallest radius bounds the disc reported, not the spread of what was seen.
    if (2.0 * cluster.radius > params.max_cluster_size) continue;
    cluster.radius = std::max(cluster.radius, params.min_radius);
    cluster.occluded = run.occluded;
    clusters.push_back(cluster);
  }
  return clusters;
}

MovingObstacleTracker::MovingObstacleTracker(std::shared_ptr<const CollisionMap> static_map,
                                             TrackerParams params)
    : static_(std::move(static_map)), params_(params), time_(-std::numeric_limits<double>::infinity()) {
  validate(params_);
}

void MovingObstacleTracker::update(const RangeScan& scan) {
  validate(scan);
  if (scan.time < time_)
    throw InvalidArgument("scan.time = " + detail::format_number(scan.time) +
                          ": must not be before the tracker's latest scan, at " +
                          detail::format_number(time_) + " s");
  clusters_ = cluster_returns(scan, static_.get(), params_);
  time_ = scan.time;

  // Gated nearest neighbour: every pair within the gate, nearest first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Vec2 predicted = tracks_[t].at(scan.time);
    for (std::size_t c = 0; c < clusters_.size(); ++c) {
      const double d = norm(clusters_[c].centre - predicted);
      if (d <= params_.gate) pairs.emplace_back(d, t, c);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> track_taken(tracks_.size(), 0), cluster_taken(clusters_.size(), 0);
  const double r = params_.measurement_noise * params_.measurement_noise, q = params_.acceleration_noise;
  for (const auto& [d, t, c] : pairs) {
    if (track_taken[t] || cluster_taken[c]) continue;
    track_taken[t] = cluster_taken[c] = 1;
    Track& track = tracks_[t];
    track.seen = scan.time;
    // Partly hidden, the cluster's centre is not the thing's: it tells only that the track goes on.
    if (clusters_[c].occluded) continue;
    // Predict to the scan, then update with the cluster's centre: the same gains on both axes.
    const double dt = scan.time - track.time;
    track.position = track.at(scan.time);
    const double a = track.position_variance + 2.0 * dt * track.covariance +
                     dt * dt * track.velocity_variance + q * dt * dt * dt / 3.0;
    const double b = track.covariance + dt * track.velocity_variance + q * dt * dt / 2.0;
    const double v = track.velocity_variance + q * dt;
    const double s = a + r;
    const Vec2 innovation = clusters_[c].centre - track.position;
    track.position = track.position + (a / s) * innovation;
    track.velocity = track.velocity + (b / s) * innovation;
    track.position_variance = a * r / s;
    track.covariance = b * r / s;
    track.velocity_variance = v - b * b / s;
    const double speed = norm(track.velocity);
    if (speed > params_.max_speed) track.velocity = (params_.max_speed / speed) * track.velocity;
    track.radius = clusters_[c].radius;
    track.time = scan.time;
    ++track.scans;
  }
  // What was not seen for drop_time goes; what was seen and is no track starts one.
  tracks_.erase(
      std::remove_if(tracks_.begin(), tracks_.end(),
                     [&](const Track& track) { return scan.time - track.seen > params_.drop_time; }),
      tracks_.end());
  for (std::size_t c = 0; c < clusters_.size(); ++c) {
    if (cluster_taken[c]) continue;
    Track track;
    track.id = next_id_++;
    track.position = clusters_[c].centre;
    track.velocity = {0.0, 0.0};
    track.radius = clusters_[c].radius;
    track.time = track.born = track.seen = scan.time;
    track.scans = 1;
    track.position_variance = r;
    track.velocity_variance = params_.max_speed * params_.max_speed;
    track.acceleration_noise = q;
    tracks_.push_back(track);
  }
}

std::vector<Track> MovingObstacleTracker::moving(double min_speed) const {
  std::vector<Track> moving;
  for (const Track& track : tracks_)
    if (track.scans >= params_.confirm_scans && norm(track.velocity) >= min_speed) moving.push_back(track);
  return moving;
}

namespace {

bool inside_convex(const std::vector<Vec2>& polygon, Vec2 p) {
  for (std::size_t k = 0; k < polygon.size(); ++k)
    if (cross(polygon[(k + 1) % polygon.size()] - polygon[k], p - polygon[k]) < 0.0) return false;
  return true;
}

}  // namespace

double polygon_segment_distance(const std::vector<Vec2>& polygon, Vec2 a, Vec2 b) {
  if (polygon.size() == 1) return distance_to_segment(polygon[0], a, b);
  if (inside_convex(polygon, a) || inside_convex(polygon, b)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 c = polygon[k], d = polygon[(k + 1) % polygon.size()];
    if (segments_intersect(a, b, c, d)) return 0.0;
    best = std::min({best, distance_to_segment(a, c, d), distance_to_segment(b, c, d),
                     distance_to_segment(c, a, b), distance_to_segment(d, a, b)});
  }
  return best;
}

PredictedContact::PredictedContact(std::vector<Track> tracks, double tracks_time, double start_time,
                                   PredictionParams params)
    : tracks_(std::move(tracks)), tracks_time_(tracks_time), start_time_(start_time), params_(params) {
  validate(params_);
  detail::require_finite("tracks_time", tracks_time_);
  detail::require_finite("start_time", start_time_);
  if (start_time_ < tracks_time_)
    throw InvalidArgument("start_time = " + detail::format_number(start_time_) +
                          ": must not be before tracks_time, " + detail::format_number(tracks_time_) + " s");
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    const std::string field = "tracks[" + std::to_string(i) + "]";
    detail::require_coordinate(field + ".position.x", t.position.x);
    detail::require_coordinate(field + ".position.y", t.position.y);
    detail::require_in(field + ".velocity.x", t.velocity.x, -50.0, 50.0, "m/s");
    detail::require_in(field + ".velocity.y", t.velocity.y, -50.0, 50.0, "m/s");
    detail::require_in(field + ".radius", t.radius, 0.0, 100.0, "m");
    detail::require_finite(field + ".time", t.time);
    for (double variance : {t.position_variance, t.velocity_variance, t.acceleration_noise})
      detail::require_non_negative(field + " variances", variance);
  }
}

std::vector<EliminationReason> PredictedContact::reasons() const {
  return {{std::string(kReason), "in the way of a moving obstacle"}};
}

PrerequisiteVerdict PredictedContact::check(const StepContext& context, const CandidateView& candidate,
                                            StepWork&) const {
  return check_tentacle(*candidate.tentacle, candidate.length, context.planner->checker().robot().footprint,
                        context.planner->config());
}

PrerequisiteVerdict PredictedContact::check_tentacle(const Tentacle& tentacle, double length,
                                                     const Footprint& footprint,
                                                     const PlannerConfig& config) const {
  if (tracks_.empty()) return {};
  const double total_length = tentacle.length();
  length = std::clamp(length, 0.0, total_length);
  // Where the chair is when: along the profile up to `length`, then braking at the speed it has there.
  const double end_time = tentacle.time_at(length);
  const double v = std::max(0.0, tentacle.speed_at_time(end_time));
  const double braking = v > 0.0 ? stopping_distance(config, v) : 0.0;
  const double a = config.braking_deceleration;
  const double before_braking = v * config.braking_latency;
  const double braked = a > 0.0 ? v * v / (2.0 * a) : 0.0;
  auto time_at = [&](double s) {
    if (s <= length) return start_time_ + tentacle.time_at(s);
    const double x = s - length;
    double t = 0.0;
    if (a <= 0.0 || x <= before_braking)
      t = x / v;
    else if (x <= before_braking + braked)
      t = config.braking_latency + (v - std::sqrt(std::max(0.0, v * v - 2.0 * a * (x - before_braking)))) / a;
    else  // at rest on the stop margin
      t = config.braking_latency + v / a;
    return start_time_ + end_time + t;
  };
  const double reach = length + braking;
  const double h = params_.sample_spacing / 2.0;
  const double moved = h * (1.0 + footprint.circumscribed_radius() * tentacle.max_curvature());
  const double last_time = tracks_time_ + params_.horizon;
  const double circumscribed = footprint.circumscribed_radius();
  const std::vector<TentacleSample> samples =
      tentacle.sample(params_.sample_spacing, std::min(reach, total_length), SampleSpacing::exact);
  auto blocked = [&](double s, const Pose& pose) {
    const double from = std::max(tracks_time_, time_at(std::max(0.0, s - h)) - params_.time_margin);
    const double to = std::min(last_time, time_at(std::min(reach, s + h)) + params_.time_margin);
    if (!(from <= to)) return false;
    std::vector<Vec2> outline;
    for (const Track& track : tracks_) {
      const Vec2 p = track.at(from), q = track.at(to);
      const double needed =
          track.radius + params_.spread_sigmas * track.spread(to - track.time) + params_.clearance + moved;
      if (distance_to_segment({pose.x, pose.y}, p, q) - circumscribed > needed) continue;
      if (outline.empty()) outline = footprint.at(pose);
      if (polygon_segment_distance(outline, p, q) <= needed) return true;
    }
    return false;
  };
  for (const TentacleSample& sample : samples) {
    if (time_at(std::max(0.0, sample.arc_length - h)) - params_.time_margin > last_time) return {};
    if (blocked(sample.arc_length, sample.state.pose)) return {kReason, sample.arc_length};
  }
  // Braking beyond the tentacle's end: standing at it, still moving for the braking's time.
  const Pose end = tentacle.end().pose;
  for (double s = total_length + params_.sample_spacing; s < reach + params_.sample_spacing;
       s += params_.sample_spacing) {
    const double at = std::min(s, reach);
    if (time_at(std::max(0.0, at - h)) - params_.time_margin > last_time) return {};
    if (blocked(at, end)) return {kReason, total_length};
  }
  return {};
}

}  // namespace tentacles
