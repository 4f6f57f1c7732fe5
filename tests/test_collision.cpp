#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <tuple>
#include <utility>

#include "exact_geometry.hpp"
#include "random_worlds.hpp"
#include "tentacles/collision.hpp"
#include "tentacles/error.hpp"
#include "tentacles/pattern.hpp"

namespace tentacles {
namespace {

using test::footprint_distance;

using test::random_small_world;
using test::uniform;

TEST(DistanceField, MatchesBruteForceOnRandomGrids) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 60; ++trial) {
    const int w = std::uniform_int_distribution<int>(1, 40)(rng),
              h = std::uniform_int_distribution<int>(1, 40)(rng);
    const double density = uniform(rng, 0.0, 0.2);
    std::vector<std::uint8_t> obstacle(w * h);
    for (auto& cell : obstacle) cell = uniform(rng, 0.0, 1.0) < density;
    const DistanceField field(obstacle, w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double best = INFINITY;
        for (int oy = 0; oy < h; ++oy)
          for (int ox = 0; ox < w; ++ox)
            if (obstacle[oy * w + ox]) best = std::min(best, std::hypot(double(x - ox), double(y - oy)));
        const std::uint16_t expected =
            std::isinf(best) ? DistanceField::kFar
                             : static_cast<std::uint16_t>(std::min(65535.0, std::floor(16.0 * best + 1e-9)));
        ASSERT_EQ(field.at(x, y), expected) << "trial " << trial << " cell " << x << "," << y;
      }
  }
}

TEST(CollisionMap, ObstacleBitsAndRowSpansMatchTheGrid) {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = std::uniform_int_distribution<int>(1, 200)(rng),
              h = std::uniform_int_distribution<int>(1, 6)(rng);
    auto world = std::make_shared<World>(empty_world(w * 0.1, h * 0.1, 0.1));
    world->unknown_is_free = trial % 2 == 0;
    const double density = uniform(rng, 0.0, 0.1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double u = uniform(rng, 0.0, 1.0);
        world->grid.set(x, y, u < density ? 100 : u < 2 * density ? -1 : 0);
      }
    const CollisionMap map(world);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(map.obstacle(x, y), is_obstacle(*world, x, y))
            << "trial " << trial << " cell " << x << "," << y;
      for (int span = 0; span < 50; ++span) {
        int x0 = std::uniform_int_distribution<int>(0, w - 1)(rng),
            x1 = std::uniform_int_distribution<int>(0, w - 1)(rng);
        if (x0 > x1) std::swap(x0, x1);
        bool any = false;
        for (int x = x0; x <= x1; ++x) any = any || is_obstacle(*world, x, y);
        ASSERT_EQ(map.obstacle_in_row(y, x0, x1), any)
            << "trial " << trial << " row " << y << " " << x0 << ".." << x1;
      }
    }
  }
}

TEST(Rasterize, MarksCellsThatMeetTheShapeAndNoFarOnes) {
  std::mt19937_64 rng(5);
  const double resolution = 0.1, half_diagonal = resolution * std::sqrt(0.5);
  for (int trial = 0; trial < 200; ++trial) {
    World world = random_small_world(rng, 6.0, resolution, 1);
    const Shape& shape = world.obstacles[0];
    for (int y = 0; y < world.grid.height(); ++y)
      for (int x = 0; x < world.grid.width(); ++x) {
        double cx, cy;
        world.grid.cell_centre(x, y, cx, cy);
        const double d = distance_to(shape, {cx, cy});
        if (d == 0.0) ASSERT_EQ(world.grid.at(x, y), OccupancyGrid::kOccupied) << "centre inside, not marked";
        if (d > half_diagonal + 1e-12)
          ASSERT_EQ(world.grid.at(x, y), OccupancyGrid::kFree) << "far cell marked";
      }
  }
}

// Whether the open square of cell (i, j) meets a shape, and by how much (its least overlap along the
// separating axes, in cells: positive when they meet, negative when they are apart), worked out in the grid's
// frame in long double: a disc by the nearest point of the square, a rectangle by the four axes of the two.
struct CellOverlap {
  bool meets;
  long double margin;
};

