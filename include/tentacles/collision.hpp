#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "tentacles/distance_field.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/tentacle.hpp"
#include "tentacles/world.hpp"

namespace tentacles {

class LiveObstacleLayer;

/// Why the prerequisite selection eliminated a tentacle (spec §6), or `none` when it survived.
/// The planner's tally names them by to_string(): "obstacle", "boundary", "off_map" (and "feasible" for
/// none).
enum class Elimination : std::uint8_t { none = 0, obstacle = 1, boundary = 2, off_map = 3 };
std::string_view to_string(Elimination reason);

/// A world prepared for collision checks: the obstacle mask (a bit a cell) and its distance field (2 bytes a
/// cell). Building it costs a pass over the grid; do it once per map, then share it (it is immutable) among
/// checkers and threads.
class CollisionMap {
 public:
  /// Validates the world (see validate(World)).
  explicit CollisionMap(std::shared_ptr<const World> world);

  const World& world() const { return *world_; }
  const OccupancyGrid& grid() const { return world_->grid; }
  /// Whether cell (x, y), which must be on the grid, is an obstacle.
  bool obstacle(int x, int y) const {
    const std::size_t word = static_cast<std::size_t>(y) * words_per_row_ + (static_cast<unsigned>(x) >> 6);
    return (mask_[word] >> (x & 63)) & 1u;
  }
  /// Whether any of the cells x0..x1 (inclusive, x0 <= x1, both on the grid) of row y is an obstacle.
  bool obstacle_in_row(int y, int x0, int x1) const;
  const DistanceField& distance_field() const { return distance_; }

 private:
  // Issue 14 point 1: the live layer keeps a merged mask and field up to date in place and hands out copies.
  friend class LiveObstacleLayer;
  CollisionMap() = default;

  std::shared_ptr<const World> world_;
  std::size_t words_per_row_ = 0;
  std::vector<std::uint64_t> mask_;  // row by row, cell x of a row in bit x % 64 of word x / 64
  DistanceField distance_;
};

/// Issue 14 point 1: throws InvalidArgument naming the first field of `given` that differs from `expected`
/// (`map.resolution = 0.1: must be 0.05 m/cell, as the planner's map (the same grid)`).
void require_same_grid(const GridInfo& given, const GridInfo& expected);

/// How the sweep along a tentacle is checked. Both give the same answer on the same sample lattice; `fast`
/// skips the samples that the distance field, the map edge and the boundaries prove free.
enum class CheckMode { fast, reference };

struct SweepResult {
  Elimination reason = Elimination::none;
  double arc_length = 0.0;  // where the first failing sample lies; the checked length when none failed [m]
  int samples = 0;          // samples on the lattice, at most kMaxSweepSamples
  int exact_checks = 0;     // samples checked cell by cell
  int visited = 0;  // samples the sweep stepped to (exact checks plus those proven free by a certificate)
  // Beyond the thesis (issue 13 point 3, partial tentacles): the last sample before the first failing one,
  // 0 when the first sample fails; the checked length when none failed [m]. A sweep of the same tentacle up
  // to it checks the same samples and passes.
  double free_length = 0.0;
};

/// Beyond the thesis (issue 13 point 5): a turn on the spot swept, the footprint rotated about the axle
/// midpoint.
struct RotationSweepResult {
  Elimination reason = Elimination::none;
  double turned = 0.0;  // the signed angle of the first failing sample; the whole turn when none failed [rad]
  int samples = 0;      // samples checked
};

/// Issue 13 point 7 (MRPB): throws InvalidArgument unless `sweep_margin` is 0 or in [0.001, 1] m
/// (kMinSweepMargin, kMaxSweepMargin).
void validate_sweep_margin(double sweep_margin);

/// The footprint swept along tentacles, against one prepared world (spec §6 prerequisite selection).
///
/// A pose fails, in this order, when the footprint leaves the map (off_map), touches or crosses a boundary
/// (boundary), or overlaps an obstacle cell's square (obstacle). The sweep samples the tentacle on a lattice
/// of arc lengths fine enough that no footprint point moves a whole cell between samples, so it cannot
/// tunnel.
///
/// Cost: a sweep visits at most its lattice's samples, sweep_samples(), at most kMaxSweepSamples (1e6); each
/// costs one Tentacle::step and either a certificate (a few distance-field lookups per disc and outline
/// point) or an exact check, which reads the footprint's rows of cells (fast) or every cell of its bounding
/// box (reference).
class CollisionChecker {
 public:
  /// Validates the robot (see validate(Robot)). `sweep_margin` (issue 13 point 7, MRPB; see
  /// PlannerConfig::sweep_margin): 0, the default, grows the footprint that sweeps check by 0.45 cells and
  /// spaces samples so that no footprint point moves more than 0.9 cells between two; else in [0.001, 1] m,
  /// by the smaller of it and 0.45 cells, with samples so close that no point moves more than twice that.
  CollisionChecker(std::shared_ptr<const CollisionMap> map, Robot robot, CheckMode mode = CheckMode::fast,
                   double sweep_margin = 0.0);

