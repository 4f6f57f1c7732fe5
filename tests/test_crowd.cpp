// Issue 14 point 2: the simulator's pedestrians, unmapped obstacles and laser (crowd.hpp), against brute
// force and closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "crowd_worlds.hpp"
#include "random_worlds.hpp"
#include "tentacles/crowd.hpp"
#include "tentacles/error.hpp"

namespace tentacles {
namespace {

using test::uniform;

// Whether a point lies inside an obstacle cell of the map or one of the shapes.
bool inside_anything(const World& world, const std::vector<Shape>& shapes, Vec2 p) {
  const GridPoint g = world.grid.to_grid(p.x, p.y);
  const int x = static_cast<int>(std::floor(g.x)), y = static_cast<int>(std::floor(g.y));
  if (world.grid.contains_cell(x, y) && is_obstacle(world, x, y)) return true;
  for (const Shape& shape : shapes)
    if (distance_to(shape, p) == 0.0) return true;
  return false;
}

// A random world of 12 x 12 m with shapes, a grid turned by a random heading, and loose shapes beside it.
struct ScanCase {
  World world;
  std::vector<Shape> shapes;
  Pose laser;
};

ScanCase random_scan_case(std::mt19937_64& rng) {
  ScanCase c;
  c.world = test::random_small_world(rng, 12.0, uniform(rng, 0.03, 0.1), 10);
  for (int i = 0; i < 6; ++i) {
    const Vec2 centre{uniform(rng, -1.0, 13.0), uniform(rng, -1.0, 13.0)};
    if (uniform(rng, 0.0, 1.0) < 0.5)
      c.shapes.push_back(Circle{centre, uniform(rng, 0.1, 0.5)});
    else
      c.shapes.push_back(
          Rectangle{centre, uniform(rng, 0.1, 1.0), uniform(rng, 0.1, 1.0), uniform(rng, -3, 3)});
  }
  // Now and then off the map, where the laser sees only the shapes and what the map holds ahead of it.
  c.laser = {uniform(rng, -1.0, 13.0), uniform(rng, -1.0, 13.0), uniform(rng, -3.2, 3.2)};
  return c;
}

TEST(SimulatedScan, EachRangeIsWhereDenseSamplingAlongTheBeamFirstMeetsSomething) {
  std::mt19937_64 rng(1401);
  constexpr double kStep = 2e-3;  // [m] between samples along a beam
  int beams = 0, hits = 0, agree = 0;
  for (int n = 0; n < 16; ++n) {
    const ScanCase c = random_scan_case(rng);
    Crowd crowd;
    crowd.unmapped = c.shapes;
    LidarParams lidar;
    lidar.beams = 121;
    lidar.range_max = 6.0;
    lidar.range_min = 0.0;
    lidar.range_noise = 0.0;
    const RangeScan scan = simulate_scan(c.world, crowd, c.laser, 0.0, lidar);
    ASSERT_EQ(scan.ranges.size(), 121u);
    for (std::size_t i = 0; i < scan.ranges.size(); ++i, ++beams) {
      const double angle = c.laser.theta + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
      const Vec2 d{std::cos(angle), std::sin(angle)};
      const Vec2 o{c.laser.x, c.laser.y};
      const double exact = cast_ray(c.world, c.shapes, o, angle, lidar.range_max);
      EXPECT_EQ(static_cast<float>(exact), scan.ranges[i]);
      // The brute force: the first sample inside something.
      double sampled = INFINITY;
      for (double t = 0.0; t <= lidar.range_max; t += kStep)
        if (inside_anything(c.world, c.shapes, o + t * d)) {
          sampled = t;
          break;
        }
      // Nothing the sampling found lies before the exact range, and what the exact range found is there: a
      // hair beyond it the beam is inside something (or grazes a shape).
      EXPECT_LE(exact, sampled + 1e-9) << "case " << n << " beam " << i;
      if (std::isfinite(exact)) {
        ++hits;
        const Vec2 beyond = o + (exact + 1e-7) * d;
        bool grazes = false;
        for (const Shape& shape : c.shapes) grazes = grazes || distance_to(shape, beyond) < 1e-6;
        EXPECT_TRUE(inside_anything(c.world, c.shapes, beyond) || grazes) << "case " << n << " beam " << i;
      }
      if ((std::isinf(exact) && std::isinf(sampled)) || std::abs(exact - sampled) <= kStep) ++agree;
    }
  }
  EXPECT_GT(hits, beams / 3);  // the cases see things
  // The sampling misses only what it steps over (a beam through a corner shorter than a step).
  EXPECT_GE(agree, beams * 99 / 100);
}

TEST(SimulatedScan, RangesAreExactAgainstAWallAtAKnownDistance) {
  // A wall of cells from x = 5 m on, 0.05 m cells: a beam at angle a from (1, 5) meets it at 4 / cos a.
  World world = empty_world(10.0, 10.0, 0.05);
  rasterize(world.grid, Rectangle{{7.5, 5.0}, 5.0, 10.0, 0.0});
  LidarParams lidar;
  lidar.beams = 61;
  lidar.field_of_view = 1.0;
  lidar.range_noise = 0.0;
  const RangeScan scan = simulate_scan(world, {}, {1.0, 5.0, 0.0}, 0.0, lidar);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    EXPECT_NEAR(scan.ranges[i], 4.0 / std::cos(a), 1e-5);
  }
  // Beyond range_max: +inf.
  lidar.range_max = 3.0;
  for (float r : simulate_scan(world, {}, {1.0, 5.0, 0.0}, 0.0, lidar).ranges) EXPECT_TRUE(std::isinf(r));
}

TEST(SimulatedScan, SeesPedestriansWhereTheyAreAtTheScansTime) {
  World world = empty_world(20.0, 10.0, 0.05);
  Crowd crowd;
  Pedestrian walker;
  walker.from = {10.0, 1.0};
  walker.to = {10.0, 9.0};
  walker.speed = 1.4;
  crowd.people.push_back(walker);
  LidarParams lidar;
  lidar.beams = 1;
  lidar.range_noise = 0.0;
  lidar.range_max = 30.0;
  // At t = 4 / 1.4 s the walker is at (10, 5), across the beam from (2, 5): 8 - 0.3 m away.
  const double t = 4.0 / 1.4;
  EXPECT_NEAR(simulate_scan(world, crowd, {2.0, 5.0, 0.0}, t, lidar).ranges[0], 7.7, 1e-5);
  EXPECT_TRUE(std::isinf(simulate_scan(world, crowd, {2.0, 5.0, 0.0}, 0.0, lidar).ranges[0]));
}

TEST(SimulatedScan, NoiseIsSeededAndHasTheGivenDeviation) {
  World world = empty_world(20.0, 20.0, 0.05);
  rasterize(world.grid, Circle{{10.0, 10.0}, 8.0});
  for (int x = 0; x < world.grid.width(); ++x)  // a ring: the laser at its centre sees a wall all round
    for (int y = 0; y < world.grid.height(); ++y) {
      double cx, cy;
      world.grid.cell_centre(x, y, cx, cy);
      if (std::hypot(cx - 10.0, cy - 10.0) < 7.0) world.grid.set(x, y, OccupancyGrid::kFree);
    }
  LidarParams lidar;
  lidar.beams = 1081;
  lidar.field_of_view = 2.0 * std::numbers::pi;
  lidar.range_noise = 0.02;
  LidarParams exact = lidar;
  exact.range_noise = 0.0;
  const Pose at{10.0, 10.0, 0.3};
  const RangeScan truth = simulate_scan(world, {}, at, 0.0, exact);
  const RangeScan a = simulate_scan(world, {}, at, 0.0, lidar, 7);
  EXPECT_EQ(a.ranges, simulate_scan(world, {}, at, 0.0, lidar, 7).ranges);
  EXPECT_NE(a.ranges, simulate_scan(world, {}, at, 0.0, lidar, 8).ranges);
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < a.ranges.size(); ++i) {
    ASSERT_TRUE(std::isfinite(truth.ranges[i]));
    const double e = static_cast<double>(a.ranges[i]) - truth.ranges[i];
    sum += e, sum2 += e * e;
  }
  const double n = static_cast<double>(a.ranges.size());
  const double mean = sum / n, deviation = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * 0.02 / std::sqrt(n));
  EXPECT_NEAR(deviation, 0.02, 0.02 * 0.1);
}

