// Issue 14 points 1 and 6: the live obstacle layer. Every expectation here is computed independently of the
// layer: the cells a beam clears by exact segment-square intersection, the merged distance field by a full
// DistanceField rebuild, the collision verdicts on a world rasterised from scratch, the planner's step by a
// planner built afresh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "random_worlds.hpp"
#include "tentacles/collision.hpp"
#include "tentacles/crowd.hpp"
#include "tentacles/distance_field.hpp"
#include "tentacles/error.hpp"
#include "tentacles/live_layer.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/range_scan.hpp"
#include "tentacles/robot.hpp"

namespace tentacles {
namespace {

using test::uniform;
using Cell = std::pair<int, int>;

// Whether the segment meets the open square (i, i+1) x (j, j+1): some t in [0, 1] with both coordinates
// strictly inside, by clipping t against each axis's open slab.
bool meets_open_square(const GridSegment& s, int i, int j) {
  double lo = 0.0, hi = 1.0;
  const double p[2] = {s.from.x, s.from.y}, d[2] = {s.to.x - s.from.x, s.to.y - s.from.y};
  const double a[2] = {double(i), double(j)};
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0.0) {
      if (!(a[axis] < p[axis] && p[axis] < a[axis] + 1.0)) return false;
      continue;
    }
    double t0 = (a[axis] - p[axis]) / d[axis], t1 = (a[axis] + 1.0 - p[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  // The slabs are open, [0, 1] closed: the set is an interval with ends lo < hi when it is not empty (a
  // closed end at 0 or 1 never coincides with an open one that empties it, since d != 0 on some axis).
  return lo < hi;
}

std::set<Cell> brute_force_cells(const GridSegment& s, int width, int height) {
  std::set<Cell> cells;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(s.from.x, s.to.x))) - 1);
  const int x1 = std::min(width - 1, static_cast<int>(std::floor(std::max(s.from.x, s.to.x))) + 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(s.from.y, s.to.y))) - 1);
  const int y1 = std::min(height - 1, static_cast<int>(std::floor(std::max(s.from.y, s.to.y))) + 1);
  for (int j = y0; j <= y1; ++j)
    for (int i = x0; i <= x1; ++i)
      if (meets_open_square(s, i, j)) cells.insert({i, j});
  return cells;
}

void expect_cells_match(const GridSegment& s, int width, int height) {
  const std::vector<Cell> traversed = cells_crossed(s, width, height);
  const std::set<Cell> expected = brute_force_cells(s, width, height);
  const std::set<Cell> got(traversed.begin(), traversed.end());
  EXPECT_EQ(got.size(), traversed.size()) << "a cell visited twice";
  EXPECT_EQ(got, expected) << "segment (" << s.from.x << ", " << s.from.y << ") to (" << s.to.x << ", "
                           << s.to.y << ")";
  // In order along the segment: each next cell shares an edge or a corner with the last.
  for (std::size_t k = 1; k < traversed.size(); ++k) {
    EXPECT_LE(std::abs(traversed[k].first - traversed[k - 1].first), 1);
    EXPECT_LE(std::abs(traversed[k].second - traversed[k - 1].second), 1);
  }
}

TEST(CellsCrossed, AreTheCellsWhoseOpenSquareTheSegmentMeets) {
  std::mt19937_64 rng(14);
  const int width = 37, height = 23;
  for (int trial = 0; trial < 3000; ++trial) {
    // Most on the grid, some from or to points off it.
    const double margin = trial % 4 == 0 ? 8.0 : 0.0;
    const GridSegment s{{uniform(rng, -margin, width + margin), uniform(rng, -margin, height + margin)},
                        {uniform(rng, -margin, width + margin), uniform(rng, -margin, height + margin)}};
    expect_cells_match(s, width, height);
  }
}

TEST(CellsCrossed, CornersGridLinesAndEdgesMeetOnlyOpenSquares) {
  const int width = 10, height = 10;
  // Exactly representable ends, so that both sides decide ties exactly.
  const std::vector<GridSegment> cases = {
      {{0.5, 0.5}, {4.5, 4.5}},      // the diagonal through the corners (1, 1), ..., (4, 4)
      {{4.5, 4.5}, {0.5, 0.5}},      // and back
      {{1.0, 1.0}, {3.0, 3.0}},      // from a corner to a corner
      {{1.0, 1.0}, {9.0, 5.0}},      // slope 1/2 through the corners (3, 2), (5, 3), (7, 4)
      {{9.0, 5.0}, {1.0, 1.0}},      // and back
      {{1.0, 9.0}, {9.0, 5.0}},      // slope -1/2 through corners
      {{0.5, 2.5}, {4.5, 0.5}},      // slope -1/2 through no corner
      {{2.0, 0.5}, {2.0, 6.5}},      // along the vertical line x = 2: no open square
      {{0.5, 3.0}, {7.5, 3.0}},      // along y = 3
      {{0.5, 3.5}, {7.0, 3.5}},      // ends on the edge x = 7: cell 7 not met
      {{7.0, 3.5}, {0.5, 3.5}},      // starts on an edge, leaving to the left: cell 7 not met
      {{3.0, 3.5}, {3.0, 3.5}},      // a point on an edge
      {{3.25, 3.5}, {3.25, 3.5}},    // a point inside a cell
      {{0.0, 0.0}, {10.0, 10.0}},    // corner to corner of the grid
      {{-2.0, -2.0}, {3.0, 3.0}},    // from off the grid through its corner
      {{-1.0, 5.0}, {12.0, 5.0}},    // along a grid line across the whole grid
      {{-1.0, 5.5}, {12.0, 5.5}},    // a whole row
      {{10.0, 10.0}, {12.0, 12.0}},  // off the grid from its corner
  };
  for (const GridSegment& s : cases) expect_cells_match(s, width, height);
  EXPECT_EQ(cells_crossed({{2.0, 0.5}, {2.0, 6.5}}, width, height).size(), 0u);
  EXPECT_EQ(cells_crossed({{-1.0, 5.5}, {12.0, 5.5}}, width, height).size(), 10u);
  EXPECT_EQ(cells_crossed({{0.5, 0.5}, {4.5, 4.5}}, width, height).size(), 5u);
  EXPECT_EQ(cells_crossed({{1.0, 1.0}, {9.0, 5.0}}, width, height).size(), 8u);
}