CellOverlap cell_overlap(const GridInfo& info, int i, int j, const Shape& shape) {
  using L = long double;
  const L c = std::cos(static_cast<L>(info.origin.theta)), s = std::sin(static_cast<L>(info.origin.theta));
  auto to_grid = [&](Vec2 p) {
    const L dx = static_cast<L>(p.x) - info.origin.x, dy = static_cast<L>(p.y) - info.origin.y;
    return std::pair<L, L>{(c * dx + s * dy) / info.resolution, (-s * dx + c * dy) / info.resolution};
  };
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    const auto [x, y] = to_grid(circle->centre);
    const L r = static_cast<L>(circle->radius) / info.resolution;
    const L nx = std::clamp<L>(x, i, i + 1), ny = std::clamp<L>(y, j, j + 1);
    const L margin = r - std::hypot(x - nx, y - ny);
    return {margin > 0, margin};
  }
  const auto& rectangle = std::get<Rectangle>(shape);
  const auto [x, y] = to_grid(rectangle.centre);
  const L yaw = static_cast<L>(rectangle.yaw) - info.origin.theta;
  const L ux = std::cos(yaw), uy = std::sin(yaw);
  const L hx = rectangle.length / (2 * static_cast<L>(info.resolution)),
          hy = rectangle.width / (2 * static_cast<L>(info.resolution));
  // The cell's axes: the rectangle's extent about its centre against the cell's side.
  const L ex = std::abs(hx * ux) + std::abs(hy * uy), ey = std::abs(hx * uy) + std::abs(hy * ux);
  L margin = std::min({x + ex - i, i + 1 - (x - ex), y + ey - j, j + 1 - (y - ey)});
  // The rectangle's axes: the cell's corners about the rectangle's centre against its half sides.
  for (const auto [ax, ay, half] : {std::tuple<L, L, L>{ux, uy, hx}, std::tuple<L, L, L>{-uy, ux, hy}}) {
    L lo = INFINITY, hi = -INFINITY;
    for (const auto [cx, cy] : {std::pair<L, L>{i, j}, {i + 1, j}, {i, j + 1}, {i + 1, j + 1}}) {
      const L projection = ax * (cx - x) + ay * (cy - y);
      lo = std::min(lo, projection), hi = std::max(hi, projection);
    }
    margin = std::min({margin, hi + half, half - lo});
  }
  return {margin > 0, margin};
}

// Walls a billion metres long and discs of a billion metres radius, centred up to 1e8 m away, on a map of 20
// x 10 m (rotated in half the cases): every cell that the shape meets is marked and no other, as the exact
// overlap on the map's own cells says. Cells within 1e-6 cells of touching could go either way in floating
// point.
TEST(Rasterize, HugeAndFarOffShapesMarkExactlyTheCellsTheyMeet) {
  std::mt19937_64 rng(71);
  int marked = 0, unmarked = 0, borderline = 0;
  for (int trial = 0; trial < 60; ++trial) {
    GridInfo info{200, 100, 0.1, {uniform(rng, -50, 50), uniform(rng, -50, 50), 0.0}};
    if (trial % 2) info.origin.theta = uniform(rng, -3.2, 3.2);
    OccupancyGrid grid(info);
    // A point on the map the shape's edge passes near, and a direction to put the shape's centre in.
    double px, py;
    grid.to_world({uniform(rng, 0, 200), uniform(rng, 0, 100)}, px, py);
    const double size = std::pow(10.0, uniform(rng, 1.0, 9.0));
    const double direction = uniform(rng, -3.2, 3.2);
    Shape shape;
    if (trial % 3 == 0) {
      // The circle's edge passes within a few metres of the point, its centre up to 1e8 m off.
      const double radius = std::min(size, 9e7);
      const double off = radius + uniform(rng, -5.0, 5.0);
      shape = Circle{{px + off * std::cos(direction), py + off * std::sin(direction)}, radius};
    } else {
      // A wall through the point, its centre up to 1e8 m along it.
      const double along = uniform(rng, -0.5, 0.5) * std::min(size, 1.8e8);
      shape = Rectangle{{px + along * std::cos(direction), py + along * std::sin(direction)},
                        size,
                        uniform(rng, 0.05, 3.0),
                        direction};
    }
    rasterize(grid, shape);
    for (int j = 0; j < info.height; ++j)
      for (int i = 0; i < info.width; ++i) {
        const CellOverlap exact = cell_overlap(info, i, j, shape);
        const bool is_marked = grid.at(i, j) == OccupancyGrid::kOccupied;
        if (std::abs(exact.margin) < 1e-6) {
          ++borderline;
          continue;
        }
        ASSERT_EQ(is_marked, exact.meets) << "trial " << trial << " cell " << i << "," << j << " margin "
                                          << static_cast<double>(exact.margin);
        (is_marked ? marked : unmarked)++;
      }
  }
  EXPECT_GT(marked, 50000);
  EXPECT_GT(unmarked, 50000);
  EXPECT_LT(borderline, 10);
}