TEST(Pedestrian, WalksBackAndForthAtItsSpeed) {
  Pedestrian p;
  p.from = {0.0, 0.0};
  p.to = {3.0, 4.0};  // 5 m
  p.speed = 1.0;
  p.phase = 1.0;
  auto near = [](Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y) < 1e-12; };
  EXPECT_TRUE(near(position(p, 0.0), {0.6, 0.8}));
  EXPECT_TRUE(near(position(p, 4.0), {3.0, 4.0}));
  EXPECT_TRUE(near(position(p, 6.0), {1.8, 2.4}));   // on its way back, 2 m from `to`
  EXPECT_TRUE(near(position(p, 10.0), {0.6, 0.8}));  // a round trip is 10 s
  EXPECT_TRUE(near(position(p, -1.0), {0.0, 0.0}));  // before time 0 as well
  // Standing 2 s at each end: at `to` from 4 s to 6 s, at `from` from 11 s to 13 s; a cycle of 14 s.
  p.pause = 2.0;
  EXPECT_TRUE(near(position(p, 5.9), {3.0, 4.0}));
  EXPECT_TRUE(near(position(p, 6.5), {2.7, 3.6}));
  EXPECT_TRUE(near(position(p, 12.5), {0.0, 0.0}));
  EXPECT_TRUE(near(position(p, 14.0), {0.6, 0.8}));
  // A phase past `to`: it stood there before walking back.
  p.phase = 6.0;
  EXPECT_TRUE(near(position(p, 0.0), {2.4, 3.2}));
}

