// Issue 14 point 3: the tracker of what moves, and the prerequisite that keeps the candidates clear of where
// it will be. The tracker is checked on scans of the simulator's laser (ray against disc, exactly, with
// noise) of discs whose velocities are known in closed form; the prerequisite against a brute force that
// samples the candidate densely in arc length and time and measures the footprint-to-centre distance with
// polygon_clearance (crowd.hpp), an implementation of its own.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <tuple>

#include "tentacles/crowd.hpp"
#include "tentacles/error.hpp"
#include "tentacles/moving_obstacles.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/world.hpp"

namespace tentacles {
namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// A pedestrian walking from `from` along `heading` at `speed`, far enough not to turn within the test.
Pedestrian walker(Vec2 from, double heading, double speed) {
  Pedestrian p;
  p.from = from;
  p.to = from + 100.0 * Vec2{std::cos(heading), std::sin(heading)};
  p.speed = speed;
  return p;
}

Vec2 velocity(const Pedestrian& p) {
  const Vec2 d = p.to - p.from;
  return (p.speed / norm(d)) * d;
}

// A 360-degree laser at the world's centre, 10 scans a second.
struct Hall {
  std::shared_ptr<const World> world = std::make_shared<const World>(empty_world(20.0, 20.0, 0.05));
  std::shared_ptr<const CollisionMap> map = std::make_shared<const CollisionMap>(world);
  Pose sensor{10.0, 10.0, 0.0};
  LidarParams lidar;
  Hall() {
    lidar.beams = 1440;
    lidar.field_of_view = 2.0 * std::numbers::pi * (1439.0 / 1440.0);
    lidar.range_max = 12.0;
  }
  RangeScan scan(const Crowd& crowd, int k) const {
    return simulate_scan(*world, crowd, sensor, 0.1 * k, lidar, static_cast<std::uint64_t>(k));
  }
};

// The confirmed track nearest `where`, or null.
const Track* nearest(const std::vector<Track>& tracks, Vec2 where) {
  const Track* best = nullptr;
  for (const Track& t : tracks)
    if (!best || norm(t.position - where) < norm(best->position - where)) best = &t;
  return best;
}

// Seeded random discs, each at a known constant velocity, 1-3 of them 2-6 m from the laser, walking 0.5-1.4
// m/s in any direction, the laser's range noise 1 cm: after 2 s (20 scans) each has a confirmed track within
// 0.25 m of its centre (the centroid of the half that the laser sees lies 2r/π nearer), moving within 0.15
// m/s of its velocity.
TEST(MovingObstacleTracker, FindsTheVelocitiesOfDiscsMovingAtKnownVelocities) {
  const Hall hall;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    Crowd crowd;
    const int count = 1 + static_cast<int>(seed % 3);
    for (int i = 0; i < count; ++i) {
      // Apart by sector, so that they neither occlude nor meet each other within the test.
      const double bearing = 2.0 * std::numbers::pi * (i + uniform(rng, 0.3, 0.7)) / count;
      const double range = uniform(rng, 2.5, 5.0);
      const Vec2 at{10.0 + range * std::cos(bearing), 10.0 + range * std::sin(bearing)};
      // Walking across its sector rather than through the laser.
      const double heading = bearing + std::numbers::pi / 2.0 + uniform(rng, -0.6, 0.6);
      crowd.people.push_back(walker(at, heading, uniform(rng, 0.5, 1.4)));
    }
    MovingObstacleTracker tracker(hall.map);
    constexpr int kScans = 21;
    for (int k = 0; k < kScans; ++k) tracker.update(hall.scan(crowd, k));
    const std::vector<Track> moving = tracker.moving(0.2);
    ASSERT_EQ(moving.size(), crowd.people.size()) << "seed " << seed;
    for (const Pedestrian& p : crowd.people) {
      const Vec2 truth = position(p, 0.1 * (kScans - 1));
      const Track* track = nearest(moving, truth);
      ASSERT_NE(track, nullptr);
      EXPECT_LT(norm(track->position - truth), 0.25) << "seed " << seed;
      EXPECT_LT(norm(track->velocity - velocity(p)), 0.15) << "seed " << seed;
      EXPECT_EQ(track->scans, kScans) << "seed " << seed;  // one track all along
      EXPECT_GT(track->spread(1.0), track->spread(0.0));
    }
  }
}

