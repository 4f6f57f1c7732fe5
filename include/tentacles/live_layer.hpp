#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "tentacles/collision.hpp"
#include "tentacles/grid.hpp"
#include "tentacles/range_scan.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/world.hpp"

namespace tentacles {

/// Issue 14 point 1: how range scans mark and clear the live obstacle layer. The names of costmap_2d's
/// obstacle layer, where it has one, are given beside each field.
struct LiveLayerParams {
  // A live mark not seen again for longer than this is forgotten [s], in [0, 3600]; 0 keeps the marks of the
  // latest scan only.
  double decay_time = 2.0;
  // A return farther than this from the sensor marks nothing (costmap_2d's obstacle_range) [m], in [0, 1000].
  double marking_range = 10.0;
  // A beam clears the cells it crosses up to this far from the sensor (costmap_2d's raytrace_range) [m], in
  // [0, 1000].
  double clearing_range = 12.0;
  // The merged map's distance field is exact up to this distance and holds this beyond it (see merged()) [m],
  // in (0, 100], and at most 256 cells of the map. Keep it above PlannerConfig::wanted_clearance plus two
  // cells, so that ClearanceCritic sees what it would see on a rebuilt map; the collision check's verdicts do
  // not depend on it, only how many samples its fast path can skip (at most about the cap less the
  // footprint's discs' radius).
  double distance_cap = 1.0;
  // Keep, for each cell, when a beam last crossed it (saw it free): observed() and observed_turn(), for a
  // turn on the spot that may sweep only what was seen. Off: nothing kept, nothing spent.
  bool track_observed = false;
};

/// What the last integrate() or decay() changed, for diagnostics and benchmarks.
struct LiveLayerUpdate {
  int marked = 0;     // cells newly marked
  int cleared = 0;    // marks cleared by the beams
  int forgotten = 0;  // marks decayed
  int changed = 0;    // cells whose merged state (static OR live) changed, each costing a window update
};

/// Throws InvalidArgument naming the field (`live.decay_time = -1: must be in [0, 3600] s`).
void validate(const LiveLayerParams& params);

/// A segment in continuous grid coordinates (cells; see GridPoint).
struct GridSegment {
  GridPoint from;
  GridPoint to;
};

/// Where beam `index` (in 0..ranges.size() - 1) of `scan` runs on `grid`, `length` metres from the sensor
/// (in [0, kMaxScanRange]): from the sensor's position on the grid, at the beam's heading in the grid's
/// frame, length / resolution cells long. What LiveObstacleLayer::integrate() ray-casts. Validates the scan.
GridSegment beam_segment(const OccupancyGrid& grid, const RangeScan& scan, int index, double length);

/// The cells of a `width` x `height` grid whose open square (the cell without its edges) the segment meets,
/// in order from `from` (an exact grid traversal, Amanatides & Woo 1987, with an error term instead of
/// divisions). A segment through a cell's corner does not meet the two cells that only touch it there; one
/// along a grid line meets neither cell beside it; the cells off the grid are left out. The ends within
/// 1e12 cells of the grid's origin, |dx| + |dy| at most kMaxSegmentCells (4e6 cells).
std::vector<std::pair<int, int>> cells_crossed(const GridSegment& segment, int width, int height);

/// Issue 14 point 1: the obstacles that range scans see, kept on the static map's grid and merged with it for
/// the collision check.
///
/// - Marking: a return (range in [range_min, range_max]) within marking_range marks the cell that holds its
///   end point (the cell [i, i+1) x [j, j+1) that contains it on the grid).
/// - Clearing: every beam with a reading clears the live marks of the cells whose open square its segment
///   from the sensor crosses (cells_crossed(beam_segment(...))), up to the return or range_max for a beam
///   with none, and never beyond clearing_range, except the return's own cell. A scan clears first and then
///   marks, so that no beam of a scan clears what another beam of it saw. Static obstacles are never cleared:
///   the merged map is the static obstacles OR the live marks.
/// - Decay: a mark last seen at t is forgotten at the first integrate() or decay() whose time is later than
///   t + decay_time.
///
/// The merged map's distance field is kept up to date in the windows that changed, never rebuilt (D =
/// distance_cap in cells, rounded up): a change of cell c rereads the column distances of c's column within
/// 2 D cells of it; a cell that stopped being an obstacle has the field in the cells within D of it
/// recomputed with Felzenszwalb and Huttenlocher's lower envelope over those columns; a new obstacle lowers
/// the field within D of it to its distance where that is less. Every value is min(the exact value of
/// DistanceField on the merged mask, 16 D) sixteenths of a cell, so it is exact below the cap and a lower
/// bound everywhere, which is all that the collision check's fast path needs; beyond the cap it holds the
/// cap (16 D), whatever the true distance.
///
/// Cost of integrate(): one step per cell that each beam crosses (at most 2 min(range_max, clearing_range) /
/// resolution + 4 a beam; the scan's total is checked against kMaxScanRayCells before any work), plus the
/// marks (each live mark visited once for decay), plus, for each cell whose merged state changed, 4 D + 1
/// cells of its column and (2 D + 1)² of the field (a new obstacle) or about (2 D + 1) (4 D + 1) of the
/// envelope (a removed one). Memory: 10.1 bytes a cell of the map besides the static CollisionMap (2.1), 16
/// bytes a live mark, and each merged() snapshot's 2.1 bytes a cell (live, or released and kept for reuse:
/// at most two of those).
///
/// Not thread-safe: one thread integrates; the snapshots that merged() hands out are immutable and may be
/// shared among threads.
class LiveObstacleLayer {
 public:
  /// Validates the world (see validate(World)) and the params, and that distance_cap is at most 256 cells
  /// of the map; builds the static CollisionMap (the same as CollisionMap(static_map) holds).
  LiveObstacleLayer(std::shared_ptr<const World> static_map, LiveLayerParams params = {});
  /// The same on a static map already prepared (not null), so that runs on one map share its preparation.
  LiveObstacleLayer(std::shared_ptr<const CollisionMap> static_map, LiveLayerParams params = {});

