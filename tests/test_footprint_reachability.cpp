// Issue 13 point 7 (MRPB): whether Norma's rectangle can get from a start to a goal at all. The verdicts are
// checked against closed forms (a rectangle round an L-corner, through a slot, turning in a dead end) and,
// on seeded random worlds, against each other and against a dense re-check of every path found.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "random_worlds.hpp"
#include "tentacles/error.hpp"
#include "tentacles/footprint_reachability.hpp"

namespace tentacles {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kCell = 0.05;

// A world of obstacle cells with free rectangles [x0, x1] x [y0, y1] carved out (multiples of the cell).
struct Carve {
  double x0, y0, x1, y1;
};
World carved_world(double width, double height, const std::vector<Carve>& rooms) {
  World world = empty_world(width, height, kCell);
  OccupancyGrid& grid = world.grid;
  for (int j = 0; j < grid.height(); ++j)
    for (int i = 0; i < grid.width(); ++i) grid.set(i, j, 100);
  for (const Carve& r : rooms)
    for (int j = static_cast<int>(std::lround(r.y0 / kCell)); j < std::lround(r.y1 / kCell); ++j)
      for (int i = static_cast<int>(std::lround(r.x0 / kCell)); i < std::lround(r.x1 / kCell); ++i)
        grid.set(i, j, 0);
  return world;
}

// Every pose along the path, 1 mm and 0.5 mrad apart, is free for the footprint, each step is one of the
// three motions a differential drive makes (reconstructed here from its two ends), and the last pose is at
// the goal.
void expect_path_free(const CollisionMap& map_ref, std::shared_ptr<const CollisionMap> map,
                      const Footprint& footprint, const FootprintPath& path, Vec2 goal,
                      const ReachabilityParams& params) {
  (void)map_ref;
  Robot robot;
  robot.footprint = footprint;
  const CollisionChecker exact(map, robot);
  ASSERT_GE(path.poses.size(), 1u);
  for (std::size_t n = 0; n + 1 < path.poses.size(); ++n) {
    const Pose a = path.poses[n], b = path.poses[n + 1];
    const double turn = std::remainder(b.theta - a.theta, 2.0 * kPi);
    const double chord = std::hypot(b.x - a.x, b.y - a.y);
    const int samples = 1 + static_cast<int>(std::max(chord / 0.001, std::abs(turn) / 0.0005));
    for (int k = 0; k <= samples; ++k) {
      const double t = 1.0 * k / samples;
      Pose p;
      if (chord < 1e-9) {
        p = {a.x, a.y, a.theta + t * turn};  // a turn on the spot
      } else if (std::abs(turn) < 1e-12) {
        // Straight: along the heading, forward or backward.
        ASSERT_NEAR(std::abs(std::cos(a.theta) * (b.y - a.y) - std::sin(a.theta) * (b.x - a.x)), 0.0, 1e-9);
        p = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta};
      } else {
        // An arc: the chord points along the mean heading (forward) or against it (backward).
        const double mean = a.theta + turn / 2.0;
        const double along = std::cos(mean) * (b.x - a.x) + std::sin(mean) * (b.y - a.y);
        ASSERT_NEAR(std::abs(along), chord, 1e-9) << "step " << n << " is not an arc";
        const double length = std::copysign(chord * (turn / 2.0) / std::sin(turn / 2.0), along);
        const double curvature = turn / length, theta = a.theta + t * turn;
        p = {a.x + (std::sin(theta) - std::sin(a.theta)) / curvature,
             a.y - (std::cos(theta) - std::cos(a.theta)) / curvature, theta};
      }
      ASSERT_EQ(exact.check_pose(p), Elimination::none) << "step " << n << " at " << t;
    }
  }
  const Pose last = path.poses.back();
  EXPECT_LE(std::hypot(last.x - goal.x, last.y - goal.y), params.goal_radius);
  if (params.goal_heading)
    EXPECT_LE(std::abs(std::remainder(last.theta - *params.goal_heading, 2.0 * kPi)),
              params.heading_tolerance + 1e-9);
}

ReachabilityParams fine() {
  ReachabilityParams p;
  p.position_step = 0.02;
  p.headings = 180;  // 2°
  return p;
}

