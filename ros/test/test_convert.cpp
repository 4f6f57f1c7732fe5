// Messages <-> the library's types and the tentacle markers, without a ROS master (C++17, like the message
// headers).

#include <gtest/gtest.h>

#include <cmath>

#include "corridor_settings.hpp"
#include "tentacles/angles.hpp"
#include "tentacles/error.hpp"
#include "tentacles/io/map_server.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/robot.hpp"
#include "tentacles_ros/convert.hpp"
#include "tentacles_ros/core.hpp"
#include "tentacles_ros/params.hpp"

namespace tentacles_ros {
namespace {

using tentacles::kPi;

TEST(RosConvert, YawSurvivesTheQuaternionAndScale) {
  for (double yaw : {0.0, 0.3, -1.2, 3.0, -3.1}) {
    EXPECT_NEAR(yaw_of(quaternion_of(yaw)), yaw, 1e-12) << yaw;
    geometry_msgs::Quaternion q = quaternion_of(yaw);
    q.z *= 3.0;
    q.w *= 3.0;  // not normalised
    EXPECT_NEAR(yaw_of(q), yaw, 1e-12) << yaw;
  }
  EXPECT_DOUBLE_EQ(yaw_of(quaternion_of(kPi)), kPi);               // in (-pi, pi]
  EXPECT_NEAR(yaw_of(quaternion_of(-kPi)), kPi, 1e-12);            // -pi wraps to pi
  EXPECT_THROW(yaw_of(geometry_msgs::Quaternion()), tentacles::InvalidArgument);  // all zero
  geometry_msgs::Quaternion tilted;                                // 90 degrees about x, then nothing about z
  tilted.x = std::sin(kPi / 4);
  tilted.w = std::cos(kPi / 4);
  EXPECT_NEAR(yaw_of(tilted), 0.0, 1e-12);
}

TEST(RosConvert, OccupancyGridRoundTrip) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = "map";
  m.info.width = 3;
  m.info.height = 2;
  m.info.resolution = 0.5f;
  m.info.origin.position.x = 1.0;
  m.info.origin.position.y = -2.0;
  m.info.origin.orientation = quaternion_of(kPi / 2);
  m.data = {0, 100, -1, 0, 0, 50};
  const tentacles::OccupancyGrid g = grid_of(m);
  EXPECT_EQ(g.width(), 3);
  EXPECT_EQ(g.height(), 2);
  EXPECT_DOUBLE_EQ(g.resolution(), 0.5);
  EXPECT_DOUBLE_EQ(g.info().origin.x, 1.0);
  EXPECT_NEAR(g.info().origin.theta, kPi / 2, 1e-12);
  EXPECT_EQ(g.data(), m.data);
  const nav_msgs::OccupancyGrid back = grid_msg(g, "map", ros::Time(5.0));
  EXPECT_EQ(back.data, m.data);
  EXPECT_EQ(back.info.width, 3u);
  EXPECT_EQ(back.info.height, 2u);
  EXPECT_FLOAT_EQ(back.info.resolution, 0.5f);
  EXPECT_NEAR(yaw_of(back.info.origin.orientation), kPi / 2, 1e-12);
  EXPECT_EQ(back.header.frame_id, "map");
  EXPECT_EQ(back.header.stamp, ros::Time(5.0));
  nav_msgs::OccupancyGrid bad = m;
  bad.data.pop_back();
  try {
    grid_of(bad);
    ADD_FAILURE() << "no exception";
  } catch (const tentacles::InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "map data has 5 cells, width x height = 3 x 2");
  }
  bad = m;
  bad.info.width = 0;
  EXPECT_THROW(grid_of(bad), tentacles::InvalidArgument);
  bad = m;
  bad.info.resolution = 0.0f;
  EXPECT_THROW(grid_of(bad), tentacles::InvalidArgument);
  m.info.origin.orientation = geometry_msgs::Quaternion();
  EXPECT_THROW(grid_of(m), tentacles::InvalidArgument);
}