  /// Marks, clears, decays up to scan.time (the layer's time becomes the later of the two), then updates the
  /// merged map. Validates the scan (see validate(RangeScan)) and throws InvalidArgument before any change
  /// when its beams would cross more than kMaxScanRayCells cells. A scan older than the layer's time is taken
  /// as it is: its marks are last seen at its time, and decay as they would have.
  void integrate(const RangeScan& scan);
  /// Forgets the marks not seen for longer than decay_time at `time` (finite; a time before the layer's does
  /// nothing), then updates the merged map.
  void decay(double time);

  /// The static map plus the live marks, ready for a CollisionChecker or Planner (Planner::with_map): an
  /// immutable snapshot of the layer now, shared until the next change. Its world() is the static map's
  /// (grid values, shapes, boundaries); its obstacle() is the merged mask; its distance_field() holds
  /// min(exact, 16 D) sixteenths of a cell (see the class comment). Costs nothing when the layer did not
  /// change since the last call; else a copy of the mask and the field (2.1 bytes a cell), or, into the
  /// storage of an earlier snapshot that every user has released (two are kept), of their rows changed since
  /// that one was made. Snapshots may outlive the layer.
  std::shared_ptr<const CollisionMap> merged() const;
  /// The live marks alone: 100 where marked, 0 elsewhere, on the static map's grid (what the ROS node
  /// publishes).
  const OccupancyGrid& live_grid() const { return live_grid_; }
  /// The static map prepared for the collision check.
  const std::shared_ptr<const CollisionMap>& static_map() const { return static_; }
  const LiveLayerParams& params() const { return params_; }
  /// The latest time integrated or decayed to; -infinity before the first [s].
  double time() const { return time_; }
  /// How many cells are marked now.
  std::size_t live_marks() const { return marks_.size(); }
  /// The distance cap in cells (D).
  int distance_cap_cells() const { return cap_; }
  /// What the last integrate() or decay() changed.
  const LiveLayerUpdate& last_update() const { return last_update_; }
  /// With track_observed: the time of the latest scan whose beam crossed cell (x, y) (on the grid), the
  /// cells that clearing visits (the return's own cell not, nor cells beyond clearing_range); -infinity when
  /// none did or without track_observed [s].
  double observed(int x, int y) const;

