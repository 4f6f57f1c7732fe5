#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "reference.hpp"
#include "tentacles/angles.hpp"
#include "tentacles/error.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/robot.hpp"

namespace tentacles {
namespace {

// The robot's α, Robot::rotational_acceleration by default [rad/s^2].
const double kAlpha = Robot{}.rotational_acceleration;

using test::angle_difference;

double distance(const Pose& a, const Pose& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

MotionState random_start(std::mt19937_64& rng, double max_yaw_rate) {
  std::uniform_real_distribution<double> position(-50.0, 50.0), heading(-3.14, 3.14),
      yaw(-max_yaw_rate, max_yaw_rate);
  return {{position(rng), position(rng), heading(rng)}, yaw(rng)};
}

// wrap_angle against its definition: the angle in (-π, π] that differs from the input by a whole number of
// turns, over seeded angles up to 1e6 rad and at the edges.
TEST(Angles, WrapAngleIsInTheHalfOpenIntervalAndAWholeNumberOfTurnsAway) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-1e6, 1e6);
  for (int i = 0; i < 20000; ++i) {
    const double a = i % 2 ? angle(rng) : angle(rng) * 1e-5;
    const double w = wrap_angle(a);
    ASSERT_GT(w, -kPi) << a;
    ASSERT_LE(w, kPi) << a;
    const double turns = (a - w) / (2.0 * kPi);
    ASSERT_NEAR(turns, std::round(turns), 1e-9 * (1.0 + std::abs(a))) << a;
  }
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_NEAR(wrap_angle(-kPi), kPi, 1e-15);
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(3.0 * kPi + 0.5), -kPi + 0.5, 1e-12);
}