// Two discs crossing paths at right angles, through the same point a second apart (the nearer may hide the
// other for a few scans): each keeps its own track through the crossing, and after it each track moves
// within 0.15 m/s of its disc's velocity.
TEST(MovingObstacleTracker, KeepsTwoCrossingDiscsApart) {
  const Hall hall;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    const Vec2 meet{10.0 + uniform(rng, 3.0, 4.0), 10.0 + uniform(rng, -1.0, 1.0)};
    const double heading = uniform(rng, 0.0, 2.0 * std::numbers::pi);
    const double v1 = uniform(rng, 0.8, 1.4), v2 = uniform(rng, 0.8, 1.4);
    constexpr double kMeetAt = 2.0;  // [s]
    Crowd crowd;
    // The second passes the crossing point a second after the first (their discs do not touch).
    for (const auto& [angle, speed, at] : {std::tuple{heading, v1, kMeetAt},
                                           std::tuple{heading + std::numbers::pi / 2.0, v2, kMeetAt + 1.0}}) {
      const Vec2 direction{std::cos(angle), std::sin(angle)};
      crowd.people.push_back(walker(meet - (speed * at) * direction, angle, speed));
    }
    MovingObstacleTracker tracker(hall.map);
    std::vector<int> ids(2, -1);
    for (int k = 0; k <= 50; ++k) {
      tracker.update(hall.scan(crowd, k));
      if (k == 10) {  // before the crossing: whose track is whose
        for (int i = 0; i < 2; ++i) ids[i] = nearest(tracker.tracks(), position(crowd.people[i], 1.0))->id;
        ASSERT_NE(ids[0], ids[1]) << "seed " << seed;
      }
    }
    for (int i = 0; i < 2; ++i) {
      const Pedestrian& p = crowd.people[i];
      const Track* track = nearest(tracker.tracks(), position(p, 5.0));
      ASSERT_NE(track, nullptr);
      EXPECT_EQ(track->id, ids[i]) << "seed " << seed << ", disc " << i;
      EXPECT_LT(norm(track->velocity - velocity(p)), 0.15) << "seed " << seed << ", disc " << i;
    }
  }
}

// What the map holds is not tracked; a wall that it does not hold is too wide to be one thing.
TEST(MovingObstacleTracker, LeavesTheMapAndWideClustersAlone) {
  World world = empty_world(20.0, 20.0, 0.05);
  rasterize(world.grid, Rectangle{{13.0, 10.0}, 0.4, 0.4, 0.0});
  const auto seen = std::make_shared<const World>(world);
  const auto map = std::make_shared<const CollisionMap>(seen);
  Crowd crowd;
  crowd.unmapped.push_back(Rectangle{{10.0, 13.0}, 3.0, 0.2, 0.0});  // a wall 3 m long, north
  crowd.unmapped.push_back(Circle{{7.0, 10.0}, 0.3});                // a disc, west
  const Hall hall;
  MovingObstacleTracker tracker(map);
  tracker.update(simulate_scan(*seen, crowd, hall.sensor, 0.0, hall.lidar, 0));
  ASSERT_EQ(tracker.clusters().size(), 1u);
  EXPECT_LT(norm(tracker.clusters()[0].centre - Vec2{7.0, 10.0}), 0.3);
  // Standing still, it is confirmed but not moving.
  for (int k = 1; k < 5; ++k)
    tracker.update(simulate_scan(*seen, crowd, hall.sensor, 0.1 * k, hall.lidar, k));
  EXPECT_TRUE(tracker.moving(0.2).empty());
  EXPECT_EQ(tracker.moving(0.0).size(), 1u);
}

TEST(MovingObstacleTracker, RefusesBadParamsAndOldScans) {
  TrackerParams p;
  p.gate = 0.0;
  EXPECT_THROW(
      {
        try {
          MovingObstacleTracker(nullptr, p);
        } catch (const InvalidArgument& e) {
          EXPECT_STREQ(e.what(), "tracker.gate = 0: must be in (0, 10] m");
          throw;
        }
      },
      InvalidArgument);
  MovingObstacleTracker tracker(nullptr);
  RangeScan scan;
  scan.angle_increment = 0.01;
  scan.time = 2.0;
  scan.ranges = {1.0f, 1.0f, 1.0f};
  tracker.update(scan);
  scan.time = 1.0;
  EXPECT_THROW(tracker.update(scan), InvalidArgument);
  PredictionParams q;
  q.horizon = -1.0;
  EXPECT_THROW(validate(q), InvalidArgument);
  EXPECT_THROW(PredictedContact({}, 1.0, 0.5), InvalidArgument);  // starts before the tracks' time
}

