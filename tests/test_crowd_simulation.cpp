// Issue 14: pedestrians that react (crowd_simulation.hpp, Helbing & Molnár's social force model), against
// closed forms and invariants over seeded random cases.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "crowd_worlds.hpp"
#include "random_worlds.hpp"
#include "tentacles/crowd.hpp"
#include "tentacles/crowd_simulation.hpp"
#include "tentacles/error.hpp"

namespace tentacles {
namespace {

using test::corridor;
using test::disc_meets_map;
using test::kCorridorRoute;
using test::uniform;

constexpr double kTick = 1.0 / 30.0;  // the closed loop's control period [s]

Crowd reacting(std::vector<Pedestrian> people) {
  Crowd crowd;
  crowd.people = std::move(people);
  crowd.reaction = PedestrianReaction::social_force;
  return crowd;
}

TEST(SocialForce, ALonePedestrianRelaxesToItsDesiredSpeedWithTimeConstantTau) {
  const auto map = test::prepare(empty_world(20.0, 10.0, 0.05));
  for (const double tau : {0.5, 0.25, 1.0}) {
    // It stands its last 0.5 s at `from` at time 17.5 (a leg of 8 s, pauses of 1 s), then walks to `to`.
    Pedestrian person{{1.0, 5.0}, {9.0, 5.0}, 1.0, 0.0, 0.3, false, 1.0};
    Crowd crowd = reacting({person});
    crowd.social.relaxation_time = tau;
    CrowdSimulation people(crowd, *map, 17.5);
    EXPECT_EQ(norm(people.states()[0].velocity), 0.0);
    people.step(0.5, {});
    EXPECT_EQ(norm(people.states()[0].velocity), 0.0) << "still standing";
    double walked = 0.0;
    for (int k = 1; k <= 60; ++k) {
      people.step(kTick, {});
      walked += kTick;
      const PedestrianState& s = people.states()[0];
      // v(t) = v0 (1 - exp(-t / τ)); semi-implicit Euler at 10 ms is within h / (2 τ e) v0 of it.
      const double expected = person.speed * (1.0 - std::exp(-walked / tau));
      ASSERT_NEAR(s.velocity.x, expected, 0.011 * person.speed / (2.0 * tau) + 1e-12) << "tau " << tau;
      ASSERT_NEAR(s.velocity.y, 0.0, 1e-12);
      ASSERT_NEAR(s.position.y, 5.0, 1e-12);
    }
  }
}

TEST(SocialForce, TwoFacingPedestriansNeverOverlap) {
  const auto map = test::prepare(empty_world(20.0, 10.0, 0.05));
  std::mt19937_64 rng(1414);
  int passed = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const double offset = uniform(rng, 0.0, 0.6);  // of one path beside the other [m]
    Pedestrian a{{2.0, 5.0}, {18.0, 5.0}, uniform(rng, 0.5, 1.4), 0.0, 0.3, false, 0.0};
    Pedestrian b{{18.0, 5.0 + offset}, {2.0, 5.0 + offset}, uniform(rng, 0.5, 1.4), 0.0, 0.3, false, 0.0};
    // Closer to each other's start when they are faster, so that they meet in the middle.
    CrowdSimulation people(reacting({a, b}), *map, 0.0);
    double closest = INFINITY;
    bool crossed = false;
    for (int k = 0; k < 900; ++k) {  // 30 s
      people.step(kTick, {});
      // Between the ticks they move in straight lines: the closest approach of the two segments.
      const Vec2 pa = people.states()[0].position, pb = people.states()[1].position;
      for (int s = 0; s <= 8; ++s) {
        const double t = people.time() - kTick + s * kTick / 8.0;
        const auto shapes = people.shapes(t);
        closest =
            std::min(closest, norm(std::get<Circle>(shapes[0]).centre - std::get<Circle>(shapes[1]).centre));
      }
      if (pa.x > pb.x + 1.0) crossed = true;
    }
    EXPECT_GT(closest, 0.6) << "trial " << trial << ", offset " << offset;
    passed += crossed;
  }
  // Off the same line, they step aside and pass each other (most of them; dead ahead, they may stand).
  EXPECT_GE(passed, 30);
}

// A box of 1.2 x 0.7 m (a chair's footprint) driving the route back and forth at 0.5 m/s.
std::vector<Vec2> chair_at(double time) {
  const double leg = 13.0 / 0.5, t = std::fmod(time, 2.0 * leg);
  const double s = t < leg ? 0.5 * t : 13.0 - 0.5 * (t - leg);
  const Vec2 centre = s < 8.0 ? Vec2{1.0 + s, 2.0} : Vec2{9.0, 2.0 + (s - 8.0)};
  const double yaw = s < 8.0 ? 0.0 : std::numbers::pi / 2.0;
  return corners(Rectangle{centre, 1.2, 0.7, yaw});
}

CrowdParams corridor_crowd(std::uint64_t seed) {
  CrowdParams params;
  params.people = 8;
  params.seed = seed;
  params.min_path_length = 1.0;
  params.max_pause = 3.0;
  params.reaction = PedestrianReaction::social_force;
  return params;
}

TEST(SocialForce, NoPedestrianEntersAWallOrTheMapsEdge) {
  const auto map = corridor();
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    CrowdSimulation people(make_crowd(corridor_crowd(seed), *map, kCorridorRoute), *map, 0.0);
    for (int k = 0; k < 900; ++k) {  // 30 s
      people.step(kTick, chair_at(people.time()));
      for (std::size_t i = 0; i < people.states().size(); ++i)
        ASSERT_FALSE(disc_meets_map(*map, people.states()[i].position, 0.3))
            << "seed " << seed << ", pedestrian " << i << " at " << people.time() << " s";
    }
  }
}

