#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/geometry.hpp"
#include "tentacles/planner_config.hpp"
#include "tentacles/prerequisites.hpp"
#include "tentacles/range_scan.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/tentacle.hpp"

namespace tentacles {

// Issue 14 point 3: what moves, followed from scan to scan and predicted, so that the planner keeps clear of
// where a person will be rather than of where the last scan saw them.

/// How MovingObstacleTracker clusters a scan's returns and follows the clusters.
struct TrackerParams {
  // Two returns of neighbouring beams farther apart than this belong to different clusters [m], in (0, 10].
  double cluster_gap = 0.25;
  // A cluster of fewer returns is noise, not tracked, in 1..100000.
  int min_cluster_points = 3;
  // A cluster whose disc (ReturnCluster, before min_radius) is wider than this (a wall that the map does not
  // hold, a row of chairs) is not followed as one thing [m], in (0, 100].
  double max_cluster_size = 1.2;
  // A return within this of a static obstacle cell's square is the map's, and breaks clusters [m], in [0,
  // 10].
  double static_margin = 0.15;
  // A cluster is the same thing as a track when its centre lies within this of the track's prediction for
  // the scan's time; nearest pairs first (gated nearest neighbour) [m], in (0, 10].
  double gate = 0.6;
  // The standard deviation of a cluster's centre as a measurement of the thing's position [m], in (0, 10].
  double measurement_noise = 0.05;
  // The spectral density q of the white acceleration of the constant-velocity model: over dt the velocity's
  // variance grows by q dt [m²/s³], in (0, 100].
  double acceleration_noise = 1.0;
  // The standard deviation of a new track's velocity (nothing is known yet of where it goes) [m/s], in
  // (0, 50]; and the speed that every estimate is capped at.
  double max_speed = 2.5;
  // A track not seen again for longer than this is dropped [s], in [0, 60].
  double drop_time = 0.5;
  // A track is confirmed, and its velocity worth reporting, after this many scans that saw it, in 1..1000.
  int confirm_scans = 3;
  // A track's disc is at least this large, whatever few returns its cluster had [m], in (0, 10].
  double min_radius = 0.2;
};

/// Throws InvalidArgument naming the field (`tracker.gate = 0: must be in (0, 10] m`).
void validate(const TrackerParams& params);

/// A thing that the scans saw, estimated by a constant-velocity Kalman filter (the same filter on x and y:
/// one covariance serves both).
struct Track {
  int id = 0;
  Vec2 position;       // at `time` [m]
  Vec2 velocity;       // [m/s]
  double radius = 0.;  // of a disc that holds the returns of its latest cluster [m]
  double time = 0.0;   // of the latest scan that updated it [s]
  double born = 0.0;   // of the first [s]
  double seen = 0.0;   // of the latest that saw it, hidden in part or not [s]
  int scans = 0;       // that updated it
  // The filter's covariance of one axis: position, position-velocity, velocity [m², m²/s, m²/s²].
  double position_variance = 0.0, covariance = 0.0, velocity_variance = 0.0;
  double acceleration_noise = 0.0;  // q of the filter that made it [m²/s³]

  /// The predicted centre at `at` [s].
  Vec2 at(double at) const { return position + (at - time) * velocity; }
  /// A bound on the standard deviation of that prediction on each axis, `ahead` = at - time >= 0 seconds on:
  /// sqrt(P_pp) + ahead sqrt(P_vv) + sqrt(q ahead³ / 3), which is at least the filter's predicted standard
  /// deviation (|P_pv| <= sqrt(P_pp P_vv)) and grows with `ahead`.
  double spread(double ahead) const;
  double age() const { return time - born; }
};

/// One cluster of a scan's returns: the centroid of its end points and the smallest radius about it that
/// holds them all.
struct ReturnCluster {
  Vec2 centre;
  double radius = 0.0;  // [m]
  int points = 0;
  // A beam beside it returned nearer, by more than cluster_gap: it is partly hidden, its centroid not the
  // thing's centre.
  bool occluded = false;
};

/// Issue 14 point 3: the moving obstacles among a laser's returns, followed from scan to scan.
///
/// Each update(): the returns (range in [range_min, range_max]) that no static obstacle explains (none
/// within static_margin of a static obstacle cell) are split into clusters along the beams: a cluster
/// ends at a beam without such a return, or where two neighbouring returns lie more than cluster_gap apart
/// (a scan whose beams span a full turn goes on from its last beam to its first).
/// Clusters of at least min_cluster_points returns, at most max_cluster_size across, are associated with the
/// tracks by gated nearest neighbour (every track-cluster pair whose distance, the track predicted to the
/// scan's time, is within the gate, nearest first, each track and cluster at most once). An associated
/// track's filter is predicted to the scan and updated with the cluster's centre, unless the cluster is
/// occluded (the track is only seen then); its speed is capped at max_speed. A cluster left over starts a
/// track at rest with velocity deviation max_speed. A track left over is kept as it was (its prediction
/// coasts) until drop_time has passed since it was last seen.
///
/// Cost of update(): one look at the static map per return (a square of static_margin), then with c
/// clusters and k tracks, c k distances and a sort of the pairs within the gate. Not thread-safe; tracks()
/// returns a copy-free view until the next update().
class MovingObstacleTracker {
 public:
  /// `static_map` may be null (nothing is static). Validates the params.
  explicit MovingObstacleTracker(std::shared_ptr<const CollisionMap> static_map, TrackerParams params = {});

  /// Takes one scan. Validates it (validate(RangeScan)); throws InvalidArgument naming scan.time when it is
  /// older than the latest scan taken.
  void update(const RangeScan& scan);

