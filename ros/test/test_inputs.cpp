// The checks of every message tentacles_planner takes (inputs.hpp), without a ROS master (C++17).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "tentacles_ros/convert.hpp"
#include "tentacles_ros/inputs.hpp"

namespace tentacles_ros {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNow = 1000.0;  // [s]

ros::Time at(double seconds) {
  return ros::Time(seconds);
}

nav_msgs::Odometry odometry(double x, double y, double yaw, double v, double w, double stamp) {
  nav_msgs::Odometry m;
  m.header.frame_id = "odom";
  m.header.stamp = at(stamp);
  m.pose.pose.position.x = x;
  m.pose.pose.position.y = y;
  m.pose.pose.orientation = quaternion_of(yaw);
  m.twist.twist.linear.x = v;
  m.twist.twist.angular.z = w;
  return m;
}

std::string refusal(const nav_msgs::Odometry& m, const InputLimits& limits = {}) {
  const auto checked = check_odometry(m, limits, "odom", kNow);
  EXPECT_EQ(checked.value.has_value(), checked.reason.empty());
  return checked.reason;
}

TEST(RosInputs, GoodOdometryIsTakenAsItIs) {
  const auto checked = check_odometry(odometry(1.5, -2.0, 0.7, 0.25, -0.1, kNow - 0.02), {}, "odom", kNow);
  ASSERT_TRUE(checked) << checked.reason;
  EXPECT_EQ(checked.value->pose.pose.x, 1.5);
  EXPECT_EQ(checked.value->pose.pose.y, -2.0);
  EXPECT_NEAR(checked.value->pose.pose.theta, 0.7, 1e-12);
  EXPECT_EQ(checked.value->speed, 0.25);
  EXPECT_EQ(checked.value->yaw_rate, -0.1);
  EXPECT_NEAR(checked.value->pose.stamp, kNow - 0.02, 1e-6);
  nav_msgs::Odometry unframed = odometry(0, 0, 0, 0, 0, kNow);
  unframed.header.frame_id = "";
  EXPECT_EQ(refusal(unframed), "");
}

TEST(RosInputs, EveryNonFiniteOdometryFieldIsNamed) {
  struct Case {
    const char* field;
    void (*spoil)(nav_msgs::Odometry&, double);
  };
  const Case cases[] = {
      {"pose.pose.position.x", [](nav_msgs::Odometry& m, double v) { m.pose.pose.position.x = v; }},
      {"pose.pose.position.y", [](nav_msgs::Odometry& m, double v) { m.pose.pose.position.y = v; }},
      {"pose.pose.position.z", [](nav_msgs::Odometry& m, double v) { m.pose.pose.position.z = v; }},
      {"pose.pose.orientation.x", [](nav_msgs::Odometry& m, double v) { m.pose.pose.orientation.x = v; }},
      {"pose.pose.orientation.w", [](nav_msgs::Odometry& m, double v) { m.pose.pose.orientation.w = v; }},
      {"twist.twist.linear.x", [](nav_msgs::Odometry& m, double v) { m.twist.twist.linear.x = v; }},
      {"twist.twist.linear.y", [](nav_msgs::Odometry& m, double v) { m.twist.twist.linear.y = v; }},
      {"twist.twist.angular.x", [](nav_msgs::Odometry& m, double v) { m.twist.twist.angular.x = v; }},
      {"twist.twist.angular.z", [](nav_msgs::Odometry& m, double v) { m.twist.twist.angular.z = v; }},
  };
  for (const Case& c : cases) {
    for (const double bad : {kNaN, kInf, -kInf}) {
      nav_msgs::Odometry m = odometry(1, 2, 0.3, 0.2, 0.1, kNow);
      c.spoil(m, bad);
      const std::string why = refusal(m);
      EXPECT_EQ(why.rfind(std::string(c.field) + " = ", 0), 0u) << why;
      EXPECT_NE(why.find(": must be finite"), std::string::npos) << why;
    }
  }
}

TEST(RosInputs, OdometryRangesAreTheLimits) {
  InputLimits limits;
  limits.max_speed = 0.5;
  limits.max_yaw_rate = 3.0;
  EXPECT_EQ(refusal(odometry(0, 0, 0, 0.5, 3.0, kNow), limits), "");
  EXPECT_EQ(refusal(odometry(0, 0, 0, -0.5, -3.0, kNow), limits), "");
  EXPECT_EQ(refusal(odometry(0, 0, 0, 0.5000001, 0, kNow), limits),
            "twist.twist.linear.x = 0.5: must be in [-0.5, 0.5] m/s (~max_speed)");
  EXPECT_EQ(refusal(odometry(0, 0, 0, 0, 1e4, kNow), limits),
            "twist.twist.angular.z = 10000: must be in [-3, 3] rad/s (~max_yaw_rate)");
  EXPECT_EQ(refusal(odometry(0, 0, 0, 0, -1e300, kNow), limits).rfind("twist.twist.angular.z = -1e+300", 0),
            0u);
  EXPECT_EQ(refusal(odometry(kMaxCoordinate, -kMaxCoordinate, 0, 0, 0, kNow)), "");
  EXPECT_EQ(refusal(odometry(0, 2e6, 0, 0, 0, kNow)),
            "pose.pose.position.y = 2e+06: must be within 1e+06 m of the origin");
}

TEST(RosInputs, OrientationsMustBeUnitQuaternions) {
  nav_msgs::Odometry m = odometry(0, 0, 0, 0, 0, kNow);
  m.pose.pose.orientation = geometry_msgs::Quaternion();  // all zero: what a forgotten field gives
  EXPECT_EQ(refusal(m).rfind("pose.pose.orientation = (0, 0, 0, 0): must be a unit quaternion", 0), 0u)
      << refusal(m);
  // tf2's tolerance on |q|^2: 1 +- 0.01.
  for (const double scale : {std::sqrt(1.0099), std::sqrt(0.9901)}) {
    m.pose.pose.orientation = quaternion_of(0.4);
    m.pose.pose.orientation.z *= scale;
    m.pose.pose.orientation.w *= scale;
    EXPECT_EQ(refusal(m), "") << scale;
  }
  for (const double scale : {std::sqrt(1.0101), std::sqrt(0.9899), 2.0}) {
    m.pose.pose.orientation = quaternion_of(0.4);
    m.pose.pose.orientation.z *= scale;
    m.pose.pose.orientation.w *= scale;
    EXPECT_NE(refusal(m).find("must be a unit quaternion"), std::string::npos) << scale;
  }
}

TEST(RosInputs, OdometryStampsAndFrames) {
  InputLimits limits;
  limits.odom_timeout = 0.5;
  EXPECT_EQ(refusal(odometry(0, 0, 0, 0, 0, 0.0)), "header.stamp = 0: must be the time of the measurement");
  EXPECT_EQ(refusal(odometry(0, 0, 0, 0, 0, kNow + kMaxStampLead), limits), "");
  EXPECT_NE(refusal(odometry(0, 0, 0, 0, 0, kNow + kMaxStampLead + 1e-3), limits).find("the clocks disagree"),
            std::string::npos);
  EXPECT_EQ(refusal(odometry(0, 0, 0, 0, 0, kNow - 0.5), limits), "");
  EXPECT_NE(refusal(odometry(0, 0, 0, 0, 0, kNow - 0.501), limits).find("stale"), std::string::npos);
  nav_msgs::Odometry m = odometry(0, 0, 0, 0, 0, kNow);
  m.header.stamp.nsec = 1500000000u;  // not normalised: only a hand-made message has it
  EXPECT_EQ(refusal(m), "header.stamp.nsec = 1.5e+09: must be < 1e9");
  m = odometry(0, 0, 0, 0, 0, kNow);
  m.header.frame_id = "world";
  EXPECT_EQ(refusal(m), "header.frame_id = \"world\": must be ~odom_frame, \"odom\"");
}

TEST(RosInputs, ContinuityAllowsWhatTheLimitsAllowAndNoMore) {
  InputLimits limits;
  limits.max_speed = 0.5;
  limits.max_yaw_rate = 2.0;
  limits.max_pose_jump = 0.5;
  limits.max_heading_jump = 0.25;
  const StampedPose from{{1.0, 1.0, 3.1}, 10.0};
  // In 0.2 s: 0.5 * 0.2 + 0.5 = 0.6 m and 2 * 0.2 + 0.25 = 0.65 rad.
  EXPECT_EQ(check_continuity(from, {{1.6 - 1e-12, 1.0, 3.1}, 10.2}, limits), "");
  EXPECT_NE(check_continuity(from, {{1.0, 1.6 + 1e-9, 3.1}, 10.2}, limits).find("the position jumped"),
            std::string::npos);
  // The heading wraps: 3.1 -> -2.6 is a turn of 2 pi - 5.7 = 0.583 rad, not 5.7.
  EXPECT_EQ(check_continuity(from, {{1.0, 1.0, -2.6}, 10.2}, limits), "");
  EXPECT_NE(check_continuity(from, {{1.0, 1.0, -2.5}, 10.2}, limits).find("the heading jumped"),
            std::string::npos);
  EXPECT_NE(check_continuity(from, {{1.0, 1.0, 3.1}, 10.0}, limits).find("repeated or out of order"),
            std::string::npos);
  EXPECT_NE(check_continuity(from, {{1.0, 1.0, 3.1}, 9.9}, limits).find("repeated or out of order"),
            std::string::npos);
}

TEST(RosInputs, TrackerRefusesReorderedAndRepeatedStamps) {
  PoseTracker tracker{InputLimits{}};
  EXPECT_EQ(tracker.update({{0, 0, 0}, 1.00}).verdict, PoseTracker::Verdict::accepted);
  EXPECT_EQ(tracker.update({{0.005, 0, 0}, 1.02}).verdict, PoseTracker::Verdict::accepted);
  EXPECT_EQ(tracker.update({{0.005, 0, 0}, 1.02}).verdict, PoseTracker::Verdict::refused);  // repeated
  EXPECT_EQ(tracker.update({{0.004, 0, 0}, 1.01}).verdict, PoseTracker::Verdict::refused);  // older
  EXPECT_EQ(tracker.update({{0.010, 0, 0}, 1.04}).verdict, PoseTracker::Verdict::accepted);
  EXPECT_EQ(tracker.baseline()->stamp, 1.04);
}

TEST(RosInputs, AJumpIsRefusedOnceAndTakenWhenItHolds) {
  PoseTracker tracker{InputLimits{}};
  tracker.update({{1.0, 2.0, 0.0}, 1.00});
  // A glitch: refused, and the next message that follows on from the baseline is taken as usual.
  EXPECT_EQ(tracker.update({{11.0, 2.0, 0.0}, 1.02}).verdict, PoseTracker::Verdict::refused);
  EXPECT_EQ(tracker.update({{1.01, 2.0, 0.0}, 1.04}).verdict, PoseTracker::Verdict::accepted);
  // A jump that holds: refused once, then the new baseline.
  const PoseTracker::Update first = tracker.update({{11.0, 2.0, 0.0}, 1.06});
  EXPECT_EQ(first.verdict, PoseTracker::Verdict::refused);
  EXPECT_NE(first.reason.find("the position jumped 9.99 m"), std::string::npos) << first.reason;
  const PoseTracker::Update second = tracker.update({{11.005, 2.0, 0.0}, 1.08});
  EXPECT_EQ(second.verdict, PoseTracker::Verdict::jumped);
  EXPECT_NEAR(second.jump, 9.995, 1e-9);
  EXPECT_EQ(tracker.baseline()->pose.x, 11.005);
  EXPECT_EQ(tracker.update({{11.01, 2.0, 0.0}, 1.10}).verdict, PoseTracker::Verdict::accepted);
  tracker.reset();
  EXPECT_FALSE(tracker.baseline());
}

// Seeded random drives within the limits (speed, yaw rate, odometry at 20-100 Hz with gaps) are all accepted,
// and the same drives with one message moved by more than the limits allow are refused exactly there.
TEST(RosInputs, RandomDrivesWithinTheLimitsPassAndJumpsDoNot) {
  std::mt19937_64 random(20240610);
  InputLimits limits;
  limits.max_speed = 0.5;
  limits.max_yaw_rate = 1.5;
  limits.max_pose_jump = 0.05;
  limits.max_heading_jump = 0.05;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int drive = 0; drive < 200; ++drive) {
    PoseTracker tracker(limits);
    StampedPose pose{{unit(random) * 100 - 50, unit(random) * 100 - 50, unit(random) * 6 - 3}, 1.0};
    const int glitch = 20 + static_cast<int>(unit(random) * 50);
    for (int i = 0; i < 100; ++i) {
      const double dt = 0.01 + 0.04 * unit(random) + (unit(random) < 0.05 ? 1.0 : 0.0);
      const double v = (2 * unit(random) - 1) * limits.max_speed,
                   w = (2 * unit(random) - 1) * limits.max_yaw_rate;
      StampedPose next = pose;
      next.stamp += dt;
      next.pose.theta += w * dt;
      next.pose.x += v * dt * std::cos(next.pose.theta);
      next.pose.y += v * dt * std::sin(next.pose.theta);
      if (i == glitch) {
        StampedPose bad = next;
        const double reach = limits.max_speed * dt + limits.max_pose_jump;
        bad.pose.x += 2.0 * reach + 0.01;
        ASSERT_EQ(tracker.update(bad).verdict, PoseTracker::Verdict::refused) << drive;
        next.stamp += 0.001;  // the good message after the glitch
      }
      const auto update = tracker.update(next);
      ASSERT_EQ(update.verdict, PoseTracker::Verdict::accepted) << drive << " " << i << ": " << update.reason;
      pose = next;
    }
  }
}