// The brute force: the footprint at arc lengths every 2 mm of the driving part and every 2 ms of the braking
// part (its arc length from the time, v τ - a τ² / 2), and at every time within time_margin of the chair's
// there, every 5 ms, up to the horizon. The least of (distance from footprint to centre) - (radius +
// spread_sigmas spread(t) + clearance) over them, and where.
struct Nearest {
  double margin = INFINITY;
  double s = 0.0;
};

struct BruteForce {
  const Tentacle& tentacle;
  double length;
  const Footprint& footprint;
  const PlannerConfig& config;
  const std::vector<Track>& tracks;
  double tracks_time, start_time;
  PredictionParams p;

  // Every (s, pose, chair time) of the candidate and the braking after it.
  template <class F>
  void along(F&& visit) const {
    for (double s = 0.0; s <= length; s += 0.002)
      visit(s, tentacle.state_at(s).pose, start_time + tentacle.time_at(s));
    visit(length, tentacle.state_at(length).pose, start_time + tentacle.time_at(length));
    const double t_end = start_time + tentacle.time_at(length);
    const double v = tentacle.speed_at_time(tentacle.time_at(length)), a = config.braking_deceleration;
    if (!(v > 0.0) || !(a > 0.0)) return;
    for (double tau = 0.0; tau <= v / a; tau += 0.002) {
      const double s = std::min(tentacle.length(), length + v * tau - a * tau * tau / 2.0);
      visit(length + v * tau - a * tau * tau / 2.0, tentacle.state_at(s).pose, t_end + tau);
    }
  }

  Nearest nearest(double s_lo = -INFINITY, double s_hi = INFINITY) const {
    Nearest best;
    along([&](double s, const Pose& pose, double chair_time) {
      if (s < s_lo || s > s_hi) return;
      const std::vector<Vec2> outline = footprint.at(pose);
      const double from = std::max(tracks_time, chair_time - p.time_margin);
      const double to = std::min(tracks_time + p.horizon, chair_time + p.time_margin);
      for (double t = from; t <= to + 1e-12; t += 0.005)
        for (const Track& track : tracks) {
          const double d = polygon_clearance(outline, {Circle{track.at(t), 1e-9}}, 100.0);
          const double m = d - (track.radius + p.spread_sigmas * track.spread(t - track.time) + p.clearance);
          if (m < best.margin) best = {m, s};
        }
    });
    return best;
  }
};