using test::corridor;
using test::disc_meets_map;
using test::kCorridorRoute;

TEST(Crowd, PedestriansWalkOnFreeSpaceAtTheirSpeedsAndSomeCrossTheRoute) {
  const auto map = corridor();
  CrowdParams params;
  params.people = 5;
  params.unmapped = 3;
  params.min_path_length = 1.0;
  int crossing = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    params.seed = seed;
    const Crowd crowd = make_crowd(params, *map, kCorridorRoute);
    ASSERT_EQ(crowd.people.size(), 5u);
    for (const Pedestrian& p : crowd.people) {
      EXPECT_GE(p.speed, 0.5);
      EXPECT_LE(p.speed, 1.4);
      EXPECT_EQ(p.radius, 0.3);
      if (p.crosses_route) {
        ++crossing;
        EXPECT_TRUE(segments_intersect(p.from, p.to, kCorridorRoute[0], kCorridorRoute[1]) ||
                    segments_intersect(p.from, p.to, kCorridorRoute[1], kCorridorRoute[2]));
      }
      // Along its walk: on free space, at its speed, clear of the route's ends.
      Vec2 last = position(p, 0.0);
      for (double t = 0.05; t < 12.0; t += 0.05) {
        const Vec2 now = position(p, t);
        EXPECT_LE(norm(now - last), p.speed * 0.05 + 1e-9);
        last = now;
      }
      for (int k = 0; k <= 20; ++k) {
        const Vec2 c = p.from + (k / 20.0) * (p.to - p.from);
        EXPECT_FALSE(disc_meets_map(*map, c, p.radius)) << "seed " << seed;
        EXPECT_GE(norm(c - kCorridorRoute.front()), params.keep_clear + p.radius);
        EXPECT_GE(norm(c - kCorridorRoute.back()), params.keep_clear + p.radius);
      }
      // It covers its path at its speed: from one end to the other in |to - from| / speed.
      const double length = norm(p.to - p.from);
      const double at_end = (2.0 * length - p.phase) / p.speed;  // back at `from`
      EXPECT_LT(norm(position(p, at_end) - p.from), 1e-9);
      EXPECT_LT(norm(position(p, at_end + length / p.speed) - p.to), 1e-9);
    }
    ASSERT_EQ(crowd.unmapped.size(), 3u);
    for (const Shape& shape : crowd.unmapped) {
      // No map cell under it (cell by cell), near the route, clear of its ends.
      OccupancyGrid alone(map->grid().info());
      rasterize(alone, shape);
      for (int x = 0; x < alone.width(); ++x)
        for (int y = 0; y < alone.height(); ++y)
          if (alone.at(x, y) != 0) {
            EXPECT_FALSE(map->obstacle(x, y)) << "seed " << seed;
          }
      const Vec2 centre = std::holds_alternative<Circle>(shape) ? std::get<Circle>(shape).centre
                                                                : std::get<Rectangle>(shape).centre;
      EXPECT_LE(std::min(distance_to_segment(centre, kCorridorRoute[0], kCorridorRoute[1]),
                         distance_to_segment(centre, kCorridorRoute[1], kCorridorRoute[2])),
                params.route_offset + 1e-9);
      EXPECT_GE(distance_to(shape, kCorridorRoute.front()), params.keep_clear);
      EXPECT_GE(distance_to(shape, kCorridorRoute.back()), params.keep_clear);
    }
  }
  EXPECT_GE(crossing, 6);  // 0.6 of 20
}

TEST(Crowd, TheSameSeedGivesTheSameCrowd) {
  const auto map = corridor();
  CrowdParams params;
  params.people = 5;
  params.unmapped = 3;
  params.min_path_length = 1.0;
  params.seed = 77;
  const Crowd a = make_crowd(params, *map, kCorridorRoute), b = make_crowd(params, *map, kCorridorRoute);
  ASSERT_EQ(a.people.size(), b.people.size());
  for (std::size_t i = 0; i < a.people.size(); ++i) {
    EXPECT_EQ(a.people[i].from.x, b.people[i].from.x);
    EXPECT_EQ(a.people[i].to.y, b.people[i].to.y);
    EXPECT_EQ(a.people[i].phase, b.people[i].phase);
    EXPECT_EQ(a.people[i].speed, b.people[i].speed);
  }
  // The same on every machine: std::mt19937_64's output is specified bit for bit (C++ [rand.predef]) and the
  // uniforms are drawn from its bits by hand. The first pedestrian's speed is the seed's first draw; the
  // second's phase follows draws that went through the paths' cos and sin (glibc's, correctly rounded).
  EXPECT_EQ(a.people[0].speed, 0.97311164217409152);
  EXPECT_EQ(a.people[1].phase, 0.24109139788698597);
  params.seed = 78;
  const Crowd c = make_crowd(params, *map, kCorridorRoute);
  EXPECT_NE(a.people[0].from.x, c.people[0].from.x);
}