TEST(RosConvert, TwistOdometryPathAndPolygon) {
  const geometry_msgs::Twist t = twist_of({0.25, -0.1});
  EXPECT_EQ(t.linear.x, 0.25);
  EXPECT_EQ(t.angular.z, -0.1);
  EXPECT_EQ(t.linear.y, 0.0);
  const tentacles::VelocityCommand c = command_of(t);
  EXPECT_EQ(c.speed, 0.25);
  EXPECT_EQ(c.yaw_rate, -0.1);

  tentacles::RobotState s;
  s.pose = {1.0, 2.0, 0.5};
  s.speed = 0.25;
  s.yaw_rate = 0.1;
  const nav_msgs::Odometry o = odometry_msg(s, "odom", "base_link", ros::Time(2.0));
  EXPECT_EQ(o.header.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_EQ(o.pose.pose.position.y, 2.0);
  EXPECT_NEAR(yaw_of(o.pose.pose.orientation), 0.5, 1e-12);
  EXPECT_EQ(o.twist.twist.linear.x, 0.25);
  EXPECT_EQ(o.twist.twist.angular.z, 0.1);

  const nav_msgs::Path p =
      path_msg(std::vector<tentacles::Pose>{{0, 0, 0}, {1, 0, 0.2}}, "map", ros::Time(3.0));
  ASSERT_EQ(p.poses.size(), 2u);
  EXPECT_EQ(p.poses[1].header.frame_id, "map");
  EXPECT_NEAR(yaw_of(p.poses[1].pose.orientation), 0.2, 1e-12);

  const geometry_msgs::PolygonStamped f = polygon_msg({{0, 0}, {1, 0}, {1, 1}}, "map", ros::Time(1.0));
  ASSERT_EQ(f.polygon.points.size(), 3u);
  EXPECT_EQ(f.polygon.points[2].y, 1.0f);
}

// A step of the corridor's planner heading for the corner: some candidates are blocked. Every candidate
// checked, as the node does for its markers.
tentacles::StepResult corner_step() {
  const tentacles::Planner planner(
      prepare_map(
          tentacles::io::load_map_server(std::string(TENTACLES_SOURCE_DIR) + "/ros/maps/corridor.yaml"),
          false),
      tentacles::norma(), corridor_settings());
  return planner.step({{7.0, 2.0, 0.6}, 0.05}, {9.0, 8.0}, 0.9, 3.0);
}

TEST(RosConvert, MarkersColourTheVerdictsAndDeleteStaleOnes) {
  const tentacles::StepResult step = corner_step();
  ASSERT_EQ(step.tentacles.size(), 81u);
  ASSERT_TRUE(step.chosen);
  int eliminated = 0;
  for (const tentacles::CandidateVerdict& v : step.verdicts)
    eliminated += v.checked && !v.feasible;
  ASSERT_GT(eliminated, 0);
  ASSERT_LT(eliminated, 80);
  TentacleMarkers markers;
  const auto first = markers.update(step, 40, "map", ros::Time(1.0));
  ASSERT_EQ(first.markers.size(), 81u);
  int red = 0, green = 0, purple = 0;
  for (std::size_t i = 0; i < first.markers.size(); ++i) {
    const auto& m = first.markers[i];
    EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP);
    EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
    EXPECT_EQ(m.ns, "tentacles");
    EXPECT_EQ(m.header.frame_id, "map");
    EXPECT_EQ(m.id, step.tentacles[i].index());
    EXPECT_EQ(m.points.size(), 40u);
    EXPECT_EQ(m.pose.orientation.w, 1.0);
    // From the start to the end of the part that counts.
    const tentacles::MotionState end = step.tentacles[i].state_at(step.verdicts[i].checked_length);
    EXPECT_NEAR(m.points.front().x, 7.0, 1e-12);
    EXPECT_NEAR(m.points.back().x, end.pose.x, 1e-9);
    EXPECT_NEAR(m.points.back().y, end.pose.y, 1e-9);
    if (m.color.r > 0.8f && m.color.g < 0.2f)
      ++red;
    else if (m.color.g > 0.7f)
      ++green;
    else if (m.color.b > 0.8f && m.color.r > 0.5f)
      ++purple;
    if (static_cast<int>(i) == *step.chosen) {
      EXPECT_GT(m.scale.x, markers.line_width);
    }
  }
  EXPECT_EQ(purple, 1);
  EXPECT_EQ(red, eliminated);
  EXPECT_EQ(green, 81 - eliminated - 1);

  // A step with the first ten candidates only, none chosen: the other 71 markers are deleted.
  tentacles::StepResult fewer = step;
  fewer.tentacles.resize(10, fewer.tentacles.front());
  fewer.verdicts.resize(10);
  fewer.chosen.reset();
  const auto second = markers.update(fewer, 2, "map", ros::Time(2.0));
  int added = 0, deleted = 0;
  for (const auto& m : second.markers) {
    if (m.action == visualization_msgs::Marker::DELETE) {
      ++deleted;
      EXPECT_GE(m.id, 10);
    } else {
      ++added;
      EXPECT_EQ(m.points.size(), 2u);
    }
  }
  EXPECT_EQ(added, 10);
  EXPECT_EQ(deleted, 71);
  EXPECT_EQ(markers.clear("map", ros::Time(3.0)).markers.size(), 10u);
  EXPECT_TRUE(markers.clear("map", ros::Time(4.0)).markers.empty());
}

TEST(RosParams, FootprintsAsTextAsRoslaunchPassesThem) {
  const auto points =
      parse_footprint(" [[-0.4575, -0.3175], [0.4575,-0.3175],[0.4575, 0.3175], [-0.4575, 0.3175]] ");
  ASSERT_EQ(points.size(), 4u);
  EXPECT_EQ(points[1].x, 0.4575);
  EXPECT_EQ(points[1].y, -0.3175);
  EXPECT_EQ(points[3].x, -0.4575);
  EXPECT_EQ(parse_footprint("[[1, 2]]").size(), 1u);
  for (const char* bad : {"", "[]", "[[1]]", "[[1, x]]", "[1, 2]", "[[1, 2], [3]]", "[[nan, 1]]"}) {
    try {
      parse_footprint(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ParamError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("~footprint = ", 0), 0u) << e.what();
    }
  }
  EXPECT_EQ(number(0.05), "0.05");
  EXPECT_EQ(number(-1.0), "-1");
}

}  // namespace
}  // namespace tentacles_ros