// A scan of `beams` beams over 270 degrees from `sensor` with a mix of every kind of reading.
RangeScan random_scan(std::mt19937_64& rng, const Pose& sensor, double time, int beams) {
  RangeScan scan;
  scan.sensor = sensor;
  scan.time = time;
  scan.angle_min = -0.75 * std::numbers::pi;
  scan.angle_increment = 1.5 * std::numbers::pi / (beams - 1);
  scan.range_min = 0.1;
  scan.range_max = 6.0;
  for (int i = 0; i < beams; ++i) {
    const double kind = uniform(rng, 0.0, 1.0);
    float range = static_cast<float>(uniform(rng, 0.1, 6.0));
    if (kind < 0.05)
      range = std::numeric_limits<float>::quiet_NaN();
    else if (kind < 0.10)
      range = std::numeric_limits<float>::infinity();
    else if (kind < 0.13)
      range = -std::numeric_limits<float>::infinity();
    else if (kind < 0.18)
      range = static_cast<float>(uniform(rng, 6.0, 9.0));  // beyond range_max
    else if (kind < 0.21)
      range = static_cast<float>(uniform(rng, 0.0, 0.1));  // below range_min
    scan.ranges.push_back(range);
  }
  return scan;
}

std::set<Cell> live_cells(const LiveObstacleLayer& layer) {
  std::set<Cell> cells;
  const OccupancyGrid& grid = layer.live_grid();
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x) {
      const std::int8_t value = grid.at(x, y);
      EXPECT_TRUE(value == 0 || value == 100);
      if (value == 100) cells.insert({x, y});
    }
  return cells;
}

// What one scan should leave, from the marks before it: each beam with a reading clears the cells its
// segment meets up to min(return or range_max, clearing_range), except its return's cell; then each return
// within marking_range marks its cell.
std::set<Cell> expected_after(std::set<Cell> marks, const OccupancyGrid& grid, const RangeScan& scan,
                              const LiveLayerParams& params) {
  std::vector<Cell> marked;
  for (int i = 0; i < static_cast<int>(scan.ranges.size()); ++i) {
    const double r = scan.ranges[i];
    if (std::isnan(r) || r < scan.range_min) continue;
    const bool returned = r <= scan.range_max;
    const double length = std::min(returned ? r : scan.range_max, params.clearing_range);
    std::optional<Cell> end;
    if (returned) {
      const GridPoint e = beam_segment(grid, scan, i, r).to;
      if (e.x >= 0 && e.y >= 0 && e.x < grid.width() && e.y < grid.height())
        end = Cell{int(std::floor(e.x)), int(std::floor(e.y))};
      if (end && r <= params.marking_range) marked.push_back(*end);
    }
    for (const Cell& c : brute_force_cells(beam_segment(grid, scan, i, length), grid.width(), grid.height()))
      if (!end || c != *end) marks.erase(c);
  }
  marks.insert(marked.begin(), marked.end());
  return marks;
}

TEST(LiveObstacleLayer, ClearsTheCellsEachBeamCrossesAndMarksItsReturn) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 6; ++trial) {
    World world = test::random_small_world(rng, 16.0, 0.1, 8);
    if (trial % 2 == 1) world.grid = OccupancyGrid({160, 160, 0.1, {3.0, -2.0, 0.4}});  // a turned grid
    const auto shared = std::make_shared<const World>(world);
    LiveLayerParams params;
    params.decay_time = 1000.0;
    params.marking_range = uniform(rng, 2.0, 7.0);
    params.clearing_range = uniform(rng, 2.0, 7.0);
    LiveObstacleLayer layer(shared, params);
    const OccupancyGrid& grid = world.grid;
    auto random_sensor = [&] {
      double x, y;
      grid.to_world({uniform(rng, 1.0, grid.width() - 1.0), uniform(rng, 1.0, grid.height() - 1.0)}, x, y);
      return Pose{x, y, uniform(rng, -3.2, 3.2)};
    };
    std::set<Cell> marks;
    for (int k = 0; k < 12; ++k) {
      const RangeScan scan = random_scan(rng, random_sensor(), k * 0.1, 400);
      marks = expected_after(marks, grid, scan, params);
      layer.integrate(scan);
      ASSERT_EQ(live_cells(layer), marks) << "trial " << trial << ", scan " << k;
      ASSERT_EQ(layer.live_marks(), marks.size());
    }
    EXPECT_GT(marks.size(), 500u);
    // The merged map is the static obstacles OR the live marks: a beam never clears a static obstacle.
    const auto merged = layer.merged();
    for (int y = 0; y < grid.height(); ++y)
      for (int x = 0; x < grid.width(); ++x)
        ASSERT_EQ(merged->obstacle(x, y), layer.static_map()->obstacle(x, y) || marks.count({x, y}) > 0);
  }
}