nav_msgs::OccupancyGrid grid(unsigned width, unsigned height, float resolution) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = "map";
  m.info.width = width;
  m.info.height = height;
  m.info.resolution = resolution;
  m.info.origin.orientation.w = 1.0;
  m.data.assign(std::size_t{width} * height, 0);
  return m;
}

std::string map_refusal(const nav_msgs::OccupancyGrid& m, const InputLimits& limits = {},
                        double previous = 0.0) {
  const auto checked = check_map(m, limits, "map", previous);
  EXPECT_EQ(checked.value.has_value(), checked.reason.empty());
  return checked.reason;
}

TEST(RosInputs, MapsAreCheckedBeforeTheyAreBuilt) {
  nav_msgs::OccupancyGrid m = grid(4, 3, 0.05f);
  m.data = {0, 100, -1, 50, 0, 0, 0, 0, 0, 0, 0, 100};
  m.info.origin.position.x = -2.0;
  m.info.origin.orientation = quaternion_of(0.3);
  const auto checked = check_map(m, {}, "map", 0.0);
  ASSERT_TRUE(checked) << checked.reason;
  EXPECT_EQ(checked.value->grid.width(), 4);
  EXPECT_EQ(checked.value->grid.height(), 3);
  EXPECT_EQ(checked.value->grid.data(), m.data);
  EXPECT_NEAR(checked.value->grid.info().origin.theta, 0.3, 1e-6);

  EXPECT_EQ(map_refusal(grid(0, 3, 0.05f)), "info.width = 0: must be >= 1 cell");
  EXPECT_EQ(map_refusal(grid(3, 0, 0.05f)), "info.height = 0: must be >= 1 cell");
  nav_msgs::OccupancyGrid short_data = grid(4, 3, 0.05f);
  short_data.data.pop_back();
  EXPECT_EQ(map_refusal(short_data), "data has 11 cells: must be info.width x info.height = 12");
  // A header that claims 2^32 - 1 squared cells: refused before anything is allocated (no wrap in the
  // product).
  nav_msgs::OccupancyGrid huge = grid(1, 1, 0.05f);
  huge.info.width = huge.info.height = 4294967295u;
  EXPECT_EQ(
      map_refusal(huge).rfind("info.width x info.height = 4294967295 x 4294967295 = 18446744065119617025 "
                              "cells: must be at most 25000000",
                              0),
      0u)
      << map_refusal(huge);
  InputLimits small;
  small.max_map_cells = 11;
  EXPECT_NE(map_refusal(grid(4, 3, 0.05f), small).find("must be at most 11"), std::string::npos);
  for (const float bad : {0.0f, -0.05f, 1e-4f, 6.0f, static_cast<float>(kNaN), static_cast<float>(kInf)}) {
    EXPECT_EQ(map_refusal(grid(4, 3, bad)).rfind("info.resolution = ", 0), 0u) << bad;
  }
  EXPECT_EQ(map_refusal(grid(4, 3, static_cast<float>(kMinResolution))), "");
  EXPECT_EQ(map_refusal(grid(4, 3, static_cast<float>(kMaxResolution))), "");
  m = grid(4, 3, 0.05f);
  m.info.origin.position.y = kNaN;
  EXPECT_EQ(map_refusal(m), "info.origin.position.y = nan: must be finite");
  m = grid(4, 3, 0.05f);
  m.info.origin.orientation.x = std::sin(0.1);
  m.info.origin.orientation.w = std::cos(0.1);
  EXPECT_NE(map_refusal(m).find("must be a rotation about z"), std::string::npos);
  m = grid(4, 3, 0.05f);
  m.data[7] = 101;
  EXPECT_EQ(map_refusal(m), "data[7] (cell 3, 1) = 101: must be -1 (unknown) or 0..100");
  m.data[7] = -2;
  EXPECT_EQ(map_refusal(m), "data[7] (cell 3, 1) = -2: must be -1 (unknown) or 0..100");
  m = grid(4, 3, 0.05f);
  m.header.frame_id = "odom";
  EXPECT_EQ(map_refusal(m), "header.frame_id = \"odom\": must be ~map_frame, \"map\"");
}