TEST(Shrink, PushesEveryEdgeInByTheMargin) {
  const Footprint shrunk = shrink(norma().footprint, 0.05);
  ASSERT_EQ(shrunk.vertices.size(), 4u);
  for (const Vec2& v : shrunk.vertices) {
    EXPECT_NEAR(std::abs(v.x), 0.915 / 2 - 0.05, 1e-12);
    EXPECT_NEAR(std::abs(v.y), 0.635 / 2 - 0.05, 1e-12);
  }
  EXPECT_TRUE(shrink(norma().footprint, 0.32).is_point());  // wider than half the width: nothing left
  // A triangle: its erosion is the similar triangle about the incentre, r - m over r times as large.
  const Footprint triangle{{{0.0, 0.0}, {3.0, 0.0}, {0.0, 4.0}}};  // incircle radius 1 at (1, 1)
  const Footprint t = shrink(triangle, 0.25);
  ASSERT_EQ(t.vertices.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2 expected{1.0 + 0.75 * (triangle.vertices[k].x - 1.0),
                        1.0 + 0.75 * (triangle.vertices[k].y - 1.0)};
    EXPECT_NEAR(t.vertices[k].x, expected.x, 1e-12);
    EXPECT_NEAR(t.vertices[k].y, expected.y, 1e-12);
  }
}

// A w x L rectangle turns round a right-angle corner between corridors of width a only if it fits there at
// 45°: L <= 2 (a √2 - w). For Norma (0.635 x 0.915 m) that is a >= 0.7725 m. At a = 0.70 m even the footprint
// shrunk by the relaxation's margin (2.4 cm at 2 cm and 2°, a critical width of 0.722 m) cannot: proven
// unreachable. At 0.85 m there is 22 cm of length to spare: a path, checked densely.
TEST(FootprintReachability, TheLCornerBoundDecides) {
  for (const double a : {0.70, 0.85}) {
    const auto map =
        test::prepare(carved_world(3.5, 3.5, {{0.25, 0.5, 2.0 + a, 0.5 + a}, {2.0, 0.5, 2.0 + a, 3.4}}));
    const Pose start{0.9, 0.5 + a / 2, 0.0};
    const Vec2 goal{2.0 + a / 2, 2.9};
    ReachabilityParams params = fine();
    params.goal_radius = 0.2;
    const ReachabilityResult r = footprint_reachability(map, norma().footprint, start, goal, params);
    if (a < 0.7725) {
      EXPECT_EQ(r.verdict, Reachability::unreachable) << a << ": " << r.reason;
      EXPECT_NEAR(r.relaxed.margin,
                  0.02 * std::sqrt(0.5) + 2 * std::hypot(0.4575, 0.3175) * std::sin(kPi / 360), 1e-12);
      // It gets as far as the corner: its nearest pose lies in the horizontal leg or the corner square.
      EXPECT_LT(r.relaxed.closest.y, 0.5 + a + 0.3) << a;
    } else {
      ASSERT_EQ(r.verdict, Reachability::reachable) << a << ": " << r.reason;
      expect_path_free(*map, map, norma().footprint, r.path, goal, params);
      EXPECT_GT(r.tightest_clearance, 0.0);
      EXPECT_LT(r.tightest_clearance, (a - 0.635) / 2 + 1e-9);  // at most what the corridor leaves a side
    }
  }
}

// A slot narrower than the footprint's width (0.635 m) blocks it at every heading; a wider one lets it
// through, head on. At 5 cm and 5°, the relaxation's footprint is 0.515 m wide: it proves a 0.50 m slot
// closed.
TEST(FootprintReachability, ASlotNarrowerThanTheWidthBlocks) {
  for (const double gap : {0.50, 0.75}) {
    const double left = 1.5 - gap / 2;
    const auto map = test::prepare(
        carved_world(3.0, 4.5, {{0.1, 0.1, 2.9, 2.0}, {left, 2.0, left + gap, 2.2}, {0.1, 2.2, 2.9, 4.4}}));
    ReachabilityParams params;
    params.goal_radius = 0.2;
    const Vec2 goal{1.5, 3.5};
    const ReachabilityResult r =
        footprint_reachability(map, norma().footprint, {1.5, 0.8, kPi / 2}, goal, params);
    if (gap < 0.635) {
      EXPECT_EQ(r.verdict, Reachability::unreachable) << gap << ": " << r.reason;
    } else {
      ASSERT_EQ(r.verdict, Reachability::reachable) << gap << ": " << r.reason;
      expect_path_free(*map, map, norma().footprint, r.path, goal, params);
    }
  }
}