TEST(CollisionChecker, AgreesWithExactGeometryWithinOneCell) {
  std::mt19937_64 rng(17);
  int collisions = 0, free_poses = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double resolution = trial % 2 ? 0.05 : 0.02;
    auto world = std::make_shared<World>(random_small_world(rng, 8.0, resolution, 6));
    auto map = std::make_shared<const CollisionMap>(world);
    for (const Robot& robot : {norma(), point_robot()}) {
      const CollisionChecker checker(map, robot);
      for (int pose_trial = 0; pose_trial < 50; ++pose_trial) {
        const Pose pose{uniform(rng, 1.0, 7.0), uniform(rng, 1.0, 7.0), uniform(rng, -3.2, 3.2)};
        const Elimination verdict = checker.check_pose(pose);
        const double exact = footprint_distance(robot.footprint.at(pose), world->obstacles);
        // The grid is conservative: any true overlap is found; anything found is within a cell diagonal.
        if (exact == 0.0) EXPECT_EQ(verdict, Elimination::obstacle) << "missed an overlap";
        if (verdict == Elimination::obstacle) EXPECT_LE(exact, std::sqrt(2.0) * resolution + 1e-9);
        if (exact > std::sqrt(2.0) * resolution) EXPECT_EQ(verdict, Elimination::none);
        (verdict == Elimination::obstacle ? collisions : free_poses)++;
      }
    }
  }
  // Both outcomes were exercised.
  EXPECT_GT(collisions, 500);
  EXPECT_GT(free_poses, 500);
}

TEST(CollisionChecker, OffMapAndBoundaryHaveTheirOwnReasons) {
  auto world = std::make_shared<World>(empty_world(20.0, 10.0, 0.05));
  world->boundaries.push_back({{{0.0, 2.0}, {20.0, 2.0}}, DrivableSide::left});  // drive above y = 2
  const CollisionChecker checker(std::make_shared<const CollisionMap>(world), norma());
  EXPECT_EQ(checker.check_pose({10.0, 5.0, 0.0}), Elimination::none);
  EXPECT_EQ(checker.check_pose({10.0, 2.2, 0.0}),
            Elimination::boundary);  // the chair's side touches the line
  EXPECT_EQ(checker.check_pose({10.0, 1.0, 0.0}), Elimination::boundary);  // beyond it
  EXPECT_EQ(checker.check_pose({19.8, 5.0, 0.0}), Elimination::off_map);
  EXPECT_EQ(checker.check_pose({-1.0, 5.0, 0.0}), Elimination::off_map);
}

TEST(CollisionChecker, SweepDoesNotTunnelThroughAOneCellWall) {
  for (double resolution : {0.02, 0.05, 0.2}) {
    auto world = std::make_shared<World>(empty_world(30.0, 10.0, resolution));
    // A wall one cell thick across the path at x = 12.
    for (int y = 0; y < world->grid.height(); ++y)
      world->grid.set(static_cast<int>(12.0 / resolution), y, 100);
    const CollisionChecker fast(std::make_shared<const CollisionMap>(world), point_robot(), CheckMode::fast);
    const Tentacle straight(Method::classic, {{1.0, 5.0, 0.0}, 0.0}, TentacleSpec{40, 1.0, 0.0, 20.0, 0.2});
    const SweepResult result = fast.sweep(straight, straight.length());
    EXPECT_EQ(result.reason, Elimination::obstacle) << resolution;
    EXPECT_NEAR(result.arc_length, 11.0, resolution + 0.02);
    EXPECT_LT(result.exact_checks, result.samples / 4) << "the distance field should let it skip";
  }
}