template <class Message>
std::vector<std::uint8_t> serialized(const Message& m) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(m));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, m);
  return bytes;
}

void put_u32(std::vector<std::uint8_t>& bytes, std::size_t at, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<std::uint8_t>(value >> (8 * i));
}

TEST(RosInputs, MapsAreDeserialisedOnlyWhenTheirLengthsFit) {
  nav_msgs::OccupancyGrid m = grid(5, 2, 0.1f);
  m.header.frame_id = "map";
  m.data[3] = 100;
  std::vector<std::uint8_t> bytes = serialized(m);
  const auto back = deserialize_grid(bytes.data(), bytes.size());
  ASSERT_TRUE(back) << back.reason;
  EXPECT_EQ(back.value->data, m.data);
  EXPECT_EQ(back.value->info.width, 5u);
  EXPECT_EQ(back.value->header.frame_id, "map");

  // The data's length sits after the header (12 + 4 + 3 bytes of "map") and the info (76 bytes).
  const std::size_t data_at = 12 + 4 + 3 + 76;
  ASSERT_EQ(bytes.size(), data_at + 4 + 10);
  std::vector<std::uint8_t> liar = bytes;
  put_u32(liar, data_at, 4000000000u);  // what would make roscpp zero 4 GB
  EXPECT_EQ(deserialize_grid(liar.data(), liar.size()).reason,
            "data claims 4000000000 cells: the message has 10 bytes for them");
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_EQ(deserialize_grid(longer.data(), longer.size()).reason,
            "data claims 10 cells: the message has 11 bytes for them");
  std::vector<std::uint8_t> frame = bytes;
  put_u32(frame, 12, 4294967295u);
  EXPECT_EQ(
      deserialize_grid(frame.data(), frame.size()).reason.rfind("header.frame_id claims 4294967295 bytes", 0),
      0u);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut)
    EXPECT_FALSE(deserialize_grid(bytes.data(), cut)) << cut;
  // An empty message, even without a buffer (the fuzz target's first finding was a null buffer given to
  // roscpp's IStream; fuzz/regressions/ros_messages/empty-message): refused before any pointer moves.
  EXPECT_EQ(deserialize_grid(nullptr, 0).reason, "the message is truncated in header.frame_id");
}

