#include "tentacles/deviation.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "check.hpp"

namespace tentacles {

namespace {

// The planned path as short chords in a uniform hash grid, for nearest-point queries.
class PolylineIndex {
 public:
  PolylineIndex(std::vector<Vec2> points, double cell) : points_(std::move(points)), cell_(cell) {
    for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
      const Vec2 a = points_[i], b = points_[i + 1];
      const long x0 = key(std::min(a.x, b.x)), x1 = key(std::max(a.x, b.x));
      const long y0 = key(std::min(a.y, b.y)), y1 = key(std::max(a.y, b.y));
      for (long y = y0; y <= y1; ++y)
        for (long x = x0; x <= x1; ++x) cells_[pack(x, y)].push_back(i);
    }
  }

  /// The exact distance to the polyline, searching rings of cells outward until no nearer chord can exist, or
  /// every chord when that is cheaper than the next ring (a point far from the path).
  double distance(Vec2 p) const {
    if (points_.size() == 1) return norm(p - points_[0]);
    const long cx = key(p.x), cy = key(p.y);
    double best = INFINITY;
    auto visit = [&](long x, long y) {
      const auto it = cells_.find(pack(x, y));
      if (it == cells_.end()) return;
      for (std::size_t i : it->second)
        best = std::min(best, distance_to_segment(p, points_[i], points_[i + 1]));
    };
    const double chords = static_cast<double>(points_.size() - 1);
    double cells_visited = 0.0;
    for (long ring = 0;; ++ring) {
      cells_visited += ring == 0 ? 1.0 : 8.0 * static_cast<double>(ring);
      if (ring == 0) {
        visit(cx, cy);
      } else if (cells_visited > chords) {
        for (std::size_t i = 0; i + 1 < points_.size(); ++i)
          best = std::min(best, distance_to_segment(p, points_[i], points_[i + 1]));
        return best;
      } else {
        // The ring's border: its top and bottom rows, then the columns between them.
        for (long x = cx - ring; x <= cx + ring; ++x) visit(x, cy - ring), visit(x, cy + ring);
        for (long y = cy - ring + 1; y <= cy + ring - 1; ++y) visit(cx - ring, y), visit(cx + ring, y);
      }
      // Every chord not yet seen lies at least `ring` whole cells away.
      if (best <= static_cast<double>(ring) * cell_) return best;
    }
  }

 private:
  // Clamped (no position in range comes near it), so that the conversion stays defined.
  long key(double v) const { return static_cast<long>(std::clamp(std::floor(v / cell_), -1e15, 1e15)); }
  static std::int64_t pack(long x, long y) {
    return (static_cast<std::int64_t>(x) << 32) ^ (y & 0xffffffffL);
  }

  std::vector<Vec2> points_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

}  // namespace

Deviation measure_deviation(const PlanResult& plan, const MotionState& start, const Execution& execution) {
  Deviation d;
  std::vector<Vec2> planned;
  for (const PathPoint& p : path_points(plan, start, 0.02)) planned.push_back({p.x, p.y});
  const PolylineIndex index(planned, 1.0);
  const double end = plan.duration();
  double sum_aligned = 0.0, sum_cross = 0.0;
  for (const TrajectoryPoint& point : execution.ticks) {
    if (point.time > end + 1e-9) break;
    const MotionState planned_now = planned_state_at(plan, start, point.time);
    const double aligned = std::hypot(planned_now.pose.x - point.pose.x, planned_now.pose.y - point.pose.y);
    const double cross = index.distance({point.pose.x, point.pose.y});
    d.time_aligned.push_back(aligned);
    d.cross_track.push_back(cross);
    d.max_time_aligned = std::max(d.max_time_aligned, aligned);
    d.max_cross_track = std::max(d.max_cross_track, cross);
    sum_aligned += aligned * aligned;
    sum_cross += cross * cross;
  }
  if (!d.time_aligned.empty()) {
    d.rms_time_aligned = std::sqrt(sum_aligned / static_cast<double>(d.time_aligned.size()));
    d.rms_cross_track = std::sqrt(sum_cross / static_cast<double>(d.cross_track.size()));
  }
  return d;
}

}  // namespace tentacles