TEST(Tentacle, ClassicEndPosesAreClosedFormArcs) {
  std::mt19937_64 rng(7);
  const PatternParams params;
  for (int trial = 0; trial < 300; ++trial) {
    const int k = std::uniform_int_distribution<int>(0, 15)(rng);
    const int j = std::uniform_int_distribution<int>(0, 80)(rng);
    const double zoom = std::uniform_real_distribution<double>(0.4, 1.0)(rng);
    const MotionState start = random_start(rng, 0.5);
    const SpeedSet set(params, k);
    const Tentacle t(Method::classic, start, tentacle_spec(set, j, kAlpha, zoom));
    const Pose expected = test::circle_end(start.pose, set.curvature(j) / zoom, set.length(j) * zoom);
    EXPECT_LT(distance(t.end().pose, expected), 1e-9) << "k " << k << " j " << j;
    EXPECT_NEAR(angle_difference(t.end().pose.theta, expected.theta), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(t.end().yaw_rate, set.yaw_rate(j) / zoom);
    EXPECT_EQ(t.transient_length(), 0.0);
  }
}

TEST(Tentacle, ModifiedEndPosesMatchAConvergedNumericalReference) {
  std::mt19937_64 rng(11);
  const double max_error = 1e-6;
  for (int trial = 0; trial < 60; ++trial) {
    const PatternParams params;
    const double alpha = std::uniform_real_distribution<double>(0.05, 0.4)(rng);
    const int k = std::uniform_int_distribution<int>(0, 14)(rng);
    const int j = std::uniform_int_distribution<int>(0, 80)(rng);
    const double zoom = std::uniform_real_distribution<double>(0.4, 1.0)(rng);
    const MotionState start = random_start(rng, 0.3);
    const SpeedSet set(params, k);
    const Tentacle t(Method::modified, start, tentacle_spec(set, j, alpha, zoom));

    const test::ReferenceCase c{start.pose,     set.speed(),
                                start.yaw_rate, set.yaw_rate(j) / zoom,
                                alpha,          set.length(j) * zoom / set.speed()};
    const Pose coarse = test::integrate_reference(c, 200.0);
    const Pose fine = test::integrate_reference(c, 400.0);
    ASSERT_LT(distance(coarse, fine), 1e-8) << "reference not converged";
    EXPECT_LT(distance(t.end().pose, fine), max_error) << "k " << k << " j " << j << " w0 " << start.yaw_rate;
    EXPECT_NEAR(angle_difference(t.end().pose.theta, fine.theta), 0.0, 1e-9);
  }
}

TEST(Tentacle, PatternIsMirrorSymmetricWhenStartingStraight) {
  for (Method method : {Method::modified, Method::classic}) {
    for (int k : {0, 4, 8, 15}) {
      const auto pattern = make_pattern(PatternParams{}, kAlpha, method, {}, k);
      for (int j = 0; j <= 80; ++j) {
        const Pose a = pattern[j].end().pose, b = pattern[80 - j].end().pose;
        EXPECT_NEAR(a.x, b.x, 1e-9);
        EXPECT_NEAR(a.y, -b.y, 1e-9);
        EXPECT_NEAR(a.theta, -b.theta, 1e-9);
        EXPECT_NEAR(pattern[j].yaw_rate(), -pattern[80 - j].yaw_rate(), 1e-12);
      }
    }
  }
}

TEST(Tentacle, ModifiedPatternIsAsymmetricWhenTurning) {
  const PatternParams params;
  for (int k : {0, 4, 8}) {
    const SpeedSet set(params, k);
    const MotionState start{{}, set.yaw_rate(0)};
    const auto pattern = make_pattern(params, kAlpha, Method::modified, start, k);
    double largest_asymmetry = 0.0;
    for (int j = 0; j <= 80; ++j) {
      const Pose a = pattern[j].end().pose, b = pattern[80 - j].end().pose;
      largest_asymmetry = std::max(largest_asymmetry, std::hypot(a.x - b.x, a.y + b.y));
    }
    EXPECT_GT(largest_asymmetry, 0.05) << "set " << k;
    // The classic pattern ignores the yaw rate and stays symmetric.
    const auto classic = make_pattern(params, kAlpha, Method::classic, start, k);
    EXPECT_NEAR(classic[10].end().pose.y, -classic[70].end().pose.y, 1e-9);
  }
}

TEST(Tentacle, ModifiedEqualsClassicWhenAlreadyAtTheTargetYawRate) {
  const PatternParams params;
  for (int k : {0, 5, 8, 12}) {
    const SpeedSet set(params, k);
    for (int j : {0, 13, 40, 68, 80}) {
      const MotionState start{{3.0, -2.0, 0.7}, set.yaw_rate(j)};
      const Tentacle modified(Method::modified, start, tentacle_spec(set, j, kAlpha));
      const Tentacle classic(Method::classic, start, tentacle_spec(set, j, kAlpha));
      EXPECT_EQ(modified.transient_length(), 0.0);
      const auto a = modified.sample(0.5), b = classic.sample(0.5);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LT(distance(a[i].state.pose, b[i].state.pose), 1e-12);
    }
  }
}

TEST(Tentacle, HeadingAndYawRateAreContinuousAtTheEndOfTheTransient) {
  const PatternParams params;
  for (int k : {0, 4, 8}) {
    const SpeedSet set(params, k);
    for (auto [from, to] : {std::pair{0, 80}, std::pair{40, 0}, std::pair{70, 20}}) {
      const MotionState start{{}, set.yaw_rate(from)};
      const Tentacle t(Method::modified, start, tentacle_spec(set, to, kAlpha));
      const double s = t.transient_length();
      if (t.ends_in_transient()) continue;
      ASSERT_GT(s, 0.0);
      // Expected transient from the spec: T = |ω_j − ω0| / α.
      EXPECT_NEAR(t.transient_time(), std::abs(set.yaw_rate(to) - set.yaw_rate(from)) / 0.2, 1e-9);
      const double h = 1e-6;
      const MotionState before = t.state_at(s - h), at = t.state_at(s), after = t.state_at(s + h);
      // Heading changes by at most |κ| h on either side; a jump would show as much more.
      EXPECT_LT(std::abs(angle_difference(at.pose.theta, before.pose.theta)), 1e-6);
      EXPECT_LT(std::abs(angle_difference(after.pose.theta, at.pose.theta)), 1e-6);
      // Yaw rate ramps at α, so over h/v seconds it changes by α h / v at most.
      EXPECT_NEAR(before.yaw_rate, at.yaw_rate, 0.2 * h / set.speed() * 1.0001);
      EXPECT_DOUBLE_EQ(at.yaw_rate, set.yaw_rate(to));
      EXPECT_DOUBLE_EQ(after.yaw_rate, set.yaw_rate(to));
      EXPECT_LT(distance(before.pose, after.pose), 2.0 * h * 1.0001);
      EXPECT_DOUBLE_EQ(t.state_at(0.0).yaw_rate, set.yaw_rate(from));
    }
  }
}

TEST(Tentacle, YawRateRampsAtAlphaWhenTheTentacleEndsInTheTransient) {
  const PatternParams params;
  const double alpha = 0.02;
  const SpeedSet set(params, 8);
  // From the tightest left turn to the tightest right turn takes |Δω| / α = 16.6 s; tentacle 80 lasts 4.9 s.
  const double w0 = set.yaw_rate(0);
  const Tentacle t(Method::modified, {{}, w0}, tentacle_spec(set, 80, alpha));
  ASSERT_TRUE(t.ends_in_transient());
  EXPECT_NEAR(t.transient_length(), t.length(), 1e-12);
  EXPECT_NEAR(t.end().yaw_rate, w0 - 0.02 * t.duration(), 1e-12);
  EXPECT_GT(t.end().yaw_rate, t.yaw_rate());
}

TEST(Tentacle, SamplesAreEvenlySpacedAndAgreeWithStateAt) {
  const PatternParams params;
  const SpeedSet set(params, 4);
  const Tentacle t(Method::modified, {{1.0, 2.0, 0.3}, -0.1}, tentacle_spec(set, 25, kAlpha));
  const auto samples = t.sample(0.02);
  ASSERT_EQ(samples.size(), static_cast<std::size_t>(std::ceil(t.length() / 0.02 - 1e-9)) + 1);
  EXPECT_DOUBLE_EQ(samples.back().arc_length, t.length());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const MotionState exact = t.state_at(samples[i].arc_length);
    EXPECT_LT(distance(samples[i].state.pose, exact.pose), 1e-9);
    EXPECT_DOUBLE_EQ(samples[i].state.yaw_rate, exact.yaw_rate);
    if (i > 0) {
      const double step = samples[i].arc_length - samples[i - 1].arc_length;
      EXPECT_LE(step, 0.02 + 1e-12);
      // The chord is never longer than the arc between two samples.
      EXPECT_LE(distance(samples[i].state.pose, samples[i - 1].state.pose), step + 1e-12);
    }
  }
  EXPECT_LT(distance(samples.back().state.pose, t.end().pose), 1e-12);
}