// Issue 14 point 4: the fuzz target ros_messages found a 2 kB LaserScan whose ranges claimed 1.08e9 floats,
// which roscpp sized (4.3 GB) before it found the message short
// (fuzz/regressions/ros_messages/scan-claims-1e9-ranges).
TEST(RosInputs, ScansAreDeserialisedOnlyWhenTheirLengthsFit) {
  sensor_msgs::LaserScan m;
  m.header.frame_id = "laser";
  m.angle_min = -1.0f;
  m.angle_increment = 0.5f;
  m.range_max = 10.0f;
  m.ranges = {1.0f, 2.0f, 3.0f};
  m.intensities = {7.0f};
  const std::vector<std::uint8_t> bytes = serialized(m);
  const auto back = deserialize_scan(bytes.data(), bytes.size());
  ASSERT_TRUE(back) << back.reason;
  EXPECT_EQ(back.value->ranges, m.ranges);
  EXPECT_EQ(back.value->intensities, m.intensities);
  EXPECT_EQ(back.value->header.frame_id, "laser");
  EXPECT_EQ(back.value->angle_increment, 0.5f);

  // ranges' length sits after the header (12 + 4 + 5 bytes of "laser") and seven floats (28 bytes).
  const std::size_t ranges_at = 12 + 4 + 5 + 28;
  ASSERT_EQ(bytes.size(), ranges_at + 4 + 12 + 4 + 4);
  std::vector<std::uint8_t> liar = bytes;
  put_u32(liar, ranges_at, 1078607217u);
  EXPECT_EQ(deserialize_scan(liar.data(), liar.size()).reason,
            "ranges claims 1078607217 floats: the message has 20 bytes for them");
  std::vector<std::uint8_t> intensities = bytes;
  put_u32(intensities, ranges_at + 4 + 12, 2u);
  EXPECT_EQ(deserialize_scan(intensities.data(), intensities.size()).reason,
            "intensities claims 2 floats: the message has 4 bytes for them");
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(deserialize_scan(longer.data(), longer.size()));
  std::vector<std::uint8_t> frame = bytes;
  put_u32(frame, 12, 4294967295u);
  EXPECT_EQ(
      deserialize_scan(frame.data(), frame.size()).reason.rfind("header.frame_id claims 4294967295 bytes", 0),
      0u);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut)
    EXPECT_FALSE(deserialize_scan(bytes.data(), cut)) << cut;
  EXPECT_EQ(deserialize_scan(nullptr, 0).reason, "the message is truncated in header.frame_id");
}