// Reversing its heading in a corridor of width a, the rectangle passes every heading in between, and at the
// heading θ it spans w |cos θ| + L |sin θ| across the corridor, at most √(w² + L²) = 1.114 m. A dead end
// 0.95 m wide: no way to face out (even shrunk by the relaxation's 3.6 cm at 3 cm and 3° it spans 1.014 m);
// 1.2 m: a turn on the spot.
TEST(FootprintReachability, AHalfTurnInADeadEndNeedsTheDiagonal) {
  for (const double a : {0.95, 1.2}) {
    const auto map = test::prepare(carved_world(4.0, 2.0, {{0.2, 0.5, 3.8, 0.5 + a}}));
    const Pose start{2.0, 0.5 + a / 2, 0.0};
    ReachabilityParams params;
    params.position_step = 0.03;
    params.headings = 120;
    params.goal_radius = 0.3;
    params.goal_heading = kPi;
    params.heading_tolerance = 0.1;
    const Vec2 goal{2.0, 0.5 + a / 2};
    const ReachabilityResult r = footprint_reachability(map, norma().footprint, start, goal, params);
    if (a < std::hypot(0.915, 0.635)) {
      EXPECT_EQ(r.verdict, Reachability::unreachable) << a << ": " << r.reason;
      // Without the heading, it is there already.
      params.goal_heading.reset();
      EXPECT_EQ(footprint_reachability(map, norma().footprint, start, goal, params).verdict,
                Reachability::reachable);
    } else {
      ASSERT_EQ(r.verdict, Reachability::reachable) << a << ": " << r.reason;
      expect_path_free(*map, map, norma().footprint, r.path, goal, params);
    }
  }
}

// Seeded random worlds at 0.1 m cells: every path found is free when re-checked densely and ends at the goal;
// the relaxation never proves unreachable what a path reaches (checked both ways: for a reachable verdict the
// relaxed search is run too, and for an unreachable one a finer path search must find nothing).
TEST(FootprintReachability, VerdictsHoldOnRandomWorlds) {
  std::mt19937_64 rng(13);
  int reachable = 0, unreachable = 0, unknown = 0;
  ReachabilityParams params;
  params.position_step = 0.1;
  params.headings = 36;
  params.goal_radius = 0.3;
  for (int n = 0; n < 60; ++n) {
    const World world = test::random_small_world(rng, 5.0, 0.1, 5);
    const auto map = test::prepare(world);
    Robot robot;
    robot.footprint = norma().footprint;
    const CollisionChecker exact(map, robot);
    const Pose start{test::uniform(rng, 0.8, 4.2), test::uniform(rng, 0.8, 4.2),
                     test::uniform(rng, -kPi, kPi)};
    const Vec2 goal{test::uniform(rng, 0.8, 4.2), test::uniform(rng, 0.8, 4.2)};
    if (exact.check_pose(start) != Elimination::none) continue;
    const ReachabilityResult r = footprint_reachability(map, robot.footprint, start, goal, params);
    if (r.verdict == Reachability::reachable) {
      ++reachable;
      expect_path_free(*map, map, robot.footprint, r.path, goal, params);
      EXPECT_TRUE(relaxed_reachability(map, robot.footprint, start, goal, params).goal_reached) << n;
    } else if (r.verdict == Reachability::unreachable) {
      ++unreachable;
      ReachabilityParams finer = params;
      finer.position_step = 0.05;
      finer.headings = 72;
      finer.max_states = 200'000;  // the worlds are 5 m: a search that gives up has searched their free poses
      EXPECT_FALSE(find_footprint_path(map, robot.footprint, start, goal, finer).found) << n;
    } else {
      ++unknown;
    }
  }
  RecordProperty("reachable", reachable);
  RecordProperty("unreachable", unreachable);
  RecordProperty("unknown", unknown);
  EXPECT_GE(reachable, 8) << unreachable << " unreachable, " << unknown << " unknown";
  EXPECT_GE(unreachable, 3) << reachable << " reachable, " << unknown << " unknown";
}

TEST(FootprintReachability, BadParamsAreNamed) {
  const auto map = test::prepare(empty_world(2.0, 2.0, 0.1));
  ReachabilityParams params;
  params.position_step = 0.001;
  EXPECT_THROW(footprint_reachability(map, norma().footprint, {1, 1, 0}, {1.5, 1.5}, params),
               InvalidArgument);
  params = {};
  params.headings = 4;
  try {
    validate(params);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "headings = 4: must be in 8..1440");
  }
  params = {};
  EXPECT_THROW(footprint_reachability(map, norma().footprint, {1, 1, 0}, {5.0, 1.5}, params),
               InvalidArgument);
  // A start whose footprint leaves the map: no verdict, and why.
  const ReachabilityResult r =
      footprint_reachability(map, norma().footprint, {0.1, 1, 0}, {1.5, 1.5}, params);
  EXPECT_EQ(r.verdict, Reachability::unknown);
  EXPECT_EQ(r.reason, "the footprint at the start collides");
}

}  // namespace
}  // namespace tentacles