  const Robot& robot() const { return robot_; }
  const CollisionMap& map() const { return *map_; }
  CheckMode mode() const { return mode_; }
  /// Issue 14 point 1: this checker (robot, mode, margin, lattice) on another map of the same grid (see
  /// require_same_grid), without redoing the footprint's preparation. Throws InvalidArgument for a null map
  /// or another grid.
  CollisionChecker with_map(std::shared_ptr<const CollisionMap> map) const;

  /// The exact verdict for one pose (|x|, |y| <= kMaxCoordinate, a finite heading).
  Elimination check_pose(const Pose& pose) const;
  /// Sweeps the footprint along the tentacle from s = 0 to `up_to` (at most the tentacle's length). Throws
  /// InvalidArgument when the lattice would have more than kMaxSweepSamples samples.
  SweepResult sweep(const Tentacle& tentacle, double up_to) const;
  /// The exact verdict at one sample of the lattice that sweep(tentacle, up_to) checks: the one nearest to
  /// `near_arc_length`. When it fails, so does that sweep (though perhaps earlier, and for another reason).
  Elimination check_sample(const Tentacle& tentacle, double up_to, double near_arc_length) const;
  /// Sweeps the footprint turned on the spot about the axle midpoint from `pose` by `turn` radians (signed,
  /// |turn| <= 4π; counter-clockwise when positive), on samples close enough that no footprint point moves
  /// more than 0.9 cells (and 2 cm) between two of them, each checked exactly with the footprint grown as
  /// sweep() grows it, so that the rotation cannot tunnel either. At most 4π R / min(0.9 cells, 2 cm) + 1
  /// samples for a footprint of circumscribed radius R.
  RotationSweepResult sweep_rotation(const Pose& pose, double turn) const;
  /// The lattice spacing used for this tentacle [m].
  double sample_spacing(const Tentacle& tentacle) const;
  /// The lattice spacing for a tentacle whose |curvature| peaks at `max_curvature` [m]: at most 0.9 cells of
  /// movement of any footprint point between samples, and at most 2 cm.
  double sample_spacing(double max_curvature) const;
  /// The samples of a sweep over `length` metres of a tentacle whose |curvature| peaks at `max_curvature`;
  /// grows with both, so a bound on them bounds it.
  double sweep_samples(double length, double max_curvature) const;
  /// How far the robot may drive from this pose, along any curve whose |curvature| stays at most
  /// `max_curvature`, before any check could fail [m]; 0 when that is not proven. Positive means the pose is
  /// free.
  double free_arc_length(const Pose& pose, double max_curvature) const;
  /// A lower bound on how far the footprint at `pose` (|x|, |y| <= kMaxCoordinate, a finite heading) is from
  /// everything that can fail: the map's edge, the boundaries and the obstacle squares [m]. It is 0 within
  /// about a cell of them, and short of the true distance by at most about two cells and half the outline's
  /// point spacing (tested against brute force). It reads the distance field along the footprint's outline,
  /// so it is meant for poses that check_pose() passes: an obstacle wholly inside the footprint is not seen.
  double clearance(const Pose& pose) const;

 private:
  /// Discs whose union holds the footprint: the fast path's certificate that a pose is free.
  struct Disc {
    Vec2 centre;    // in the body frame [m]
    double radius;  // [m]
  };

  /// The arc lengths that a sweep up to `up_to` checks: n * spacing for n < last, then `end`.
  struct Lattice {
    double end = 0.0;      // [m]
    double spacing = 0.0;  // [m]
    long last = 0;
    double at(long n) const { return n >= last ? end : static_cast<double>(n) * spacing; }
  };
  Lattice lattice(const Tentacle& tentacle, double up_to) const;

  Elimination verdict(const Pose& pose, const Footprint& footprint) const;
  // Row by row (fast): the convex outline in grid cells, n vertices, its extent in y.
  bool footprint_hits_obstacle(const Vec2* polygon, std::size_t n, double min_y, double max_y) const;
  bool footprint_hits_obstacle_by_cells(const Pose& pose,
                                        const Footprint& footprint) const;  // every cell (reference)
  /// A lower bound on the distance from the footprint's outline to anything that can fail [m], from the
  /// distance field at points along the outline. Proves a pose free only when the previous sample was free
  /// (see sweep()).
  double outline_clearance(const Pose& pose) const;

  std::shared_ptr<const CollisionMap> map_;
  Robot robot_;
  CheckMode mode_;
  // The footprint that sweeps check at each sample: grown by half the most that a footprint point moves
  // between samples, so that every pose between two samples lies inside the grown footprints at its two ends.
  Footprint swept_;
  double sweep_margin_ = 0.0;    // by which swept_ is grown [m]
  double step_movement_ = 0.0;   // the most a footprint point moves between two samples, 2 sweep_margin_ [m]
  double circumscribed_radius_;  // of swept_
  std::vector<Disc> discs_;
  std::vector<Vec2> outline_points_;  // along the footprint's edges, body frame
  double outline_spacing_ = 0.0;      // [m]
  struct OutlineChunk {
    Vec2 centre;    // body frame [m]
    double radius;  // holds outline_points_[begin, end) [m]
    int begin, end;
  };
  static constexpr int kMaxOutlineChunks = 32;
  static constexpr int kMaxDiscs = 64;
  std::vector<OutlineChunk> outline_chunks_;
};

}  // namespace tentacles