TEST(RosInputs, AnOlderMapThanTheOneInUseIsRefused) {
  nav_msgs::OccupancyGrid m = grid(2, 2, 0.1f);
  m.header.stamp = at(50.0);
  EXPECT_EQ(map_refusal(m, {}, 50.0), "");  // the same map again
  EXPECT_EQ(map_refusal(m, {}, 0.0), "");   // the first map
  EXPECT_NE(map_refusal(m, {}, 50.5).find("out of order"), std::string::npos);
  m.header.stamp = ros::Time();  // unstamped maps carry no order
  EXPECT_EQ(map_refusal(m, {}, 50.5), "");
}

TEST(RosInputs, GoalsAreFiniteUnitPoses) {
  geometry_msgs::PoseStamped g;
  g.header.frame_id = "odom";
  g.pose.position.x = 3.0;
  g.pose.position.y = -1.0;
  g.pose.orientation.w = 1.0;
  const auto checked = check_goal(g);
  ASSERT_TRUE(checked) << checked.reason;
  EXPECT_EQ(checked.value->point.x, 3.0);
  EXPECT_EQ(checked.value->point.y, -1.0);
  EXPECT_EQ(checked.value->frame, "odom");
  EXPECT_EQ(checked.value->yaw, 0.0);
  // The heading (~goal_heading): a rotation by 2 rad about z.
  g.pose.orientation.z = std::sin(1.0);
  g.pose.orientation.w = std::cos(1.0);
  EXPECT_NEAR(check_goal(g).value->yaw, 2.0, 1e-12);
  g.pose.orientation.z = 0.0;
  g.pose.orientation.w = 1.0;
  g.pose.position.x = kNaN;
  EXPECT_EQ(check_goal(g).reason, "pose.position.x = nan: must be finite");
  g.pose.position.x = 1e7;
  EXPECT_EQ(check_goal(g).reason, "pose.position.x = 1e+07: must be within 1e+06 m of the origin");
  g.pose.position.x = 3.0;
  g.pose.orientation.w = 0.0;
  EXPECT_NE(check_goal(g).reason.find("pose.orientation = (0, 0, 0, 0): must be a unit quaternion"),
            std::string::npos);
}

