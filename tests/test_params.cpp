#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "tentacles/error.hpp"
#include "tentacles/params.hpp"
#include "tentacles/pattern.hpp"
#include "tentacles/robot.hpp"
#include "tentacles/speed_set.hpp"

namespace tentacles {
namespace {

// Expects `action` to throw InvalidArgument whose message names every one of `words`.
template <typename Action>
void expect_rejected(Action action, std::initializer_list<std::string> words) {
  try {
    action();
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    const std::string message = e.what();
    for (const auto& word : words)
      EXPECT_NE(message.find(word), std::string::npos) << message << " lacks " << word;
  }
}

TEST(Params, DefaultsAreValid) {
  EXPECT_NO_THROW(validate(PatternParams{}));
}

TEST(Params, RejectsNaNNamingFieldAndValue) {
  PatternParams p;
  p.start_speed = std::numeric_limits<double>::quiet_NaN();
  expect_rejected([&] { validate(p); }, {"start_speed", "nan"});
}

TEST(Params, RejectsNegativeLength) {
  PatternParams p;
  p.base_length = -3.5;
  expect_rejected([&] { validate(p); }, {"base_length", "-3.5"});
}

TEST(Params, RejectsZeroSpeedSets) {
  PatternParams p;
  p.speed_set_count = 0;
  expect_rejected([&] { validate(p); }, {"speed_set_count = 0:"});
}

TEST(Params, RejectsEvenTentacleCount) {
  PatternParams p;
  p.tentacles_per_set = 80;
  expect_rejected([&] { validate(p); }, {"tentacles_per_set", "80"});
}

TEST(Params, RejectsNonPositiveRotationalAcceleration) {
  for (const auto& [alpha, shown] : {std::pair{0.0, "= 0: must be in [0.01, 100] rad/s^2"},
                                     std::pair{-0.2, "= -0.2: must be in [0.01, 100] rad/s^2"}}) {
    Robot robot;  // α is the robot's
    robot.rotational_acceleration = alpha;
    expect_rejected([&] { validate(robot); }, {std::string("robot.rotational_acceleration ") + shown});
  }
}

TEST(Params, RejectsInfiniteSpeed) {
  PatternParams p;
  p.end_speed = std::numeric_limits<double>::infinity();
  expect_rejected([&] { validate(p); }, {"end_speed", "inf"});
}

TEST(Params, RejectsSpeedSetOutOfRange) {
  PatternParams p;
  expect_rejected([&] { SpeedSet(p, 16); }, {"speed_set", "16", "0..15"});
  expect_rejected([&] { SpeedSet(p, -1); }, {"speed_set", "-1"});
}

TEST(Params, RejectsTentacleIndexOutOfRange) {
  const SpeedSet set(PatternParams{}, 0);
  expect_rejected([&] { set.curvature(81); }, {"tentacle index", "81", "0..80"});
  expect_rejected([&] { set.length(-1); }, {"tentacle index", "-1"});
}

TEST(Params, RejectsZoomOutsideUnitInterval) {
  for (double zoom : {0.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN()})
    expect_rejected(
        [&] {
          make_pattern(PatternParams{}, Robot{}.rotational_acceleration, Method::modified, {}, 0, zoom);
        },
        {"zoom"});
  EXPECT_NO_THROW(
      make_pattern(PatternParams{}, Robot{}.rotational_acceleration, Method::modified, {}, 0, 1.0));
}

TEST(Params, RejectsBadTentacleSpec) {
  TentacleSpec spec{0, 1.0, 0.1, 10.0, 0.2};
  spec.speed = 0.0;
  expect_rejected([&] { Tentacle(Method::modified, {}, spec); }, {"speed = 0:"});
  spec = {0, 1.0, 0.1, 10.0, 0.2};
  spec.rotational_acceleration = -1.0;
  expect_rejected([&] { Tentacle(Method::modified, {}, spec); }, {"rotational_acceleration", "-1"});
  MotionState start;
  start.yaw_rate = std::numeric_limits<double>::quiet_NaN();
  spec = {0, 1.0, 0.1, 10.0, 0.2};
  expect_rejected([&] { Tentacle(Method::modified, start, spec); }, {"yaw_rate", "nan"});
}

TEST(Params, ParsesMethodNames) {
  EXPECT_EQ(parse_method("modified"), Method::modified);
  EXPECT_EQ(parse_method("classic"), Method::classic);
  expect_rejected([] { parse_method("fancy"); }, {"method", "fancy"});
}

}  // namespace
}  // namespace tentacles