TEST(CollisionChecker, FastAndReferenceSweepsAgree) {
  // 2000 seeded random states on 100 random maps, four random tentacles of each state's pattern.
  std::mt19937_64 rng(29);
  const PatternParams params;
  int eliminated = 0, cases = 0;
  for (int trial = 0; trial < 100; ++trial) {
    auto world = std::make_shared<World>(random_small_world(rng, 40.0, 0.05, 25));
    if (trial % 3 == 0)
      world->boundaries.push_back(
          {{{0.0, uniform(rng, 2, 10)}, {40.0, uniform(rng, 2, 10)}}, DrivableSide::left});
    auto map = std::make_shared<const CollisionMap>(world);
    const Robot robot = trial % 2 ? norma() : point_robot();
    const CollisionChecker fast(map, robot, CheckMode::fast), reference(map, robot, CheckMode::reference);
    for (int state_trial = 0; state_trial < 20; ++state_trial) {
      const MotionState start = test::random_state_in_40m_world(rng);
      const int k = std::uniform_int_distribution<int>(0, 6)(rng);
      const std::vector<Tentacle> pattern = make_pattern(params, Robot{}.rotational_acceleration,
                                                         Method::modified, start, k, uniform(rng, 0.4, 1.0));
      for (int pick = 0; pick < 4; ++pick) {
        const Tentacle& t = pattern[std::uniform_int_distribution<std::size_t>(0, pattern.size() - 1)(rng)];
        const double up_to = uniform(rng, 0.5, 1.0) * t.length();
        const SweepResult a = fast.sweep(t, up_to), b = reference.sweep(t, up_to);
        ASSERT_EQ(a.reason, b.reason)
            << "trial " << trial << " state " << state_trial << " tentacle " << t.index();
        ASSERT_DOUBLE_EQ(a.arc_length, b.arc_length);
        ASSERT_LE(a.exact_checks, b.exact_checks);
        eliminated += a.reason != Elimination::none;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 8000);
  EXPECT_GT(eliminated, cases / 10);
  EXPECT_LT(eliminated, cases * 9 / 10);
}

TEST(CollisionChecker, CheckSampleGivesTheSweepsVerdictAtThatSample) {
  std::mt19937_64 rng(37);
  const PatternParams params;
  int blocked = 0, free = 0;
  for (int trial = 0; trial < 30; ++trial) {
    auto map = std::make_shared<const CollisionMap>(
        std::make_shared<const World>(random_small_world(rng, 40.0, 0.05, 25)));
    const CollisionChecker checker(map, trial % 2 ? norma() : point_robot());
    for (int state_trial = 0; state_trial < 10; ++state_trial) {
      const MotionState start = test::random_state_in_40m_world(rng);
      const std::vector<Tentacle> pattern =
          make_pattern(params, Robot{}.rotational_acceleration, Method::modified, start,
                       std::uniform_int_distribution<int>(0, 6)(rng), 0.5);
      for (int pick = 0; pick < 4; ++pick) {
        const Tentacle& t = pattern[std::uniform_int_distribution<std::size_t>(0, pattern.size() - 1)(rng)];
        const double up_to = uniform(rng, 0.3, 1.0) * t.length();
        const SweepResult sweep = checker.sweep(t, up_to);
        if (sweep.reason != Elimination::none) {
          // The first failing sample fails alone too, for the same reason.
          EXPECT_EQ(checker.check_sample(t, up_to, sweep.arc_length), sweep.reason) << "trial " << trial;
          ++blocked;
        } else {
          // Every sample of a free sweep is free, wherever it is asked for (beyond the ends: the end
          // samples).
          for (double near : {-1.0, 0.0, uniform(rng, 0.0, up_to), up_to, up_to + 1.0})
            EXPECT_EQ(checker.check_sample(t, up_to, near), Elimination::none) << "trial " << trial;
          ++free;
        }
      }
    }
  }
  EXPECT_GT(blocked, 100);
  EXPECT_GT(free, 100);
  const Tentacle t(Method::modified, {{20.0, 20.0, 0.0}, 0.0}, {0, 1.0, 0.1, 5.0, 0.2});
  const CollisionChecker checker(
      std::make_shared<const CollisionMap>(std::make_shared<const World>(empty_world(40.0, 40.0, 0.1))),
      norma());
  EXPECT_THROW(checker.check_sample(t, 5.0, std::nan("")), InvalidArgument);
  EXPECT_THROW(checker.check_sample(t, -1.0, 1.0), InvalidArgument);
}

}  // namespace
}  // namespace tentacles

