// obstacle_clearance(): the exact distance from a footprint to the obstacle squares, which tentacles_sim
// publishes on ~clearance, against brute force (every obstacle cell, no search window), on maps whose origin
// is shifted and rotated and with poses beyond the map's edge; and its place beside footprint_clearance()
// (which adds the edge and the boundaries) and CollisionChecker::clearance() (a lower bound).

#include <gtest/gtest.h>

#include <random>

#include "exact_geometry.hpp"
#include "random_worlds.hpp"
#include "tentacles/closed_loop.hpp"
#include "tentacles/error.hpp"
#include "tentacles/obstacle_clearance.hpp"
#include "tentacles/robot.hpp"

namespace tentacles {
namespace {

// Every obstacle cell's square, in the world frame, against the outline.
double brute_force(const World& world, const std::vector<Vec2>& outline, double limit) {
  const OccupancyGrid& grid = world.grid;
  double best = limit;
  for (int y = 0; y < grid.height(); ++y)
    for (int x = 0; x < grid.width(); ++x) {
      if (!is_obstacle(world, x, y)) continue;
      std::vector<Vec2> square(4);
      grid.to_world({double(x), double(y)}, square[0].x, square[0].y);
      grid.to_world({x + 1.0, double(y)}, square[1].x, square[1].y);
      grid.to_world({x + 1.0, y + 1.0}, square[2].x, square[2].y);
      grid.to_world({double(x), y + 1.0}, square[3].x, square[3].y);
      best = std::min(best, test::polygon_distance(outline, square));
    }
  return best;
}

// A 4 x 4 m map at 5 cm/cell, its origin shifted and rotated, with random occupied and unknown cells in
// clumps.
World random_rotated_world(std::mt19937_64& rng) {
  GridInfo info;
  info.width = info.height = 80;
  info.resolution = 0.05;
  info.origin = {test::uniform(rng, -3.0, 3.0), test::uniform(rng, -3.0, 3.0), test::uniform(rng, -3.2, 3.2)};
  World world;
  world.grid = OccupancyGrid(info);
  world.unknown_is_free = test::uniform(rng, 0.0, 1.0) < 0.5;
  const int clumps = static_cast<int>(test::uniform(rng, 1.0, 8.0));
  for (int c = 0; c < clumps; ++c) {
    const int x0 = static_cast<int>(test::uniform(rng, 0.0, 75.0)),
              y0 = static_cast<int>(test::uniform(rng, 0.0, 75.0));
    const int w = static_cast<int>(test::uniform(rng, 1.0, 6.0)),
              h = static_cast<int>(test::uniform(rng, 1.0, 6.0));
    const std::int8_t value =
        test::uniform(rng, 0.0, 1.0) < 0.7 ? OccupancyGrid::kOccupied : OccupancyGrid::kUnknown;
    for (int y = y0; y < std::min(80, y0 + h); ++y)
      for (int x = x0; x < std::min(80, x0 + w); ++x) world.grid.set(x, y, value);
  }
  return world;
}

TEST(ObstacleClearance, IsTheBruteForceDistanceToEveryObstacleSquare) {
  std::mt19937_64 rng(12);
  int near = 0, touching = 0, beyond_edge = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const World world = random_rotated_world(rng);
    const auto map = test::prepare(world);
    const Robot robot = trial % 4 == 0 ? point_robot() : norma();
    // Anywhere within 1 m of the map, off it too.
    double x = 0.0, y = 0.0;
    world.grid.to_world({test::uniform(rng, -20.0, 100.0), test::uniform(rng, -20.0, 100.0)}, x, y);
    const std::vector<Vec2> outline = robot.footprint.at({x, y, test::uniform(rng, -3.2, 3.2)});
    const double limit = trial % 2 == 0 ? 0.5 : 2.0;
    const double fast = obstacle_clearance(*map, outline, limit);
    EXPECT_NEAR(fast, brute_force(world, outline, limit), 1e-9) << "trial " << trial;
    EXPECT_LE(fast, limit);
    near += fast > 0.0 && fast < limit;
    touching += fast == 0.0;
    beyond_edge += !world.grid.contains(x, y);
  }
  EXPECT_GT(near, 60);  // the exact part, not only the limit
  EXPECT_GT(touching, 10);
  EXPECT_GT(beyond_edge, 30);
}

// Beside the two other clearances of the core: footprint_clearance() is this one with the map's edge and the
// boundaries added (equal wherever they are farther), and CollisionChecker::clearance() a lower bound of
// that.
TEST(ObstacleClearance, FootprintClearanceAddsTheEdgeAndTheCheckersBoundsIt) {
  std::mt19937_64 rng(13);
  int edge_nearer = 0, same = 0;
  for (int trial = 0; trial < 200; ++trial) {
    World world = test::random_small_world(rng, 6.0, 0.05, 6);
    const auto map = test::prepare(world);
    const Robot robot = trial % 4 == 0 ? point_robot() : norma();
    const CollisionChecker checker(map, robot);
    const Pose pose{test::uniform(rng, 0.2, 5.8), test::uniform(rng, 0.2, 5.8),
                    test::uniform(rng, -3.2, 3.2)};
    const std::vector<Vec2> outline = robot.footprint.at(pose);
    constexpr double kLimit = 1.0;
    const double obstacles = obstacle_clearance(*map, outline, kLimit);
    const double everything = footprint_clearance(checker, pose, kLimit);
    double edge = kLimit;
    for (const Vec2& v : outline) edge = std::min({edge, v.x, v.y, 6.0 - v.x, 6.0 - v.y});
    edge = std::max(edge, 0.0);
    EXPECT_NEAR(everything, std::min(obstacles, edge), 1e-9) << "trial " << trial;
    // The checker's bound, which counts the edge too and has no limit.
    if (checker.check_pose(pose) == Elimination::none)
      EXPECT_LE(std::min(checker.clearance(pose), kLimit), everything + 1e-12) << "trial " << trial;
    edge_nearer += edge < obstacles;
    same += edge >= obstacles;
  }
  EXPECT_GT(edge_nearer, 20);
  EXPECT_GT(same, 20);
}

TEST(ObstacleClearance, RefusesABadLimitOrOutline) {
  const auto map = test::prepare(empty_world(2.0, 2.0, 0.05));
  const std::vector<Vec2> point{{1.0, 1.0}};
  EXPECT_THROW(obstacle_clearance(*map, point, 0.0), InvalidArgument);
  EXPECT_THROW(obstacle_clearance(*map, point, 10.5), InvalidArgument);
  EXPECT_THROW(obstacle_clearance(*map, point, NAN), InvalidArgument);
  EXPECT_THROW(obstacle_clearance(*map, {}, 1.0), InvalidArgument);
  EXPECT_THROW(obstacle_clearance(*map, {{2e8, 0.0}}, 1.0), InvalidArgument);
  try {
    obstacle_clearance(*map, point, 11.0);
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "limit = 11: must be in (0, 10] m");
  }
  EXPECT_EQ(obstacle_clearance(*map, point, 1.0), 1.0);  // nothing on an empty map, its edge included
}

}  // namespace
}  // namespace tentacles