TEST(Tentacle, SamplesUpToALengthExactlyOrEvenlySpacedOverSeededCases) {
  // Over seeded tentacles, spacings and lengths: every sample is state_at's state at its arc length, the
  // last is at up_to, and the arc lengths are n * spacing (exact) or n * up_to / pieces (even), with the
  // counts that those rules give.
  const PatternParams params;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int c = 0; c < 200; ++c) {
    const SpeedSet set(params, static_cast<int>(unit(rng) * 16.0) % 16);
    const Tentacle t(Method::modified, {{0.0, 0.0, 0.0}, 0.4 * unit(rng) - 0.2},
                     tentacle_spec(set, static_cast<int>(unit(rng) * 81.0) % 81, 0.2));
    const double spacing = 0.01 + 2.0 * unit(rng);
    // Now and then a whole number of spacings, or nothing at all.
    const double up_to = c % 10 == 0   ? 0.0
                         : c % 10 == 1 ? std::min(t.length(), 3.0 * spacing)
                                       : t.length() * unit(rng);
    for (SampleSpacing rule : {SampleSpacing::exact, SampleSpacing::even}) {
      const auto samples = t.sample(spacing, up_to, rule);
      long pieces = 0;
      while (static_cast<double>(pieces) * spacing < up_to - 1e-9 * spacing) ++pieces;
      if (rule == SampleSpacing::even) pieces = std::max(1L, pieces);
      ASSERT_EQ(samples.size(), static_cast<std::size_t>(pieces + 1)) << "case " << c;
      for (std::size_t n = 0; n < samples.size(); ++n) {
        const double expected = n + 1 == samples.size()        ? up_to
                                : rule == SampleSpacing::exact ? static_cast<double>(n) * spacing
                                                               : up_to * static_cast<double>(n) / pieces;
        EXPECT_DOUBLE_EQ(samples[n].arc_length, expected) << "case " << c << ", sample " << n;
        EXPECT_LT(distance(samples[n].state.pose, t.state_at(expected).pose), 1e-9) << "case " << c;
        if (n > 0) EXPECT_LE(samples[n].arc_length - samples[n - 1].arc_length, spacing * (1.0 + 1e-9));
      }
    }
  }
  const Tentacle t(Method::modified, {}, TentacleSpec{0, 1.0, 0.1, 5.0, 0.2});
  EXPECT_THROW(t.sample(0.1, 5.1), InvalidArgument);
  EXPECT_THROW(t.sample(0.1, -0.1), InvalidArgument);
  EXPECT_THROW(t.sample(0.1, std::nan("")), InvalidArgument);
  EXPECT_THROW(t.sample(1e-7, 5.0), InvalidArgument);  // more than 1e6 samples
}