TEST(LiveObstacleLayer, ForgetsAMarkNotSeenForLongerThanTheDecayTime) {
  const auto world = std::make_shared<const World>(empty_world(10.0, 10.0, 0.05));
  LiveLayerParams params;
  params.decay_time = 1.5;
  LiveObstacleLayer layer(world, params);
  RangeScan scan;
  scan.sensor = {5.0, 5.0, 0.0};
  scan.angle_min = 0.0;
  scan.angle_increment = 0.5 * std::numbers::pi;
  scan.ranges = {2.0f, 3.0f};  // (7, 5) and (5, 8)
  scan.time = 10.0;
  layer.integrate(scan);
  EXPECT_EQ(layer.live_marks(), 2u);
  EXPECT_EQ(layer.last_update().marked, 2);
  EXPECT_EQ(layer.last_update().changed, 2);
  EXPECT_EQ(layer.live_grid().at(140, 100), 100);
  EXPECT_EQ(layer.live_grid().at(100, 160), 100);
  // Seen again at 11 s, only the first.
  scan.time = 11.0;
  scan.ranges = {2.0f, std::numeric_limits<float>::quiet_NaN()};
  layer.integrate(scan);
  layer.decay(11.5);  // 1.5 s after the second was last seen: kept
  EXPECT_EQ(layer.live_marks(), 2u);
  layer.decay(11.6);
  EXPECT_EQ(layer.live_marks(), 1u);
  EXPECT_EQ(layer.last_update().forgotten, 1);
  EXPECT_EQ(layer.last_update().changed, 1);
  EXPECT_EQ(layer.live_grid().at(100, 160), 0);
  EXPECT_FALSE(layer.merged()->obstacle(100, 160));
  EXPECT_TRUE(layer.merged()->obstacle(140, 100));
  layer.decay(5.0);  // earlier: nothing
  EXPECT_EQ(layer.live_marks(), 1u);
  // An integrate decays too.
  scan.time = 12.6;
  scan.ranges = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN()};
  layer.integrate(scan);
  EXPECT_EQ(layer.live_marks(), 0u);
  EXPECT_DOUBLE_EQ(layer.time(), 12.6);
  // decay_time 0 keeps the latest scan's marks only (on a static map prepared beforehand).
  params.decay_time = 0.0;
  LiveObstacleLayer latest(std::make_shared<const CollisionMap>(world), params);
  scan.ranges = {2.0f, 3.0f};
  latest.integrate(scan);
  EXPECT_EQ(latest.live_marks(), 2u);
  scan.time = 12.7;
  scan.ranges = {2.0f, std::numeric_limits<float>::quiet_NaN()};
  latest.integrate(scan);
  EXPECT_EQ(latest.live_marks(), 1u);
}

TEST(LiveObstacleLayer, ReturnsBeyondMarkingRangeAndInfiniteRangesMarkNothing) {
  const auto world = std::make_shared<const World>(empty_world(20.0, 20.0, 0.1));
  LiveLayerParams params;
  params.marking_range = 3.0;
  params.clearing_range = 5.0;
  LiveObstacleLayer layer(world, params);
  RangeScan scan;
  scan.sensor = {10.0, 10.0, 0.0};
  scan.angle_increment = 0.01;
  scan.range_max = 8.0;
  scan.ranges = {2.95f, 3.05f, std::numeric_limits<float>::infinity(), 9.0f, 0.0f};
  scan.range_min = 0.05;
  layer.integrate(scan);
  EXPECT_EQ(layer.live_marks(), 1u);
  EXPECT_EQ(live_cells(layer), (std::set<Cell>{{129, 100}}));
}

// Checks that the layer's merged map is the static obstacles OR the live marks, and its field min(a full
// DistanceField rebuild, the cap) everywhere (so exact below the cap and a lower bound everywhere); returns
// how many cells lie below the cap.
int expect_merged_is_a_capped_rebuild(const LiveObstacleLayer& layer, const World& world) {
  const auto merged = layer.merged();
  const int w = world.grid.width(), h = world.grid.height();
  const int D = layer.distance_cap_cells();
  const auto cap = static_cast<std::uint16_t>(DistanceField::kSubdivisions * D);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool expected = is_obstacle(world, x, y) || layer.live_grid().at(x, y) == 100;
      EXPECT_EQ(merged->obstacle(x, y), expected);
      if (merged->obstacle(x, y) != expected) return 0;
      mask[static_cast<std::size_t>(y) * w + x] = expected;
    }
  const DistanceField rebuilt(mask, w, h);
  int below_cap = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint16_t got = merged->distance_field().at(x, y), full = rebuilt.at(x, y);
      EXPECT_LE(got, full) << "not a lower bound at (" << x << ", " << y << ")";
      EXPECT_EQ(got, std::min(full, cap)) << "at (" << x << ", " << y << "), cap " << D << " cells";
      if (got != std::min(full, cap)) return below_cap;
      below_cap += full < cap;
    }
  return below_cap;
}