TEST(Crowd, KeepPassableLeavesAWayForADiscOfThatRadius) {
  // One hallway 1.6 m wide: an obstacle of 0.5-0.6 m leaves a way 0.4 m wide or wider only near a wall.
  const auto map = test::prepare(test::with_shapes(
      empty_world(12.0, 4.0, 0.02), {Rectangle{{6, 0.6}, 12, 1.2, 0}, Rectangle{{6, 3.4}, 12, 1.2, 0}}));
  CrowdParams params;
  params.unmapped = 3;
  params.min_obstacle_size = 0.5;
  params.keep_passable = 0.35;
  const std::vector<Vec2> route{{1.0, 2.0}, {11.0, 2.0}};
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    params.seed = seed;
    const Crowd crowd = make_crowd(params, *map, route);
    // Brute force: a disc of 0.35 m at every point of a 1 cm lattice across the hallway at each x of the
    // obstacles; somewhere across each, it fits.
    for (double x = 1.0; x <= 11.0; x += 0.05) {
      bool fits = false;
      for (double y = 1.58; y <= 2.42 && !fits; y += 0.01)
        fits = polygon_clearance({{x, y}}, crowd.unmapped, 1.0) >= 0.33;
      EXPECT_TRUE(fits) << "seed " << seed << " x " << x;
    }
  }
}

TEST(Crowd, PolygonClearanceIsTheLeastDistanceFoundByDenseSampling) {
  std::mt19937_64 rng(1402);
  const Footprint box{{{-0.4, -0.3}, {0.8, -0.3}, {0.8, 0.3}, {-0.4, 0.3}}};
  for (int n = 0; n < 300; ++n) {
    const Pose pose{uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -3.2, 3.2)};
    const std::vector<Vec2> outline = box.at(pose);
    const Shape shape =
        uniform(rng, 0, 1) < 0.5
            ? Shape{Circle{{uniform(rng, -2, 2), uniform(rng, -2, 2)}, uniform(rng, 0.1, 0.6)}}
            : Shape{Rectangle{{uniform(rng, -2, 2), uniform(rng, -2, 2)},
                              uniform(rng, 0.1, 1),
                              uniform(rng, 0.1, 1),
                              uniform(rng, -3, 3)}};
    const double clearance = polygon_clearance(outline, {shape}, 10.0);
    // Sampled: the footprint's outline and inside, 2 mm apart; the shape's distance at each point.
    double sampled = INFINITY;
    for (std::size_t k = 0; k < outline.size(); ++k) {
      const Vec2 a = outline[k], b = outline[(k + 1) % outline.size()];
      for (double s = 0.0; s <= 1.0; s += 0.002 / norm(b - a))
        sampled = std::min(sampled, distance_to(shape, a + s * (b - a)));
    }
    const Vec2 centre = std::holds_alternative<Circle>(shape) ? std::get<Circle>(shape).centre
                                                              : std::get<Rectangle>(shape).centre;
    const PlacedPose placed(pose);
    bool centre_inside = true;
    for (std::size_t k = 0; k < outline.size(); ++k)
      centre_inside =
          centre_inside && cross(outline[(k + 1) % outline.size()] - outline[k], centre - outline[k]) >= 0.0;
    if (centre_inside) sampled = 0.0;
    (void)placed;
    EXPECT_LE(clearance, sampled + 1e-9) << n;
    EXPECT_GE(clearance, sampled - 0.002) << n;
  }
}

TEST(Crowd, BadParamsNameTheFieldAndTheValue) {
  const auto map = corridor();
  CrowdParams params;
  params.people = -1;
  try {
    make_crowd(params, *map, kCorridorRoute);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "people = -1: must be in 0..1000");
  }
  params = {};
  params.max_person_speed = 0.4;
  EXPECT_THROW(validate(params), InvalidArgument);
  LidarParams lidar;
  lidar.range_min = 20.0;
  try {
    validate(lidar);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "range_min = 20: must be in [0, range_max) m");
  }
  // A crowd that cannot fit: paths of 50 m in a 12 m map.
  params = {};
  params.people = 1;
  params.min_path_length = 50.0;
  params.max_path_length = 50.0;
  EXPECT_THROW(make_crowd(params, *map, kCorridorRoute), InvalidArgument);
}

}  // namespace
}  // namespace tentacles