TEST(RosInputs, TransformsAreFiniteRecentRotations) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = at(kNow - 0.3);
  t.transform.translation.x = 2.0;
  t.transform.rotation = quaternion_of(-1.0);
  const auto checked = check_transform(t, kNow, 1.0, false);
  ASSERT_TRUE(checked) << checked.reason;
  EXPECT_EQ(checked.value->pose.x, 2.0);
  EXPECT_NEAR(checked.value->pose.theta, -1.0, 1e-12);
  EXPECT_NE(check_transform(t, kNow, 0.25, false).reason.find("stale"), std::string::npos);
  EXPECT_EQ(check_transform(t, kNow, 0.0, false).reason, "");  // 0: any age
  t.header.stamp = ros::Time();
  EXPECT_EQ(check_transform(t, kNow, 1.0, false).reason,
            "header.stamp = 0: must be the time of the measurement");
  EXPECT_EQ(check_transform(t, kNow, 1.0, true).reason, "");  // a static transform
  t.transform.translation.z = kInf;
  EXPECT_EQ(check_transform(t, kNow, 1.0, true).reason, "transform.translation.z = inf: must be finite");
  t.transform.translation.z = 0.0;
  t.transform.rotation.w *= 1.2;
  EXPECT_NE(check_transform(t, kNow, 1.0, true).reason.find("transform.rotation = "), std::string::npos);
}