// The incremental field against a full rebuild over seeded random scans: equal to min(rebuild, the cap)
// everywhere, so exact below the cap and a lower bound everywhere.
TEST(LiveObstacleLayer, DistanceFieldEqualsACappedRebuildOverRandomScans) {
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 4; ++trial) {
    const World world = test::random_small_world(rng, 12.0, 0.05, 10);
    LiveLayerParams params;
    params.decay_time = uniform(rng, 0.0, 0.6);
    params.distance_cap = trial == 0 ? 0.05 : uniform(rng, 0.1, 1.2);
    LiveObstacleLayer layer(std::make_shared<const World>(world), params);
    const int w = world.grid.width(), h = world.grid.height();
    double time = 0.0;
    for (int k = 0; k < 12; ++k) {
      time += uniform(rng, 0.0, 0.3);
      if (k % 4 == 3) {
        layer.decay(time);
      } else {
        const Pose sensor{uniform(rng, 0.5, 11.5), uniform(rng, 0.5, 11.5), uniform(rng, -3.2, 3.2)};
        layer.integrate(random_scan(rng, sensor, time, 300));
      }
      const int below_cap = expect_merged_is_a_capped_rebuild(layer, world);
      if (HasFatalFailure()) return;
      EXPECT_GT(below_cap, w * h / 50);
    }
  }
}

// A snapshot stays as it was while the layer goes on, also when later snapshots reuse released storage, and
// outlives the layer.
TEST(LiveObstacleLayer, SnapshotsStayAsTheyWereAndOutliveTheLayer) {
  std::mt19937_64 rng(11);
  const World world = test::random_small_world(rng, 8.0, 0.05, 4);
  auto layer = std::make_unique<LiveObstacleLayer>(std::make_shared<const World>(world));
  auto contents = [](const CollisionMap& map) {
    std::vector<int> values;
    for (int y = 0; y < map.grid().height(); ++y)
      for (int x = 0; x < map.grid().width(); ++x)
        values.push_back(map.obstacle(x, y) * 65536 + map.distance_field().at(x, y));
    return values;
  };
  std::vector<std::shared_ptr<const CollisionMap>> kept;
  std::vector<std::vector<int>> seen;
  for (int k = 0; k < 12; ++k) {
    layer->integrate(
        random_scan(rng, {uniform(rng, 1, 7), uniform(rng, 1, 7), uniform(rng, -3, 3)}, 0.1 * k, 200));
    const auto snapshot = layer->merged();
    EXPECT_EQ(layer->merged().get(), snapshot.get());  // shared until the next change
    expect_merged_is_a_capped_rebuild(*layer, world);  // also when made in reused storage
    if (HasFailure()) return;
    if (k % 3 == 0) {  // kept; the others are released and their storage reused
      kept.push_back(snapshot);
      seen.push_back(contents(*snapshot));
    }
  }
  EXPECT_NE(seen.front(), seen.back());
  layer.reset();
  for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(contents(*kept[i]), seen[i]);
}

// A world with the live marks rasterised into its grid from scratch.
World with_marks(const World& world, const OccupancyGrid& live) {
  World marked = world;
  for (int y = 0; y < live.height(); ++y)
    for (int x = 0; x < live.width(); ++x)
      if (live.at(x, y) == 100) marked.grid.set(x, y, OccupancyGrid::kOccupied);
  return marked;
}

TEST(LiveObstacleLayer, CollisionVerdictsOnTheMergedMapAreThoseOfARebuiltWorld) {
  std::mt19937_64 rng(5);
  const World world = test::random_small_world(rng, 14.0, 0.05, 6);
  LiveObstacleLayer layer(std::make_shared<const World>(world));
  for (int k = 0; k < 3; ++k)
    layer.integrate(
        random_scan(rng, {uniform(rng, 2, 12), uniform(rng, 2, 12), uniform(rng, -3, 3)}, 0.1 * k, 150));
  ASSERT_GT(layer.live_marks(), 200u);
  const auto rebuilt = test::prepare(with_marks(world, layer.live_grid()));
  const CollisionChecker live(layer.merged(), norma()), fresh(rebuilt, norma());
  int blocked = 0;
  for (int n = 0; n < 2000; ++n) {
    const Pose pose{uniform(rng, -0.5, 14.5), uniform(rng, -0.5, 14.5), uniform(rng, -3.2, 3.2)};
    const Elimination a = live.check_pose(pose), b = fresh.check_pose(pose);
    ASSERT_EQ(a, b);
    blocked += a != Elimination::none;
  }
  EXPECT_GT(blocked, 200);
  PlannerConfig config;
  config.pattern.length_scale = 0.1;  // the wheelchair-scale tentacles
  const Planner planner(layer.merged(), norma(), config);
  int swept = 0, failed = 0;
  for (int n = 0; n < 60; ++n) {
    MotionState state;
    do {
      state = {{uniform(rng, 2, 12), uniform(rng, 2, 12), uniform(rng, -3.2, 3.2)}, uniform(rng, -0.2, 0.2)};
    } while (fresh.check_pose(state.pose) != Elimination::none);
    for (const Tentacle& tentacle : planner.generate(state, uniform(rng, 0.4, 1.0))) {
      const SweepResult a = live.sweep(tentacle, tentacle.length()),
                        b = fresh.sweep(tentacle, tentacle.length());
      ASSERT_EQ(a.reason, b.reason);
      ASSERT_EQ(a.arc_length, b.arc_length);
      ASSERT_EQ(a.free_length, b.free_length);
      ++swept;
      failed += a.reason != Elimination::none;
    }
  }
  EXPECT_GT(failed, swept / 10);
  EXPECT_LT(failed, swept);
}