  /// Every track, confirmed or not, in the order they were started.
  const std::vector<Track>& tracks() const { return tracks_; }
  /// The confirmed tracks (confirm_scans) whose speed is at least `min_speed` [m/s].
  std::vector<Track> moving(double min_speed) const;
  /// The clusters of the latest scan.
  const std::vector<ReturnCluster>& clusters() const { return clusters_; }
  const TrackerParams& params() const { return params_; }
  /// The latest scan's time; -infinity before the first [s].
  double time() const { return time_; }

 private:
  bool explained_by_map(Vec2 point) const;

  std::shared_ptr<const CollisionMap> static_;
  TrackerParams params_;
  double time_;
  int next_id_ = 0;
  std::vector<Track> tracks_;
  std::vector<ReturnCluster> clusters_;
};

/// The clusters of one scan, as MovingObstacleTracker::update() finds them (`static_map` may be null).
std::vector<ReturnCluster> cluster_returns(const RangeScan& scan, const CollisionMap* static_map,
                                           const TrackerParams& params);

/// How PredictedContact keeps the candidates clear of the tracks' predictions.
struct PredictionParams {
  // The least distance kept between the footprint and each track's predicted disc [m], in [0, 10].
  double clearance = 0.1;
  // How far ahead the tracks are trusted: nothing is checked beyond this many seconds after the tracks'
  // time [s], in (0, 60].
  double horizon = 3.0;
  // The chair may be at a point of its candidate this much earlier or later than the candidate's speed
  // profile says (a start from rest, the latency, a slower set after a stop): each sample is checked
  // against the track's disc swept over that window [s], in [0, 10].
  double time_margin = 0.3;
  // The disc's radius grows by this many of the track's spread() at the window's end [-], in [0, 10].
  double spread_sigmas = 2.0;
  // Tracks slower than this are left to the live layer, which holds them as they are [m/s], in [0, 50].
  double min_speed = 0.2;
  // Between the samples along the candidate [m], in [0.005, 1].
  double sample_spacing = 0.05;
};

/// Throws InvalidArgument naming the field (`prediction.horizon = 0: must be in (0, 60] s`).
void validate(const PredictionParams& params);

/// The distance from a convex polygon (counter-clockwise, 3 or more vertices, or a single point) to the
/// segment from `a` to `b` (a point when they are equal) [m]: 0 when they touch or overlap.
double polygon_segment_distance(const std::vector<Vec2>& polygon, Vec2 a, Vec2 b);

/// Issue 14 point 3, beyond the thesis: a candidate must keep clear of where each tracked moving obstacle
/// will be while the chair drives it. The chair is at arc length s of the candidate at start_time +
/// time_at(s) (its speed profile: v_k, or the speed transient); beyond the candidate's counted length L it
/// brakes along the tentacle for stopping_distance() at the speed it has there, at the config's
/// braking_deceleration (constant speed when that is 0), and stands at the tentacle's end if that comes
/// first. Along [0, L + braking], every sample_spacing metres (s_i), the footprint at s_i must lie more than
/// radius + spread_sigmas spread(t_hi - track time) + clearance + δ from the segment that the track's centre
/// sweeps over [t(s_i - h) - time_margin, t(s_i + h) + time_margin] (h half a spacing, the window cut to
/// [tracks' time, tracks' time + horizon]; a sample whose window is empty is not checked), δ = h (1 + R
/// κ_max) bounding how far the footprint moves within h of s_i (R its circumscribed radius). So a candidate
/// that passes keeps, at every s and every time within time_margin of t(s) up to the horizon, more than
/// radius + spread_sigmas spread + clearance between its footprint and each track's centre: what
/// tests/test_moving_obstacles.cpp checks by brute force. "predicted_contact" at the first failing s.
///
/// Holds the tracks of one planning cycle (immutable): build one a cycle, and give it to the cycle's
/// planner with Planner::with_prerequisite(). Cost: per candidate, per sample, one footprint placed and,
/// per track whose disc the footprint's circumscribed circle comes near, one polygon-segment distance.
class PredictedContact final : public Prerequisite {
 public:
  static constexpr std::string_view kReason = "predicted_contact";
  /// `tracks` as MovingObstacleTracker::moving() gives them (all at one time or not: each is predicted from
  /// its own); `tracks_time`: the time the horizon counts from (the scan's) [s]; `start_time`: when the
  /// step's candidates start, the time of the state the planner plans from [s], at least tracks_time.
  /// Validates.
  PredictedContact(std::vector<Track> tracks, double tracks_time, double start_time,
                   PredictionParams params = {});

  std::string_view name() const override { return "predicted_contact"; }
  SelectionStage stage() const override { return SelectionStage::prerequisite; }
  std::vector<EliminationReason> reasons() const override;
  PrerequisiteVerdict check(const StepContext& context, const CandidateView& candidate,
                            StepWork& work) const override;
  /// The same check of `tentacle` up to `length` (in [0, its length]) for `robot`'s footprint under
  /// `config`'s braking: what a session's commitment or veto can ask of a tentacle that is no candidate.
  PrerequisiteVerdict check_tentacle(const Tentacle& tentacle, double length, const Footprint& footprint,
                                     const PlannerConfig& config) const;

  const std::vector<Track>& tracks() const { return tracks_; }
  const PredictionParams& params() const { return params_; }

 private:
  std::vector<Track> tracks_;
  double tracks_time_, start_time_;
  PredictionParams params_;
};

}  // namespace tentacles