// Issue 14 point 4: laser scans.
sensor_msgs::LaserScan scan_message(int beams, double stamp) {
  sensor_msgs::LaserScan m;
  m.header.frame_id = "laser";
  m.header.stamp = at(stamp);
  m.angle_min = -2.35619449f;
  m.angle_increment = 0.0043633231f;  // 0.25 degrees
  m.angle_max = m.angle_min + static_cast<float>(beams - 1) * m.angle_increment;
  m.range_min = 0.05f;
  m.range_max = 30.0f;
  m.ranges.assign(static_cast<std::size_t>(beams), 2.0f);
  return m;
}

TEST(RosInputs, AGoodScanIsTakenAsItIsAndPlacedAtTheSensor) {
  sensor_msgs::LaserScan m = scan_message(1081, kNow - 0.05);
  m.ranges[0] = std::numeric_limits<float>::quiet_NaN();  // no reading
  m.ranges[1] = std::numeric_limits<float>::infinity();   // nothing within range_max
  m.ranges[2] = 0.01f;                                    // below range_min: no reading
  const auto checked = check_scan(m, kNow, 0.5);
  ASSERT_TRUE(checked) << checked.reason;
  EXPECT_EQ(checked.value->frame, "laser");
  EXPECT_NEAR(checked.value->stamp, kNow - 0.05, 1e-6);
  EXPECT_EQ(checked.value->ranges.size(), 1081u);
  const tentacles::RangeScan scan = range_scan(*checked.value, {1.0, 2.0, 0.5});
  EXPECT_EQ(scan.sensor.x, 1.0);
  EXPECT_EQ(scan.sensor.theta, 0.5);
  EXPECT_EQ(scan.time, checked.value->stamp);
  EXPECT_EQ(scan.angle_min, static_cast<double>(m.angle_min));
  EXPECT_EQ(scan.angle_increment, static_cast<double>(m.angle_increment));
  EXPECT_TRUE(std::isnan(scan.ranges[0]));
  EXPECT_EQ(scan.ranges[3], 2.0f);
  // angle_max one past the last beam, as some drivers give it, is taken too.
  m.angle_max += m.angle_increment;
  EXPECT_TRUE(check_scan(m, kNow, 0.5)) << check_scan(m, kNow, 0.5).reason;
}