void expect_same_step(const StepResult& a, const StepResult& b) {
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.chosen, b.chosen);
  ASSERT_EQ(a.zoom, b.zoom);
  ASSERT_EQ(a.tally, b.tally);
  ASSERT_EQ(a.unchecked, b.unchecked);
  ASSERT_EQ(a.verdicts.size(), b.verdicts.size());
  for (std::size_t i = 0; i < a.verdicts.size(); ++i) {
    ASSERT_EQ(a.verdicts[i].feasible, b.verdicts[i].feasible);
    ASSERT_EQ(a.verdicts[i].checked, b.verdicts[i].checked);
    ASSERT_EQ(a.verdicts[i].eliminated_by, b.verdicts[i].eliminated_by);
    ASSERT_EQ(a.verdicts[i].checked_length, b.verdicts[i].checked_length);
    ASSERT_EQ(a.verdicts[i].blocked_at, b.verdicts[i].blocked_at);
    ASSERT_EQ(a.verdicts[i].cost, b.verdicts[i].cost);
  }
}

TEST(PlannerWithMap, StepsAsAPlannerBuiltOnThatMap) {
  std::mt19937_64 rng(9);
  const World world = test::random_small_world(rng, 16.0, 0.05, 5);
  const auto static_map = test::prepare(world);
  LiveObstacleLayer layer(std::make_shared<const World>(world));
  for (int k = 0; k < 3; ++k)
    layer.integrate(
        random_scan(rng, {uniform(rng, 3, 13), uniform(rng, 3, 13), uniform(rng, -3, 3)}, 0.1 * k, 150));
  const auto merged = layer.merged();
  std::vector<PlannerConfig> configs(3);
  for (PlannerConfig& config : configs) config.pattern.length_scale = 0.1;
  configs[1].clearance_weight = 2.0;  // a ClearanceCritic, which holds a checker
  configs[1].wanted_clearance = 0.5;
  configs[1].candidate_checks = CandidateChecks::all;
  configs[2].speed_set = 2;
  configs[2].slower_speed_set = 1;
  configs[2].faster_speed_set = 3;
  configs[2].footprint_margin = 0.05;
  configs[2].recovery_margin = 0.0;
  configs[2].reverse_distance = 0.3;
  configs[2].partial_tentacles = true;
  int chosen = 0, steps = 0;
  for (const PlannerConfig& config : configs) {
    const Planner original(static_map, norma(), config);
    const Planner moved = original.with_map(merged);
    const Planner fresh(merged, norma(), config);
    EXPECT_EQ(&moved.checker().map(), merged.get());
    if (config.recovery_margin >= 0.0) {
      EXPECT_EQ(&moved.recovery_checker()->map(), merged.get());
      EXPECT_EQ(&moved.reverse_checker(*moved.recovery_checker())->map(), merged.get());
      EXPECT_EQ(&moved.reverse_checker(moved.checker())->map(), merged.get());
    }
    if (config.slower_speed_set >= 0) {
      EXPECT_EQ(&moved.slower()->checker().map(), merged.get());
      EXPECT_EQ(&moved.faster()->checker().map(), merged.get());
    }
    for (int n = 0; n < 25; ++n) {
      MotionState state;
      do {
        state = {{uniform(rng, 3, 13), uniform(rng, 3, 13), uniform(rng, -3.2, 3.2)},
                 uniform(rng, -0.2, 0.2)};
      } while (n % 5 != 0 && fresh.checker().check_pose(state.pose) != Elimination::none);
      const Vec2 destination{uniform(rng, 1, 15), uniform(rng, 1, 15)};
      const double zoom = uniform(rng, 0.4, 1.0);
      const StepResult a = moved.step(state, destination, zoom, 0.0, 0.3);
      const StepResult b = fresh.step(state, destination, zoom, 0.0, 0.3);
      expect_same_step(a, b);
      ++steps;
      chosen += a.status == StepStatus::chosen;
    }
  }
  EXPECT_GT(chosen, steps / 4);
  EXPECT_LT(chosen, steps);
}