TEST(SocialForce, NoOneMovesFasterThanTheBoundBetweenTicks) {
  const auto map = corridor();
  CrowdSimulation people(make_crowd(corridor_crowd(3), *map, kCorridorRoute), *map, 0.0);
  for (int k = 0; k < 900; ++k) {
    const auto before = people.states();
    people.step(kTick, chair_at(people.time()));
    for (std::size_t i = 0; i < before.size(); ++i)
      ASSERT_LE(norm(people.states()[i].position - before[i].position), people.speed_bound() * kTick + 1e-12);
  }
}

TEST(SocialForce, TheSameSeedGivesTheSameWalkAndTheReactionLeavesTheDrawsAsTheyWere) {
  const auto map = corridor();
  auto walk = [&](std::uint64_t seed) {
    CrowdSimulation people(make_crowd(corridor_crowd(seed), *map, kCorridorRoute), *map, 0.0);
    for (int k = 0; k < 300; ++k) people.step(kTick, chair_at(people.time()));
    std::vector<double> out;
    for (const PedestrianState& s : people.states()) out.insert(out.end(), {s.position.x, s.position.y});
    return out;
  };
  EXPECT_EQ(walk(5), walk(5));
  EXPECT_NE(walk(5), walk(6));
  // The paths, speeds, phases and pauses are those drawn without the reaction.
  CrowdParams blind = corridor_crowd(5);
  blind.reaction = PedestrianReaction::none;
  const Crowd a = make_crowd(blind, *map, kCorridorRoute),
              b = make_crowd(corridor_crowd(5), *map, kCorridorRoute);
  ASSERT_EQ(a.people.size(), b.people.size());
  for (std::size_t i = 0; i < a.people.size(); ++i) {
    EXPECT_EQ(a.people[i].from.x, b.people[i].from.x);
    EXPECT_EQ(a.people[i].to.y, b.people[i].to.y);
    EXPECT_EQ(a.people[i].speed, b.people[i].speed);
    EXPECT_EQ(a.people[i].phase, b.people[i].phase);
    EXPECT_EQ(a.people[i].pause, b.people[i].pause);
    EXPECT_EQ(a.people[i].reaction_time, 0.0);
    EXPECT_GE(b.people[i].reaction_time, 0.5);
    EXPECT_LE(b.people[i].reaction_time, 1.5);
  }
}