TEST(RosInputs, BadScansAreRefusedNamingTheFieldAndTheValue) {
  const auto reason = [](const sensor_msgs::LaserScan& m) {
    const auto checked = check_scan(m, kNow, 0.5);
    EXPECT_EQ(checked.value.has_value(), checked.reason.empty());
    return checked.reason;
  };
  const sensor_msgs::LaserScan good = scan_message(541, kNow);
  sensor_msgs::LaserScan m = good;
  m.angle_min = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(reason(m), "angle_min = nan: must be finite");
  m = good;
  m.angle_increment = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(reason(m), "angle_increment = -inf: must be finite");
  m = good;
  m.range_max = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(reason(m), "range_max = nan: must be finite");
  m = good;
  m.angle_increment = 0.0f;
  EXPECT_EQ(reason(m), "angle_increment = 0: must not be 0");
  m = good;
  m.ranges.resize(500);
  EXPECT_NE(reason(m).find("ranges: 500 beams: must be the 541 that angle_min = "), std::string::npos)
      << reason(m);
  m = good;
  m.ranges.clear();
  EXPECT_EQ(reason(m), "ranges: empty: must hold a range per beam");
  m = good;
  m.range_min = -1.0f;
  EXPECT_EQ(reason(m), "range_min = -1: must be >= 0 m");
  m = good;
  m.range_max = 0.01f;
  EXPECT_EQ(reason(m), "range_max = 0.01: must be above range_min = 0.05 m");
  m = good;
  m.header.frame_id = "";
  EXPECT_EQ(reason(m), "header.frame_id = \"\": must name the laser's frame");
  m = good;
  m.header.stamp = ros::Time();
  EXPECT_EQ(reason(m), "header.stamp = 0: must be the time of the measurement");
  // A stale scan (older than ~scan_timeout) and one from the future are refused, not integrated.
  m = scan_message(541, kNow - 0.6);
  EXPECT_NE(reason(m).find("(~scan_timeout) before now (1000 s): stale"), std::string::npos) << reason(m);
  m = scan_message(541, kNow + 0.5);
  EXPECT_NE(reason(m).find("the clocks disagree"), std::string::npos) << reason(m);
  // More than one turn of beams.
  m = good;
  m.angle_increment = 0.1f;
  m.angle_max = m.angle_min + 540.0f * m.angle_increment;
  EXPECT_NE(reason(m).find("span at most one turn"), std::string::npos) << reason(m);
}

TEST(RosInputs, CommandsBeyondWhatTheNodeMayCommandAreRefused) {
  const CommandLimits limits{0.25, 1.5};
  EXPECT_EQ(check_command({0.25, 1.5}, limits), "");
  EXPECT_EQ(check_command({0.25, -1.5}, limits), "");
  EXPECT_EQ(check_command({0.0, 0.0}, limits), "");
  EXPECT_EQ(check_command({kNaN, 0.0}, limits), "linear.x = nan: must be finite");
  EXPECT_EQ(check_command({0.25, kInf}, limits), "angular.z = inf: must be finite");
  EXPECT_EQ(check_command({0.3, 0.0}, limits), "linear.x = 0.3: must be in [0, 0.25] m/s");
  EXPECT_EQ(check_command({0.25, -1.6}, limits), "angular.z = -1.6: must be in [-1.5, 1.5] rad/s");
  // The tentacles only go forward: without the recovery's reverse nothing backwards is sent.
  EXPECT_EQ(check_command({-0.1, 0.0}, limits), "linear.x = -0.1: must be in [0, 0.25] m/s");
}

TEST(RosInputs, TheRecoverysReverseIsBoundedByItsOwnSpeed) {
  const CommandLimits limits{0.25, 1.5, 0.1};
  EXPECT_EQ(check_command({-0.1, 0.0}, limits), "");
  EXPECT_EQ(check_command({-0.05, 0.0}, limits), "");
  EXPECT_EQ(check_command({-0.11, 0.0}, limits), "linear.x = -0.11: must be in [-0.1, 0.25] m/s");
  EXPECT_EQ(check_command({-0.25, 0.0}, limits), "linear.x = -0.25: must be in [-0.1, 0.25] m/s");
  EXPECT_EQ(check_command({0.25, 0.0}, limits), "");
}

}  // namespace
}  // namespace tentacles_ros