TEST(PlannerWithMap, KeepsTheStaticRouteAndRefusesAnotherGrid) {
  const World world = empty_world(10.0, 8.0, 0.05);
  const auto static_map = test::prepare(world);
  PlannerConfig config;
  config.heuristic = Heuristic::route;
  const Planner planner(static_map, norma(), config);
  LiveObstacleLayer layer(std::make_shared<const World>(world));
  const Planner moved = planner.with_map(layer.merged());
  const Vec2 goal{8.0, 4.0};
  EXPECT_EQ(moved.route(goal).get(), planner.route(goal).get());
  EXPECT_EQ(&moved.route(goal)->map(), static_map.get());

  auto message = [&](const GridInfo& info) {
    World other;
    other.grid = OccupancyGrid(info);
    try {
      planner.with_map(test::prepare(other));
    } catch (const InvalidArgument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({200, 160, 0.05, {}}), "no error");
  EXPECT_EQ(message({201, 160, 0.05, {}}),
            "map.width = 201: must be 200 cells, as the planner's map (the same grid)");
  EXPECT_EQ(message({200, 161, 0.05, {}}),
            "map.height = 161: must be 160 cells, as the planner's map (the same grid)");
  EXPECT_EQ(message({200, 160, 0.1, {}}),
            "map.resolution = 0.1: must be 0.05 m/cell, as the planner's map (the same grid)");
  EXPECT_EQ(message({200, 160, 0.05, {0.5, 0.0, 0.0}}),
            "map.origin.x = 0.5: must be 0 m, as the planner's map (the same grid)");
  EXPECT_EQ(message({200, 160, 0.05, {0.0, 0.0, 0.1}}),
            "map.origin.theta = 0.1: must be 0 rad, as the planner's map (the same grid)");
  EXPECT_THROW(planner.with_map(nullptr), InvalidArgument);
}

std::string error_of(const RangeScan& scan) {
  try {
    validate(scan);
  } catch (const InvalidArgument& error) {
    return error.what();
  }
  return "no error";
}

TEST(RangeScan, BadInputNamesTheFieldAndTheValue) {
  RangeScan good;
  good.angle_increment = 0.01;
  good.ranges.assign(1081, 5.0f);
  EXPECT_EQ(error_of(good), "no error");
  RangeScan s = good;
  s.sensor.x = std::nan("");
  EXPECT_EQ(error_of(s), "scan.sensor.x = nan: must be in [-100000000, 100000000] m");
  s = good;
  s.sensor.theta = INFINITY;
  EXPECT_EQ(error_of(s), "scan.sensor.theta = inf: must be a finite number");
  s = good;
  s.time = std::nan("");
  EXPECT_EQ(error_of(s), "scan.time = nan: must be a finite number");
  s = good;
  s.angle_increment = 0.0;
  EXPECT_EQ(error_of(s),
            "scan.angle_increment = 0: must be non-zero and in [-6.283185307179586, "
            "6.283185307179586] rad");
  s.angle_increment = std::nan("");
  EXPECT_NE(error_of(s).find("scan.angle_increment = nan"), std::string::npos);
  s = good;
  s.angle_min = 7.0;
  EXPECT_NE(error_of(s).find("scan.angle_min = 7: must be in"), std::string::npos);
  s = good;
  s.range_min = -0.1;
  EXPECT_EQ(error_of(s), "scan.range_min = -0.1: must be in [0, 1000) m");
  s = good;
  s.range_max = 0.0;
  EXPECT_EQ(error_of(s), "scan.range_max = 0: must be in (0, 1000] m (above range_min)");
  s.range_max = INFINITY;
  EXPECT_EQ(error_of(s), "scan.range_max = inf: must be in (0, 1000] m (above range_min)");
  s = good;
  s.ranges.assign(100001, 1.0f);
  EXPECT_EQ(error_of(s), "scan.ranges.size() = 100001: must be in 0..100000");

  // The layer validates before it changes anything, and bounds the work of a scan.
  const auto world = std::make_shared<const World>(empty_world(1.0, 1.0, 0.001));
  LiveLayerParams params;
  params.distance_cap = 0.2;
  params.clearing_range = 1000.0;
  LiveObstacleLayer layer(world, params);
  s = good;
  s.sensor = {0.5, 0.5, 0.0};
  s.sensor.y = std::nan("");
  EXPECT_THROW(layer.integrate(s), InvalidArgument);
  s = good;
  s.range_max = 1000.0;
  s.ranges.assign(30000, 1.0f);
  try {
    layer.integrate(s);
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& error) {
    EXPECT_EQ(std::string(error.what())
                  .rfind("scan ray cells = 60000120000: must be at most 100000000 (30000 "
                         "beams of up to 2000004 cells",
                         0),
              0u)
        << error.what();
  }
  EXPECT_EQ(layer.live_marks(), 0u);
  EXPECT_THROW(layer.decay(std::nan("")), InvalidArgument);
}

TEST(LiveLayerParams, BadInputNamesTheFieldAndTheValue) {
  auto error_with = [](auto change, double resolution = 0.05) {
    LiveLayerParams params;
    change(params);
    try {
      LiveObstacleLayer layer(std::make_shared<const World>(empty_world(5.0, 5.0, resolution)), params);
    } catch (const InvalidArgument& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_with([](LiveLayerParams&) {}), "no error");
  EXPECT_EQ(error_with([](LiveLayerParams& p) { p.decay_time = -1.0; }),
            "live.decay_time = -1: must be in [0, 3600] s");
  EXPECT_EQ(error_with([](LiveLayerParams& p) { p.marking_range = std::nan(""); }),
            "live.marking_range = nan: must be in [0, 1000] m");
  EXPECT_EQ(error_with([](LiveLayerParams& p) { p.clearing_range = 1001.0; }),
            "live.clearing_range = 1001: must be in [0, 1000] m");
  EXPECT_EQ(error_with([](LiveLayerParams& p) { p.distance_cap = 0.0; }),
            "live.distance_cap = 0: must be in (0, 100] m");
  EXPECT_EQ(error_with([](LiveLayerParams& p) { p.distance_cap = 13.0; }),
            "live.distance_cap = 13: must be at most 256 cells: 12.8 m at 0.05 m/cell");
  EXPECT_EQ(error_with([](LiveLayerParams& p) { p.distance_cap = 12.8; }), "no error");
  EXPECT_THROW(LiveObstacleLayer(std::shared_ptr<const World>()), InvalidArgument);
  EXPECT_THROW(LiveObstacleLayer(std::shared_ptr<const CollisionMap>()), InvalidArgument);
}

// Issue 14: when each cell was last seen free, against the cells that each beam's segment meets.
TEST(LiveObstacleLayer, ObservedIsTheLastScanWhoseBeamCrossedTheCell) {
  std::mt19937_64 rng(14);
  for (int trial = 0; trial < 4; ++trial) {
    World world = test::random_small_world(rng, 12.0, 0.1, 6);
    if (trial % 2 == 1) world.grid = OccupancyGrid({120, 120, 0.1, {3.0, -2.0, 0.4}});  // a turned grid
    const auto shared = std::make_shared<const World>(world);
    LiveLayerParams params;
    params.clearing_range = uniform(rng, 2.0, 7.0);
    LiveLayerParams tracking = params;
    tracking.track_observed = true;
    LiveObstacleLayer layer(shared, tracking), plain(shared, params);
    const OccupancyGrid& grid = world.grid;
    std::vector<float> expected(static_cast<std::size_t>(grid.width()) * grid.height(),
                                -std::numeric_limits<float>::infinity());
    for (int k = 0; k < 10; ++k) {
      double x, y;
      grid.to_world({uniform(rng, 1.0, grid.width() - 1.0), uniform(rng, 1.0, grid.height() - 1.0)}, x, y);
      const RangeScan scan = random_scan(rng, {x, y, uniform(rng, -3.2, 3.2)}, 0.1 * k, 300);
      for (int i = 0; i < static_cast<int>(scan.ranges.size()); ++i) {
        const double r = scan.ranges[i];
        if (std::isnan(r) || r < scan.range_min) continue;
        const bool returned = r <= scan.range_max;
        std::optional<Cell> end;
        if (returned) {
          const GridPoint e = beam_segment(grid, scan, i, r).to;
          if (e.x >= 0 && e.y >= 0 && e.x < grid.width() && e.y < grid.height())
            end = Cell{int(std::floor(e.x)), int(std::floor(e.y))};
        }
        const double length = std::min(returned ? r : scan.range_max, params.clearing_range);
        for (const Cell& c :
             brute_force_cells(beam_segment(grid, scan, i, length), grid.width(), grid.height()))
          if (!end || c != *end)
            expected[static_cast<std::size_t>(c.second) * grid.width() + c.first] = float(scan.time);
      }
      layer.integrate(scan);
      plain.integrate(scan);
    }
    int seen = 0;
    for (int y = 0; y < grid.height(); ++y)
      for (int x = 0; x < grid.width(); ++x) {
        const float e = expected[static_cast<std::size_t>(y) * grid.width() + x];
        ASSERT_EQ(layer.observed(x, y), double(e)) << "cell " << x << ", " << y;
        EXPECT_EQ(plain.observed(x, y), -INFINITY);
        seen += std::isfinite(e);
      }
    EXPECT_GT(seen, 1000);
    // Keeping the times changes nothing else.
    EXPECT_EQ(layer.live_grid().data(), plain.live_grid().data());
  }
}

// Whether two convex polygons meet (their closed sets intersect): no separating axis among the edges'
// normals.
bool polygons_meet(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  for (const auto* p : {&a, &b})
    for (std::size_t k = 0; k < p->size(); ++k) {
      const Vec2 e = (*p)[(k + 1) % p->size()] - (*p)[k];
      const Vec2 n{-e.y, e.x};
      double lo_a = INFINITY, hi_a = -INFINITY, lo_b = INFINITY, hi_b = -INFINITY;
      for (const Vec2& v : a) lo_a = std::min(lo_a, dot(n, v)), hi_a = std::max(hi_a, dot(n, v));
      for (const Vec2& v : b) lo_b = std::min(lo_b, dot(n, v)), hi_b = std::max(hi_b, dot(n, v));
      if (hi_a < lo_b || hi_b < lo_a) return false;
    }
  return true;
}

// The distance from a point to a convex polygon, 0 inside: the simulator's clearance to a disc of radius 0.
double distance_to_polygon(const std::vector<Vec2>& polygon, Vec2 p) {
  return polygon_clearance(polygon, {Circle{p, 0.0}}, 100.0);
}

TEST(ObservedTurn, NeverSweepsACellNotSeenFreeAndStopsAtTheFirstOne) {
  std::mt19937_64 rng(1415);
  const Footprint footprint{{{-0.3, -0.35}, {0.9, -0.35}, {0.9, 0.35}, {-0.3, 0.35}}};
  int limited = 0, whole = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const double resolution = uniform(rng, 0.04, 0.1);
    World world = test::random_small_world(rng, 8.0, resolution, 3);
    const auto shared = std::make_shared<const World>(world);
    LiveLayerParams params;
    params.track_observed = true;
    LiveObstacleLayer layer(shared, params);
    const OccupancyGrid& grid = world.grid;
    for (int k = 0; k < 6; ++k)
      layer.integrate(random_scan(
          rng, {uniform(rng, 2.0, 6.0), uniform(rng, 2.0, 6.0), uniform(rng, -3.2, 3.2)}, 0.1 * k, 200));
    const Pose pose{uniform(rng, 3.0, 5.0), uniform(rng, 3.0, 5.0), uniform(rng, -3.2, 3.2)};
    const double turn = (uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * uniform(rng, 0.3, 3.0);
    const double since = uniform(rng, 0.0, 0.5);
    const double got = observed_turn(layer, footprint, pose, turn, since);
    ASSERT_GE(got, 0.0);
    ASSERT_LE(got, std::abs(turn));
    const double slack = resolution * (0.5 * std::numbers::sqrt2 + 0.5);
    const std::vector<Vec2> start = footprint.at(pose);
    auto needs_seeing = [&](int x, int y) {
      double cx, cy;
      grid.cell_centre(x, y, cx, cy);
      if (distance_to_polygon(start, {cx, cy}) <= slack) return false;  // under the chair
      if (!grid.contains_cell(x, y)) return true;
      return layer.live_grid().at(x, y) == 0 && !layer.static_map()->obstacle(x, y) &&
             layer.observed(x, y) < since;
    };
    // Finely sampled, up to what it allows: no cell's square that the footprint meets needs seeing.
    const double step = resolution / footprint.circumscribed_radius() / 4.0;
    // The cells within 1.2 m of the pivot, which holds the footprint's circumscribed disc and a cell.
    const GridPoint g = grid.to_grid(pose.x, pose.y);
    const int reach = static_cast<int>(std::ceil(1.2 / resolution)) + 1;
    const int x0 = std::max(0, int(g.x) - reach), x1 = std::min(grid.width() - 1, int(g.x) + reach);
    const int y0 = std::max(0, int(g.y) - reach), y1 = std::min(grid.height() - 1, int(g.y) + reach);
    const double direction = turn > 0.0 ? 1.0 : -1.0;
    for (double a = 0.0; a <= got; a += step) {
      const std::vector<Vec2> at = footprint.at({pose.x, pose.y, pose.theta + direction * a});
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          double cx, cy;
          grid.cell_centre(x, y, cx, cy);
          if (norm(Vec2{cx - pose.x, cy - pose.y}) > 1.2) continue;
          const double h = resolution / 2.0;
          if (polygons_meet(at, {{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}}))
            ASSERT_FALSE(needs_seeing(x, y))
                << "trial " << trial << ": cell " << x << ", " << y << " at " << a;
        }
    }
    // Short of the whole turn, a cell that needs seeing comes within the slack a sample later.
    if (got < std::abs(turn)) {
      ++limited;
      const double next =
          std::min(std::abs(turn), got + resolution / footprint.circumscribed_radius() + 1e-9);
      bool found = false;
      for (double a = 0.0; a <= next && !found; a += step) {
        const std::vector<Vec2> at = footprint.at({pose.x, pose.y, pose.theta + direction * a});
        for (int y = y0; y <= y1 && !found; ++y)
          for (int x = x0; x <= x1 && !found; ++x) {
            double cx, cy;
            grid.cell_centre(x, y, cx, cy);
            found = distance_to_polygon(at, {cx, cy}) <= slack + 1e-9 && needs_seeing(x, y);
          }
      }
      EXPECT_TRUE(found) << "trial " << trial;
    } else {
      ++whole;
    }
  }
  EXPECT_GT(limited, 5);
}

TEST(ObservedTurn, AllSeenAllowsTheWholeTurnAndNothingSeenAlmostNone) {
  const auto shared = std::make_shared<const World>(empty_world(8.0, 8.0, 0.05));
  const Footprint footprint{{{-0.3, -0.35}, {0.9, -0.35}, {0.9, 0.35}, {-0.3, 0.35}}};
  const Pose pose{4.0, 4.0, 0.3};
  LiveLayerParams params;
  params.track_observed = true;
  LiveObstacleLayer layer(shared, params), untracked(shared, {});
  RangeScan scan;  // all round, nothing returned: clears every cell within 3 m
  scan.sensor = {4.0, 4.0, 0.0};
  scan.time = 1.0;
  scan.angle_min = -std::numbers::pi;
  scan.angle_increment = 2.0 * std::numbers::pi / 3600;
  scan.range_min = 0.05;
  scan.range_max = 3.0;
  scan.ranges.assign(3600, std::numeric_limits<float>::infinity());
  layer.integrate(scan);
  untracked.integrate(scan);
  for (const double turn : {0.5, -2.0, 4.0 * std::numbers::pi}) {
    EXPECT_EQ(observed_turn(layer, footprint, pose, turn, 1.0), std::abs(turn));
    EXPECT_LT(observed_turn(layer, footprint, pose, turn, 1.5), 0.1);  // seen, but too long ago
    EXPECT_LT(observed_turn(untracked, footprint, pose, turn, -1e300), 0.1);
  }
  EXPECT_EQ(observed_turn(layer, Footprint{}, pose, 2.0, 5.0), 2.0);  // a point sweeps nothing new
  EXPECT_THROW(observed_turn(layer, footprint, pose, 13.0, 0.0), InvalidArgument);
  EXPECT_THROW(observed_turn(layer, footprint, {NAN, 0.0, 0.0}, 1.0, 0.0), InvalidArgument);
}

}  // namespace
}  // namespace tentacles