// Over seeded random states, tentacles and tracks: a candidate that passes keeps every brute-force sample
// clear (margin > 0, up to the brute force's own step: a track at 1.5 m/s moves 7.5 mm in 5 ms); one that
// fails at s has a brute-force sample within a spacing of s no farther than the prerequisite's padding for
// the motion between its samples (δ), plus the spread's growth over the window and the brute force's step.
TEST(PredictedContact, AgreesWithABruteForceInArcLengthAndTime) {
  const auto map =
      std::make_shared<const CollisionMap>(std::make_shared<const World>(empty_world(30.0, 30.0, 0.05)));
  PlannerConfig config;
  config.braking_deceleration = 0.5;
  config.braking_latency = 0.0;
  config.stop_margin = 0.0;
  const Planner planner(map, norma(), config);
  const Footprint& footprint = planner.checker().robot().footprint;
  int passed = 0, failed = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    std::mt19937_64 rng(seed);
    const MotionState start{{15.0, 15.0, uniform(rng, -3.0, 3.0)}, uniform(rng, -0.1, 0.1)};
    const std::vector<Tentacle> tentacles = planner.generate(start, uniform(rng, 0.5, 1.0));
    const Tentacle& tentacle =
        tentacles[static_cast<std::size_t>(uniform(rng, 0.0, tentacles.size() - 1e-9))];
    const double length = uniform(rng, 0.3, 1.0) * tentacle.length();
    PredictionParams p;
    p.time_margin = uniform(rng, 0.0, 0.5);
    p.spread_sigmas = uniform(rng, 0.0, 3.0);
    p.horizon = uniform(rng, 2.0, 8.0);
    p.clearance = uniform(rng, 0.0, 0.2);
    std::vector<Track> tracks;
    const double tracks_time = 5.0, start_time = tracks_time + uniform(rng, 0.0, 0.3);
    for (int i = 0; i < 2; ++i) {
      Track t;
      // Somewhere along the tentacle's way, at some time within the horizon, less its speed times that.
      const MotionState there = tentacle.state_at(uniform(rng, 0.0, tentacle.length()));
      const double when = uniform(rng, 0.0, p.horizon);
      t.velocity =
          uniform(rng, 0.3, 1.5) * Vec2{std::cos(uniform(rng, 0.0, 7.0)), std::sin(uniform(rng, 0.0, 7.0))};
      t.time = tracks_time - uniform(rng, 0.0, 0.2);
      t.position = Vec2{there.pose.x, there.pose.y} + Vec2{uniform(rng, -1.5, 1.5), uniform(rng, -1.5, 1.5)} -
                   (when + tracks_time - t.time) * t.velocity;
      t.radius = uniform(rng, 0.2, 0.4);
      t.position_variance = uniform(rng, 0.0, 0.01);
      t.covariance = 0.0;
      t.velocity_variance = uniform(rng, 0.0, 0.01);
      t.acceleration_noise = uniform(rng, 0.0, 1.0);
      tracks.push_back(t);
    }
    const PredictedContact prerequisite(tracks, tracks_time, start_time, p);
    const PrerequisiteVerdict verdict = prerequisite.check_tentacle(tentacle, length, footprint, config);
    const BruteForce brute{tentacle, length, footprint, config, tracks, tracks_time, start_time, p};
    if (verdict.passed()) {
      ++passed;
      EXPECT_GT(brute.nearest().margin, -0.0076) << "seed " << seed;
    } else {
      ++failed;
      EXPECT_EQ(verdict.reason, PredictedContact::kReason);
      const double h = p.sample_spacing / 2.0;
      const double delta = h * (1.0 + footprint.circumscribed_radius() * tentacle.max_curvature());
      // The spread at the window's end rather than at the sample's time: at most its growth over the window.
      double growth = 0.0;
      for (const Track& t : tracks)
        growth = std::max(
            growth, p.spread_sigmas * (t.spread(t.time + 1.0) - t.spread(0.0)) * (2.0 * p.time_margin + 0.1));
      const Nearest near = brute.nearest(verdict.at - 2.0 * h, verdict.at + 2.0 * h);
      EXPECT_LT(near.margin, 2.0 * delta + growth + 0.0076) << "seed " << seed << " at " << verdict.at;
    }
  }
  EXPECT_GT(passed, 10);
  EXPECT_GT(failed, 10);
}

// The prerequisite in a planner, through the public API: its eliminations are counted by name, and with
// every candidate in a moving obstacle's way the step chooses none and says why.
TEST(PredictedContact, EliminatesByNameInThePlannersTally) {
  const auto map =
      std::make_shared<const CollisionMap>(std::make_shared<const World>(empty_world(30.0, 30.0, 0.05)));
  PlannerConfig config;
  config.candidate_checks = CandidateChecks::all;
  const Planner planner(map, norma(), config);
  const MotionState start{{10.0, 15.0, 0.0}, 0.0};
  // A wide "crowd" walking west toward the chair along its way: in the way of every tentacle.
  std::vector<Track> tracks;
  for (double y = 11.0; y <= 19.0; y += 0.5) {
    Track t;
    t.position = {13.0, y};
    t.velocity = {-0.8, 0.0};
    t.radius = 0.3;
    tracks.push_back(t);
  }
  const Planner seeing = planner.with_prerequisite(std::make_shared<PredictedContact>(tracks, 0.0, 0.0));
  const StepResult step = seeing.step(start, {25.0, 15.0}, 1.0, 0.0);
  EXPECT_EQ(step.status, StepStatus::all_eliminated);
  EXPECT_EQ(step.tally.count(PredictedContact::kReason), planner.candidate_count());
  // Replaced, not added again: the same name once.
  const Planner again =
      seeing.with_prerequisite(std::make_shared<PredictedContact>(std::vector<Track>{}, 0.0, 0.0));
  const StepResult free = again.step(start, {25.0, 15.0}, 1.0, 0.0);
  EXPECT_EQ(free.status, StepStatus::chosen);
  EXPECT_EQ(free.tally.count(PredictedContact::kReason), 0);
  EXPECT_EQ(free.tally.reasons.size(), step.tally.reasons.size());
}

}  // namespace
}  // namespace tentacles