 private:
  struct Mark {
    std::uint32_t cell;
    double last_seen;  // [s]
  };
  void mark(std::size_t cell, double time);
  void unmark(std::size_t cell);
  void touch(std::size_t cell);
  void forget_expired();
  void update_merged();
  void update_columns(const std::vector<std::uint32_t>& changed);
  void update_rows(const std::vector<std::uint32_t>& changed);
  void recompute_row(int y, int x0, int x1);
  bool merged_obstacle(std::size_t cell) const;

  std::shared_ptr<const World> world_;
  std::shared_ptr<const CollisionMap> static_;
  LiveLayerParams params_;
  int width_ = 0, height_ = 0;
  int cap_ = 0;  // D [cells]
  double time_;
  OccupancyGrid live_grid_;
  std::vector<std::uint32_t> slot_;  // per cell: 1 + its index in marks_, 0 when not marked
  std::vector<Mark> marks_;
  std::vector<std::uint8_t> touched_flag_;  // per cell: in touched_
  std::vector<std::uint32_t> touched_;      // cells whose live mark changed since the last update
  // The merged state, changed in place; merged() copies it.
  CollisionMap working_;
  // Per cell, row-major: the distance to the nearest merged obstacle in the same column, in cells, D + 1
  // when there is none within D.
  std::vector<std::uint16_t> column_;
  std::vector<std::uint16_t> sixteenths_;  // floor(16 sqrt(n)) for n < D², the field's values
  // The capped value at each offset (dx, dy) in [-D, D]² from a new obstacle, row by row.
  std::vector<std::uint16_t> offset_sixteenths_;
  // Scratch for the row updates.
  std::vector<int> row_low_, row_high_;
  std::vector<double> envelope_f_, envelope_z_;
  std::vector<int> envelope_v_;
  std::vector<std::pair<double, double>> directions_;  // of the scan's beams: cosine, sine
  LiveLayerUpdate last_update_;
  mutable std::shared_ptr<const CollisionMap> snapshot_;  // null when the layer changed since
  // The storage of snapshots that every user has released, for the next ones to reuse (fresh memory costs a
  // page fault every 4 KB); shared with the snapshots' deleters, which may run on any thread.
  // A snapshot's storage is patched from the rows changed since it was made, so a copy of the layer, whose
  // history differs from then on, gets a pool of its own.
  struct SnapshotPool;
  struct PoolHandle {
    std::shared_ptr<SnapshotPool> pool;
    PoolHandle();
    PoolHandle(const PoolHandle&);
    PoolHandle& operator=(const PoolHandle&);
    PoolHandle(PoolHandle&&) noexcept = default;
    PoolHandle& operator=(PoolHandle&&) noexcept = default;
    ~PoolHandle() = default;
  };
  mutable PoolHandle pool_;
  std::uint64_t version_ = 1;               // counts the updates that changed the merged state
  std::vector<std::uint64_t> row_version_;  // per row: the last update that changed its mask or field
  std::vector<float> observed_;             // per cell with track_observed: observed(), -inf for never
};

/// How far [rad, in [0, |turn|]] the footprint at `pose` can turn on the spot by `turn` [rad, signed, |turn|
/// at most 4π] sweeping only cells that the layer saw free at `since` or later (observed()), or that it does
/// not need to have seen: cells under the footprint at the start (the chair stands there), and obstacle
/// cells (static or live), which the collision check refuses anyway. A cell counts as swept when its centre
/// comes within half a cell's diagonal plus half the sampling's chord of the footprint at one of the turn's
/// samples, taken every resolution / circumscribed radius radians; the answer is the last sample before
/// the first that sweeps an unseen cell (or a cell off the map). A point footprint sweeps only its cell: the
/// whole turn. Without track_observed nothing counts as seen: 0 for any turn that sweeps a cell beyond the
/// start's. Cost: one pass over the cells within the circumscribed radius plus two cells, and per sample
/// one footprint distance per unseen cell.
double observed_turn(const LiveObstacleLayer& layer, const Footprint& footprint, const Pose& pose,
                     double turn, double since);

}  // namespace tentacles