TEST(Tentacle, ZoomScalesTheLengthAndTheClassicShape) {
  const PatternParams params;
  for (int k : {0, 6, 11}) {
    const SpeedSet set(params, k);
    const auto full = make_pattern(params, kAlpha, Method::classic, {}, k, 1.0);
    for (double zoom : {0.4, 0.5, 0.75}) {
      const auto zoomed = make_pattern(params, kAlpha, Method::classic, {}, k, zoom);
      for (int j = 0; j <= 80; ++j) {
        EXPECT_NEAR(zoomed[j].length(), zoom * set.length(j), 1e-12);
        EXPECT_NEAR(zoomed[j].curvature(), set.curvature(j) / zoom, 1e-12);
        // Same shape, shrunk about the start: positions scale by β, headings stay.
        EXPECT_NEAR(zoomed[j].end().pose.x, zoom * full[j].end().pose.x, 1e-9);
        EXPECT_NEAR(zoomed[j].end().pose.y, zoom * full[j].end().pose.y, 1e-9);
        EXPECT_NEAR(zoomed[j].end().pose.theta, full[j].end().pose.theta, 1e-12);
      }
      const auto modified = make_pattern(params, kAlpha, Method::modified, {{}, 0.05}, k, zoom);
      for (int j = 0; j <= 80; ++j) EXPECT_NEAR(modified[j].length(), zoom * set.length(j), 1e-12);
    }
  }
}

TEST(Tentacle, TopSpeedSetAndMiddleTentacleAreStraight) {
  const PatternParams params;
  auto check_straight = [](const Tentacle& t) {
    EXPECT_FALSE(t.radius().has_value());
    EXPECT_EQ(t.curvature(), 0.0);
    for (const auto& s : t.sample(0.02)) {
      ASSERT_TRUE(std::isfinite(s.state.pose.x) && std::isfinite(s.state.pose.y) &&
                  std::isfinite(s.state.pose.theta));
      EXPECT_NEAR(s.state.pose.y, 0.0, 1e-12);
      EXPECT_NEAR(s.state.pose.x, s.arc_length, 1e-12);
      EXPECT_EQ(s.state.pose.theta, 0.0);
    }
  };
  for (const auto& t : make_pattern(params, kAlpha, Method::modified, {}, 15)) check_straight(t);
  for (int k = 0; k < 16; ++k) check_straight(make_pattern(params, kAlpha, Method::classic, {}, k)[40]);
  for (int k = 0; k < 16; ++k) check_straight(make_pattern(params, kAlpha, Method::modified, {}, k)[40]);
}

TEST(Tentacle, StateAtRejectsArcLengthsOffTheTentacle) {
  const Tentacle t(Method::modified, {}, TentacleSpec{0, 1.0, 0.1, 5.0, 0.2});
  EXPECT_THROW(t.state_at(-0.1), InvalidArgument);
  EXPECT_THROW(t.state_at(5.1), InvalidArgument);
  EXPECT_THROW(t.state_at(std::nan("")), InvalidArgument);
  EXPECT_THROW(t.sample(0.0), InvalidArgument);
}

TEST(Tentacle, ZoomInRateFollowsTheSpec) {
  EXPECT_DOUBLE_EQ(zoom_in_rate(100.0, 100.0), 1.0);
  EXPECT_DOUBLE_EQ(zoom_in_rate(50.0, 100.0), 0.4 + 0.6 * 0.5);
  EXPECT_DOUBLE_EQ(zoom_in_rate(0.0, 100.0), 0.4);
  EXPECT_DOUBLE_EQ(zoom_in_rate(150.0, 100.0), 1.0);  // clamped
  EXPECT_DOUBLE_EQ(zoom_in_rate(5.0, 0.0), 1.0);
}

}  // namespace
}  // namespace tentacles