// A pedestrian walking at 1 m/s toward a chair standing 4 m ahead, against the same one without a chair.
TEST(SocialForce, TheChairIsAvoidedOnlyAfterTheReactionTimeAndOnlyInView) {
  const auto map = test::prepare(empty_world(20.0, 10.0, 0.05));
  for (const double reaction : {0.3, 1.0, 2.0}) {
    Pedestrian person{{2.0, 5.0}, {18.0, 5.0}, 1.0, 0.0, 0.3, false, 0.0, reaction};
    const std::vector<Vec2> ahead =
        corners(Rectangle{{6.9, 5.1}, 1.2, 0.7, 0.0});  // its near edge at x = 6.3
    CrowdSimulation with(reacting({person}), *map, 0.0), without(reacting({person}), *map, 0.0);
    double first_difference = INFINITY, least_gap = INFINITY;
    for (int k = 0; k < 300; ++k) {
      with.step(kTick, ahead);
      without.step(kTick, {});
      const Vec2 p = with.states()[0].position;
      if (first_difference == INFINITY && norm(p - without.states()[0].position) > 0.0)
        first_difference = with.time();
      least_gap = std::min(least_gap, polygon_clearance(ahead, {Circle{p, 0.3}}, 10.0));
    }
    // The push begins at the reaction time (within the integration's 10 ms step), and it keeps clear of the
    // chair (walking round it).
    EXPECT_GE(first_difference, reaction) << reaction;
    EXPECT_LE(first_difference, reaction + 0.011 + kTick) << reaction;
    EXPECT_GT(least_gap, 0.0) << reaction;
  }
  // A chair behind it, out of its view, pushes nothing: the walk is the one without a chair.
  Pedestrian person{{2.0, 5.0}, {18.0, 5.0}, 1.0, 0.0, 0.3, false, 0.0, 0.0};
  const std::vector<Vec2> behind = corners(Rectangle{{1.0, 5.0}, 1.2, 0.7, 0.0});
  CrowdSimulation with(reacting({person}), *map, 0.0), without(reacting({person}), *map, 0.0);
  for (int k = 0; k < 60; ++k) {
    with.step(kTick, behind);
    without.step(kTick, {});
    ASSERT_EQ(with.states()[0].position.x, without.states()[0].position.x);
  }
}

TEST(SocialForce, ShapesAreThePositionsInterpolatedAlongTheLastStep) {
  const auto map = test::prepare(empty_world(20.0, 10.0, 0.05));
  Pedestrian person{{2.0, 5.0}, {18.0, 5.0}, 1.0, 0.0, 0.3, false, 0.0};
  Crowd crowd = reacting({person});
  crowd.unmapped.push_back(Circle{{10.0, 2.0}, 0.4});
  CrowdSimulation people(crowd, *map, 0.0);
  // At the start: position() at time 0.
  EXPECT_EQ(std::get<Circle>(people.shapes(0.0)[1]).centre.x, position(person, 0.0).x);
  const Vec2 before = people.states()[0].position;
  people.step(0.1, {});
  const Vec2 after = people.states()[0].position;
  const auto shapes = people.shapes(0.025);
  ASSERT_EQ(shapes.size(), 2u);
  EXPECT_EQ(std::get<Circle>(shapes[0]).centre.x, 10.0);  // the unmapped obstacle first
  EXPECT_NEAR(std::get<Circle>(shapes[1]).centre.x, before.x + 0.25 * (after.x - before.x), 1e-12);
  EXPECT_EQ(std::get<Circle>(people.shapes(5.0)[1]).centre.x, after.x);  // clamped to the step's end
}

TEST(SocialForce, BadParamsNameTheFieldAndTheValue) {
  auto message = [](auto change) {
    SocialForceParams p;
    change(p);
    try {
      validate(p);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(
      message([](SocialForceParams& p) { p.relaxation_time = 0.0; }).rfind("social.relaxation_time = 0", 0),
      0u);
  EXPECT_EQ(message([](SocialForceParams& p) { p.person_range = NAN; }).rfind("social.person_range = nan", 0),
            0u);
  EXPECT_EQ(message([](SocialForceParams& p) {
              p.max_reaction_time = 0.1;
            }).rfind("social.max_reaction_time = 0.1", 0),
            0u);
  EXPECT_EQ(message([](SocialForceParams& p) {
              p.max_speed_factor = 0.5;
            }).rfind("social.max_speed_factor = 0.5", 0),
            0u);
  const auto map = test::prepare(empty_world(20.0, 10.0, 0.05));
  CrowdSimulation people(reacting({}), *map, 0.0);
  EXPECT_THROW(people.step(-1.0, {}), InvalidArgument);
  EXPECT_THROW(people.step(0.1, {{NAN, 0.0}}), InvalidArgument);
  EXPECT_THROW(CrowdSimulation(reacting({}), *map, INFINITY), InvalidArgument);
}

}  // namespace
}  // namespace tentacles