namespace tentacles {
namespace {

// Issue 13 point 7: the sweeps of one step share a SweepMemo (the sample at s = 0, the stretches of the
// shared clothoids proven free). Over seeded random states close to obstacles, every tentacle of a
// chair-sized pattern, in a random order, swept fast with one memo a state gives the reference's verdict,
// where it fails and how far it is free; and the memo saves work.
TEST(SweepMemo, SweepsThatShareAMemoAgreeWithTheReference) {
  std::mt19937_64 rng(71);
  PatternParams params;
  params.length_scale = 0.1;
  int states = 0, blocked_at_start = 0, eliminated = 0, free = 0;
  long exact_with_memo = 0, exact_without = 0;
  for (int trial = 0; trial < 24; ++trial) {
    auto map = std::make_shared<const CollisionMap>(
        std::make_shared<const World>(random_small_world(rng, 40.0, 0.05, 60)));
    const Robot robot = trial % 2 ? norma() : padded_robot(jackal(), 0.05);
    const CollisionChecker fast(map, robot, CheckMode::fast), reference(map, robot, CheckMode::reference);
    for (int picked = 0, tries = 0; picked < 4 && tries < 400; ++tries) {
      MotionState start = test::random_state_in_40m_world(rng);
      start.yaw_rate = uniform(rng, -0.6, 0.6);
      // In the clutter: free within 0.3 m of an obstacle, or (one in four) overlapping one already.
      const bool overlaps = fast.check_pose(start.pose) != Elimination::none;
      if (overlaps ? picked % 4 != 3 : fast.clearance(start.pose) >= 0.3) continue;
      ++picked;
      ++states;
      blocked_at_start += overlaps;
      std::vector<Tentacle> pattern =
          make_pattern(params, robot.rotational_acceleration, Method::modified, start,
                       std::uniform_int_distribution<int>(0, 6)(rng), uniform(rng, 0.4, 1.0));
      std::shuffle(pattern.begin(), pattern.end(), rng);
      SweepMemo memo;
      for (const Tentacle& t : pattern) {
        const SweepResult a = fast.sweep(t, t.length(), &memo), b = reference.sweep(t, t.length());
        const SweepResult c = fast.sweep(t, t.length());
        ASSERT_EQ(a.reason, b.reason) << "trial " << trial << " tentacle " << t.index();
        ASSERT_DOUBLE_EQ(a.arc_length, b.arc_length) << "trial " << trial << " tentacle " << t.index();
        ASSERT_DOUBLE_EQ(a.free_length, b.free_length) << "trial " << trial << " tentacle " << t.index();
        ASSERT_LE(a.visited, b.visited);
        exact_with_memo += a.exact_checks;
        exact_without += c.exact_checks;
        (a.reason == Elimination::none ? free : eliminated)++;
      }
    }
  }
  EXPECT_GE(states, 80);
  EXPECT_GE(blocked_at_start, 10);
  EXPECT_GT(eliminated, 2000);
  EXPECT_GT(free, 1000);
  EXPECT_LT(exact_with_memo, exact_without);
  // A memo is one checker's.
  auto map = std::make_shared<const CollisionMap>(
      std::make_shared<const World>(random_small_world(rng, 40.0, 0.05, 10)));
  const CollisionChecker one(map, norma()), other(map, norma());
  const Tentacle t(Method::modified, {{20.0, 20.0, 0.0}, 0.3}, {0, 1.0, 0.5, 2.0, 0.2});
  SweepMemo memo;
  one.sweep(t, 2.0, &memo);
  EXPECT_THROW(other.sweep(t, 2.0, &memo), InvalidArgument);
}

}  // namespace
}  // namespace tentacles
