#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "tentacles/speed_set.hpp"

namespace tentacles {
namespace {

// Spec §2: v_k to three decimals (the thesis's misprints at k = 6 and 11 corrected).
constexpr std::array<double, 16> kSpeedTable = {0.250, 0.628, 1.119, 1.663, 2.246, 2.859, 3.497, 4.157,
                                                4.836, 5.532, 6.244, 6.970, 7.710, 8.462, 9.225, 10.000};

TEST(SpeedSet, SpeedsMatchTheSpecTable) {
  const PatternParams params;
  for (int k = 0; k < 16; ++k)
    EXPECT_NEAR(SpeedSet(params, k).speed(), kSpeedTable[k], 0.0005) << "set " << k;
}

TEST(SpeedSet, SetZeroCheckValues) {
  const SpeedSet set(PatternParams{}, 0);
  EXPECT_NEAR(set.seed_radius(), 4.2441, 5e-5);
  EXPECT_DOUBLE_EQ(set.base_length(), 8.0);
  // The tightest tentacle sweeps l / R = Δφ = 108 degrees.
  EXPECT_NEAR(set.length(0) * std::abs(set.curvature(0)) * 180.0 / std::numbers::pi, 108.0, 1e-9);
  EXPECT_NEAR(set.length(80) * std::abs(set.curvature(80)) * 180.0 / std::numbers::pi, 108.0, 1e-9);
}

TEST(SpeedSet, SetFiveCheckValues) {
  const SpeedSet set(PatternParams{}, 5);
  EXPECT_NEAR(set.base_length(), 16.964, 5e-4);
  EXPECT_NEAR(set.seed_radius(), 14.332, 5e-4);
  EXPECT_NEAR(std::abs(set.yaw_rate(0)), 0.1995, 5e-5);  // thesis §4.2: "around 0.2 rad/s"
  EXPECT_NEAR(std::abs(set.yaw_rate(80)), 0.1995, 5e-5);
}

TEST(SpeedSet, RadiiGrowByRhoFromBothEnds) {
  const SpeedSet set(PatternParams{}, 3);
  const double r0 = set.radius(0);
  EXPECT_NEAR(r0, set.seed_radius(), 1e-12 * r0);
  for (int j = 0; j < 40; ++j) {
    EXPECT_GT(set.radius(j), 0.0) << j;  // left turns
    EXPECT_NEAR(set.radius(j), r0 * std::pow(1.15, j), 1e-9 * set.radius(j)) << j;
    EXPECT_NEAR(set.radius(80 - j), -set.radius(j), 1e-9 * set.radius(j)) << j;  // mirrored right turns
  }
  EXPECT_EQ(set.curvature(40), 0.0);
  EXPECT_TRUE(std::isinf(set.radius(40)));
}

TEST(SpeedSet, LengthsFollowTheSquareRootSpread) {
  for (int k : {0, 7, 15}) {
    const SpeedSet set(PatternParams{}, k);
    EXPECT_DOUBLE_EQ(set.length(0), set.base_length());
    EXPECT_DOUBLE_EQ(set.length(80), set.base_length());
    EXPECT_NEAR(set.length(40), set.base_length() + 20.0, 1e-12);
    EXPECT_NEAR(set.length(10), set.base_length() + 20.0 * 0.5, 1e-12);  // sqrt(10/40) = 1/2
    for (int j = 0; j <= 80; ++j) EXPECT_DOUBLE_EQ(set.length(j), set.length(80 - j));
  }
}

TEST(SpeedSet, TopSetIsStraight) {
  const SpeedSet set(PatternParams{}, 15);
  EXPECT_TRUE(std::isinf(set.seed_radius()));
  for (int j = 0; j <= 80; ++j) {
    EXPECT_EQ(set.curvature(j), 0.0);
    EXPECT_EQ(set.yaw_rate(j), 0.0);
    EXPECT_TRUE(std::isfinite(set.length(j)));
  }
}

TEST(SpeedSet, ProfileScalesSpeedsAndLengths) {
  PatternParams scaled;
  scaled.speed_scale = 0.5;
  scaled.length_scale = 0.1;
  for (int k : {0, 5, 10}) {
    const SpeedSet a(PatternParams{}, k), b(scaled, k);
    EXPECT_NEAR(b.speed(), 0.5 * a.speed(), 1e-12);
    EXPECT_NEAR(b.base_length(), 0.1 * a.base_length(), 1e-12);
    EXPECT_NEAR(b.seed_radius(), 0.1 * a.seed_radius(), 1e-9);
    EXPECT_NEAR(b.length(17), 0.1 * a.length(17), 1e-12);
  }
}

}  // namespace
}  // namespace tentacles
